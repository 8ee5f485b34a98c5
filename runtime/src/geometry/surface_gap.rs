//! [`GeometryModel::surface_gap`]: how far a contact polygon lies from the collision
//! geometry of its own link.
//!
//! Contract: the polygon's points are in the link frame `L` (m), as a task file writes a
//! contact. The gap is the signed distance between the polygon (a fan of triangles from
//! its first point) and the nearest collision shape of that link: positive when the polygon
//! lies off the shapes (an object placed by it hovers, or an environment surface holds
//! objects above its collision surface), about zero when it lies on their surface, negative
//! (minus the penetration depth) when it cuts into them. A non-convex shape answers with its
//! convex hull, which has the mesh's own vertices and so the same surface under a planar
//! face. `None` when the link has no collision shape, or none within 1 m.

use parry3d_f64::math::Vector;
use parry3d_f64::query;
use parry3d_f64::shape::Triangle;

use super::{shape_pose_from_se3, GeometryModel, ShapePose};
use crate::model::{FrameId, Model};

/// The farthest gap looked for (m); farther shapes count as none.
const SEARCH_DISTANCE_M: f64 = 1.0;

impl GeometryModel {
    /// The signed gap (m) between the polygon `points` (link frame of `link`) and the
    /// collision shapes of `link`; see the module doc.
    pub fn surface_gap(&self, model: &Model, link: FrameId, points: &[[f64; 3]]) -> Option<f64> {
        if points.len() < 3 {
            return None;
        }
        // The shapes are placed in the link's parent joint frame (or the world): X_LS =
        // X_JL⁻¹ · X_JS.
        let x_lj = shape_pose_from_se3(&model.frame(link).placement).inverse();
        let v = |p: &[f64; 3]| Vector::new(p[0], p[1], p[2]);
        let triangles: Vec<Triangle> = points[1..]
            .windows(2)
            .map(|w| Triangle::new(v(&points[0]), v(&w[0]), v(&w[1])))
            .collect();
        let mut gap: Option<f64> = None;
        for object in self.objects().iter().filter(|o| o.link == link) {
            let shape = object.shape.bound.as_ref().unwrap_or(&object.shape.shape);
            let x_ls = x_lj * object.X_JS;
            for t in &triangles {
                let contact = query::contact(
                    &ShapePose::IDENTITY,
                    t,
                    &x_ls,
                    shape.as_ref(),
                    SEARCH_DISTANCE_M,
                );
                if let Ok(Some(c)) = contact {
                    gap = Some(gap.map_or(c.dist, |g| g.min(c.dist)));
                }
            }
        }
        gap
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::GeometryModel;
    use crate::math::Pose;
    use crate::model::{
        BodyCollision, BodyDescription, Model, PackageResolver, RootJoint, SystemDescription,
        UrdfSource,
    };

    /// A fixed box of height 0.02 whose top face is at `top` (m) in its link frame; the
    /// body stands turned and raised in the world, which the gap does not see.
    fn slab(top: f64) -> (Model, GeometryModel) {
        let urdf = format!(
            r#"<robot name="slab"><link name="base"><collision><origin xyz="0 0 {}"/>
               <geometry><box size="2 1 0.02"/></geometry></collision></link></robot>"#,
            top - 0.01
        );
        let system = SystemDescription {
            bodies: vec![BodyDescription {
                name: "ground".into(),
                urdf: UrdfSource::Text(urdf),
                srdf: None,
                root_joint: RootJoint::Fixed,
                base_pose: Pose {
                    xyz: [0.3, -0.2, 0.7],
                    quat_xyzw: [0.0, 0.0, 0.6, 0.8],
                },
                extra_frames: Vec::new(),
                translation_bounds: None,
                collision: BodyCollision::default(),
            }],
        };
        let model = Model::build(&system, &PackageResolver::default()).unwrap();
        let geometry = GeometryModel::build(&model).unwrap();
        (model, geometry)
    }

    fn top_gap(top: f64, z: f64) -> Option<f64> {
        let (model, geometry) = slab(top);
        let link = model.frame_id("ground/base").unwrap();
        let square = [
            [-0.5, -0.2, z],
            [0.5, -0.2, z],
            [0.5, 0.2, z],
            [-0.5, 0.2, z],
        ];
        geometry.surface_gap(&model, link, &square)
    }

    #[test]
    fn a_polygon_on_the_top_face_has_no_gap() {
        assert!(top_gap(0.0, 0.0).unwrap().abs() < 1e-9);
    }

    #[test]
    fn a_polygon_above_the_top_face_has_its_height_as_gap() {
        // hpp-environments' construction-set ground: the box's top 1 cm under the plane.
        assert!((top_gap(-0.01, 0.0).unwrap() - 0.01).abs() < 1e-9);
    }

    #[test]
    fn a_polygon_inside_the_box_has_a_negative_gap() {
        assert!(top_gap(0.0, -0.004).unwrap() < -0.003);
    }

    #[test]
    fn a_polygon_a_metre_away_or_of_two_points_has_none() {
        let (model, geometry) = slab(0.0);
        let link = model.frame_id("ground/base").unwrap();
        let far = [[0.0, 0.0, 5.0], [1.0, 0.0, 5.0], [0.0, 1.0, 5.0]];
        assert_eq!(geometry.surface_gap(&model, link, &far), None);
        assert_eq!(geometry.surface_gap(&model, link, &far[..2]), None);
    }
}
