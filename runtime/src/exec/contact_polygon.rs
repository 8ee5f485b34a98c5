//! [`ContactPolygon`]: a convex planar polygon with an outward normal, and the geometric
//! "settle" of a resting face onto a support face.
//!
//! Conventions: points and normal in the frame named by the owner of the value (a link, an
//! object root or the world); the normal is unit and points out of the body; points are
//! coplanar and ordered around the polygon (either orientation). Lengths in metres.

use nalgebra::{Matrix3, Vector3};

use super::ExecError;
use crate::math::{exp3, Se3};

/// A convex contact polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPolygon {
    /// Vertices.
    pub points: Vec<Vector3<f64>>,
    /// Unit outward normal.
    pub normal: Vector3<f64>,
    /// Mean of the vertices.
    pub centre: Vector3<f64>,
}

impl ContactPolygon {
    /// A polygon from its vertices and outward normal (normalised here).
    pub fn new(
        name: &str,
        points: &[[f64; 3]],
        normal: [f64; 3],
    ) -> Result<ContactPolygon, ExecError> {
        if points.len() < 3 {
            return Err(ExecError::DegeneratePolygon {
                contact: name.to_string(),
                reason: "fewer than 3 vertices",
            });
        }
        let n = Vector3::from(normal);
        let norm = n.norm();
        if norm.is_nan() || norm <= 1e-12 {
            return Err(ExecError::DegeneratePolygon {
                contact: name.to_string(),
                reason: "zero normal",
            });
        }
        let pts: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p)).collect();
        let centre = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
        Ok(ContactPolygon {
            points: pts,
            normal: n / norm,
            centre,
        })
    }

    /// The polygon expressed in another frame: `x` maps this polygon's frame to the new one.
    pub fn transformed(&self, x: &Se3) -> ContactPolygon {
        ContactPolygon {
            points: self.points.iter().map(|p| x.act_point(p)).collect(),
            normal: x.act_vector(&self.normal),
            centre: x.act_point(&self.centre),
        }
    }

    /// Writes the polygon transformed by `x` into `out` (same number of points; no
    /// allocation once `out` has them).
    pub fn transform_into(&self, x: &Se3, out: &mut ContactPolygon) {
        out.points.resize(self.points.len(), Vector3::zeros());
        for (o, p) in out.points.iter_mut().zip(&self.points) {
            *o = x.act_point(p);
        }
        out.normal = x.act_vector(&self.normal);
        out.centre = x.act_point(&self.centre);
    }

    /// Signed distance of `p` from the polygon's plane, along the normal (m).
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        (p - self.centre).dot(&self.normal)
    }

    /// Whether the projection of `p` on the plane lies inside the polygon, with a margin
    /// (m, positive = shrink the polygon).
    pub fn contains_projection(&self, p: &Vector3<f64>, margin: f64) -> bool {
        let n = self.points.len();
        // Orientation of the vertex order, from the side the centre lies on.
        let mut orient = 0.0;
        for i in 0..n {
            let a = self.points[i];
            let b = self.points[(i + 1) % n];
            let s = (b - a).cross(&(self.centre - a)).dot(&self.normal);
            if s.abs() > 1e-15 {
                orient = s.signum();
                break;
            }
        }
        if orient == 0.0 {
            return false;
        }
        for i in 0..n {
            let a = self.points[i];
            let b = self.points[(i + 1) % n];
            let edge = b - a;
            let len = edge.norm();
            if len < 1e-12 {
                continue;
            }
            // Distance of p to the edge line, positive on the inner side.
            let side = orient * edge.cross(&(p - a)).dot(&self.normal) / len;
            if side < margin {
                return false;
            }
        }
        true
    }
}

/// Where a released object comes to rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settlement {
    /// The new pose of the object root, `X_WO`.
    pub pose: Se3,
    /// Index of the object face it rests on.
    pub face: usize,
    /// Index of the support it rests on.
    pub support: usize,
    /// How far the face dropped (m, negative = it was pushed up out of the support).
    pub drop_m: f64,
    /// Tilt corrected (rad).
    pub tilt_rad: f64,
}

/// Tolerances of [`settle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleTolerances {
    /// Largest drop of a face onto a support below it (m).
    pub max_drop_m: f64,
    /// Largest penetration of a face into a support that is pushed back out (m).
    pub max_penetration_m: f64,
    /// Largest tilt between the face and the support that snaps flat (rad).
    pub max_tilt_rad: f64,
}

impl Default for SettleTolerances {
    fn default() -> Self {
        SettleTolerances {
            max_drop_m: 0.25,
            max_penetration_m: 0.02,
            max_tilt_rad: 0.35,
        }
    }
}

/// The rotation of least angle taking unit vector `a` onto unit vector `b`.
pub fn rotation_between(a: &Vector3<f64>, b: &Vector3<f64>) -> Matrix3<f64> {
    let axis = a.cross(b);
    let s = axis.norm();
    let c = a.dot(b).clamp(-1.0, 1.0);
    if s < 1e-12 {
        if c > 0.0 {
            return Matrix3::identity();
        }
        // Opposite: half turn about any axis orthogonal to a.
        let helper = if a.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let perp = a.cross(&helper).normalize();
        return exp3(&(perp * std::f64::consts::PI));
    }
    exp3(&(axis / s * s.atan2(c)))
}

/// Settles an object of pose `x_wo`, with resting faces `faces` (object root frame), onto the
/// highest world support among `supports` that lies under one of its faces within the
/// tolerances; `None` if there is none (the object falls).
///
/// The settled pose rotates the object about the face centre by the least rotation making
/// the face normal opposite to the support normal, then moves it along the support normal
/// until the face lies in the support plane.
pub fn settle(
    x_wo: &Se3,
    faces: &[ContactPolygon],
    supports: &[ContactPolygon],
    tol: &SettleTolerances,
) -> Option<Settlement> {
    let mut best: Option<Settlement> = None;
    for (fi, face) in faces.iter().enumerate() {
        let n_f = x_wo.act_vector(&face.normal);
        let c_f = x_wo.act_point(&face.centre);
        for (si, support) in supports.iter().enumerate() {
            let target = -support.normal;
            let tilt = n_f.dot(&target).clamp(-1.0, 1.0).acos();
            if tilt > tol.max_tilt_rad {
                continue;
            }
            let gap = support.signed_distance(&c_f);
            if gap > tol.max_drop_m || gap < -tol.max_penetration_m {
                continue;
            }
            if !support.contains_projection(&c_f, 0.0) {
                continue;
            }
            // Among candidates, the support reached first when falling: smallest gap.
            if best.is_some_and(|b| b.drop_m <= gap) {
                continue;
            }
            let r = rotation_between(&n_f, &target);
            // Rotate about the face centre, then translate onto the plane.
            let rotated = Se3::new(r * x_wo.rotation, r * (x_wo.translation - c_f) + c_f);
            let pose = Se3::new(rotated.rotation, rotated.translation - support.normal * gap);
            best = Some(Settlement {
                pose,
                face: fi,
                support: si,
                drop_m: gap,
                tilt_rad: tilt,
            });
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(z: f64, half: f64, normal_z: f64) -> ContactPolygon {
        ContactPolygon::new(
            "sq",
            &[
                [-half, -half, z],
                [half, -half, z],
                [half, half, z],
                [-half, half, z],
            ],
            [0.0, 0.0, normal_z],
        )
        .unwrap()
    }

    #[test]
    fn containment_works_for_both_orientations() {
        let a = square(0.0, 1.0, 1.0);
        let mut b = a.clone();
        b.points.reverse();
        for poly in [&a, &b] {
            assert!(poly.contains_projection(&Vector3::new(0.5, -0.9, 3.0), 0.0));
            assert!(!poly.contains_projection(&Vector3::new(1.1, 0.0, 0.0), 0.0));
            assert!(!poly.contains_projection(&Vector3::new(0.95, 0.0, 0.0), 0.1));
        }
    }

    #[test]
    fn tilted_box_settles_flat_on_the_table() {
        // Box of half height 0.02 whose bottom face (normal -z) is 3 cm above a table at z=0.
        let bottom = square(-0.02, 0.02, -1.0);
        let table = square(0.0, 0.5, 1.0);
        let x = Se3::from_rpy(0.1, -0.05, 0.7, Vector3::new(0.1, 0.2, 0.05));
        let s = settle(
            &x,
            &[bottom],
            std::slice::from_ref(&table),
            &SettleTolerances::default(),
        )
        .unwrap();
        // Flat: the box z axis is the world z axis, yaw kept approximately.
        assert!((s.pose.rotation.column(2) - Vector3::z()).norm() < 1e-9);
        assert!((s.pose.translation.z - 0.02).abs() < 1e-9);
        assert!(s.drop_m > 0.02 && s.drop_m < 0.04);
        // Nothing under it: falls.
        let far = Se3::from_translation(Vector3::new(2.0, 0.0, 0.05));
        assert!(settle(
            &far,
            &[square(-0.02, 0.02, -1.0)],
            &[table],
            &Default::default()
        )
        .is_none());
    }

    #[test]
    fn rotation_between_handles_opposite_vectors() {
        let r = rotation_between(&Vector3::z(), &(-Vector3::z()));
        assert!((r * Vector3::z() + Vector3::z()).norm() < 1e-12);
        let a = Vector3::new(1.0, 2.0, 3.0).normalize();
        let b = Vector3::new(-1.0, 0.5, 0.2).normalize();
        assert!((rotation_between(&a, &b) * a - b).norm() < 1e-12);
    }
}
