//! [`GeometryData`]: the scratch of collision queries for one [`GeometryModel`]: world
//! placements and AABBs of every geometry, and the broad-phase order.
//!
//! Conventions: `X_WS[g]` is the placement of geometry g's parry shape frame in the world W;
//! AABBs are world-aligned, in metres. Everything is allocated by [`GeometryData::new`];
//! updates and queries allocate nothing.
//!
//! A full update ([`GeometryData::update_placements`]) places every geometry and sorts the
//! broad-phase order. After [`GeometryData::set_joint_placements`], only the geometries
//! placed since by [`GeometryData::update_geometry`] are current: the caller keeps track, and
//! queries only those.

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::shape::Shape;

use super::{shape_pose_from_se3, GeometryModel, ShapePose};
use crate::math::Se3;
use crate::model::Data;

/// Per-configuration state of the geometries of a [`GeometryModel`].
#[derive(Clone, Debug)]
pub struct GeometryData {
    /// World placement of each geometry's shape frame, `X_WS` (index = geometry index).
    pub X_WS: Vec<ShapePose>,
    /// World AABB of each geometry (m).
    pub aabbs: Vec<Aabb>,
    /// Joint placements converted to parry's type (scratch, index = joint index).
    X_WJ: Vec<ShapePose>,
    /// Geometry indices sorted by AABB lower x bound (sweep-and-prune order, kept between
    /// updates so that insertion sort is nearly linear).
    pub(crate) sweep_order: Vec<u32>,
    /// The shape-frame box of each convex polyhedron of more than [`LARGE_HULL`] vertices,
    /// whose world AABB is that box's (looser, but 8 corners instead of every vertex).
    local_boxes: Vec<Option<Aabb>>,
}

/// Vertex count above which a hull's world AABB is its local box's, transformed.
const LARGE_HULL: usize = 24;

impl GeometryData {
    /// Allocates the scratch for `geometry` (placements at the identity).
    pub fn new(geometry: &GeometryModel) -> GeometryData {
        let n = geometry.len();
        GeometryData {
            X_WS: vec![ShapePose::IDENTITY; n],
            aabbs: vec![Aabb::new_invalid(); n],
            X_WJ: vec![ShapePose::IDENTITY; geometry.joint_count()],
            sweep_order: (0..n as u32).collect(),
            local_boxes: geometry
                .objects()
                .iter()
                .map(|o| {
                    let shape = &*o.shape.shape;
                    shape
                        .as_convex_polyhedron()
                        .filter(|p| p.points().len() > LARGE_HULL)
                        .map(|_| shape.compute_local_aabb())
                })
                .collect(),
        }
    }

    /// Computes world placements and AABBs of all geometries from `data.joint_placements`
    /// (valid after [`crate::model::forward_kinematics`]).
    ///
    /// # Panics
    /// If `data` was made for another model (fewer joints).
    pub fn update_placements(&mut self, geometry: &GeometryModel, data: &Data) {
        self.update_from_joint_placements(geometry, &data.joint_placements);
    }

    /// Computes world placements and AABBs of all geometries from the world placements of
    /// the model joints, `X_WJ[j]` for joint index j (length: the model's joint count).
    ///
    /// # Panics
    /// If `X_WJ` is shorter than the number of joints of the model.
    pub fn update_from_joint_placements(&mut self, geometry: &GeometryModel, X_WJ: &[Se3]) {
        self.take_joint_placements(X_WJ);
        self.update_from_shape_joint_placements(geometry);
    }

    /// As [`GeometryData::update_from_joint_placements`], with the joint placements already
    /// in parry's type (`X_WJ[j]`).
    pub fn update_from_shape_joint_placements_slice(
        &mut self,
        geometry: &GeometryModel,
        X_WJ: &[ShapePose],
    ) {
        self.X_WJ[..X_WJ.len()].copy_from_slice(X_WJ);
        self.update_from_shape_joint_placements(geometry);
    }

    fn update_from_shape_joint_placements(&mut self, geometry: &GeometryModel) {
        for g in 0..geometry.len() {
            self.update_geometry(geometry, g);
        }
        self.sort_sweep_order();
    }

    /// Takes the world placements of the model joints from `data.joint_placements` without
    /// placing any geometry: each is then placed by [`GeometryData::update_geometry`], and
    /// the broad-phase order is left as it was (for callers that query a few pairs only).
    ///
    /// # Panics
    /// If `data` was made for another model (fewer joints).
    pub fn set_joint_placements(&mut self, data: &Data) {
        self.take_joint_placements(&data.joint_placements);
    }

    /// Converts the joint placements `X_WJ[j]` into parry's type.
    fn take_joint_placements(&mut self, X_WJ: &[Se3]) {
        assert!(
            X_WJ.len() >= self.X_WJ.len(),
            "joint placements: {} given, model has {} joints",
            X_WJ.len(),
            self.X_WJ.len()
        );
        for (out, x) in self.X_WJ.iter_mut().zip(X_WJ) {
            *out = shape_pose_from_se3(x);
        }
    }

    /// Computes the world placement and AABB of geometry `g` from the joint placements last
    /// given.
    pub fn update_geometry(&mut self, geometry: &GeometryModel, g: usize) {
        let object = &geometry.objects()[g];
        let X_WS = match object.parent_joint {
            Some(j) => self.X_WJ[j.index()] * object.X_JS,
            None => object.X_JS,
        };
        self.X_WS[g] = X_WS;
        self.aabbs[g] = match &self.local_boxes[g] {
            Some(local) => local.transform_by(&X_WS),
            None => shape_aabb(&*object.shape.shape, &X_WS),
        };
    }

    /// Insertion sort of the sweep order by AABB lower x bound (no allocation).
    fn sort_sweep_order(&mut self) {
        let order = &mut self.sweep_order;
        let aabbs = &self.aabbs;
        for i in 1..order.len() {
            let item = order[i];
            let key = aabbs[item as usize].mins.x;
            let mut k = i;
            while k > 0 && aabbs[order[k - 1] as usize].mins.x > key {
                order[k] = order[k - 1];
                k -= 1;
            }
            order[k] = item;
        }
    }
}

/// The world AABB of `shape` at `pose`: parry's, except for cylinders, which parry bounds by
/// six support-point queries and which have a closed form: with `a` the axis (y in the
/// shape frame) in the world, the half-extent along world axis i is
/// `h |a_i| + r sqrt(1 - a_i²)` (half height h, radius r). Same box, a fraction of the cost.
fn shape_aabb(shape: &dyn Shape, pose: &ShapePose) -> Aabb {
    if let Some(c) = shape.as_cylinder() {
        let axis = pose.rotation * Vector::Y;
        let extent = |a: f64| c.half_height * a.abs() + c.radius * (1.0 - a * a).max(0.0).sqrt();
        let e = Vector::new(extent(axis.x), extent(axis.y), extent(axis.z));
        return Aabb::new(pose.translation - e, pose.translation + e);
    }
    shape.compute_aabb(pose)
}

#[cfg(test)]
mod tests {
    use parry3d_f64::math::Rotation;
    use parry3d_f64::shape::Cylinder;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn cylinder_aabb_is_parrys() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let c = Cylinder::new(rng.random_range(0.01..0.5), rng.random_range(0.01..0.3));
            let axis = Vector::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            let mut pose = ShapePose::from_rotation(Rotation::from_axis_angle(
                axis,
                rng.random_range(-3.0..3.0),
            ));
            pose.translation = Vector::new(rng.random_range(-1.0..1.0), 0.3, -0.2);
            let ours = shape_aabb(&c, &pose);
            let parrys = c.compute_aabb(&pose);
            assert!(
                (ours.mins - parrys.mins).abs().max_element() < 1e-9,
                "{ours:?} {parrys:?}"
            );
            assert!(
                (ours.maxs - parrys.maxs).abs().max_element() < 1e-9,
                "{ours:?} {parrys:?}"
            );
        }
    }
}
