//! Where a released object comes to rest: [`rest_on_support`] turns an object's resting
//! face onto the support face under it (the geometric settling the simulation, the estimator
//! and the closed-form projector share).
//!
//! Conventions: faces in the object root frame O, supports in the world frame W (both
//! [`ConvexPolygon`]s with outward normals); poses `X_WO`; lengths in metres, angles in
//! radians.

use nalgebra::{Matrix3, Vector3};

use crate::geometry::ConvexPolygon;
use crate::math::{exp3, Se3};

/// Where a released object comes to rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestingPlace {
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

/// Tolerances of [`rest_on_support`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestingTolerances {
    /// Largest drop of a face onto a support below it (m).
    pub max_drop_m: f64,
    /// Largest penetration of a face into a support that is pushed back out (m).
    pub max_penetration_m: f64,
    /// Largest tilt between the face and the support that snaps flat (rad).
    pub max_tilt_rad: f64,
}

impl Default for RestingTolerances {
    fn default() -> Self {
        RestingTolerances {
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

/// Rests an object of pose `x_wo`, with resting faces `faces` (object root frame), on the
/// highest world support among `supports` that lies under one of its faces within the
/// tolerances; `None` if there is none (the object falls).
///
/// The settled pose rotates the object about the face centre by the least rotation making
/// the face normal opposite to the support normal, then moves it along the support normal
/// until the face lies in the support plane.
pub fn rest_on_support(
    x_wo: &Se3,
    faces: &[ConvexPolygon],
    supports: &[ConvexPolygon],
    tol: &RestingTolerances,
) -> Option<RestingPlace> {
    let mut best: Option<RestingPlace> = None;
    for (fi, face) in faces.iter().enumerate() {
        let n_f = x_wo.act_vector(&face.normal());
        let c_f = x_wo.act_point(&face.centre());
        for (si, support) in supports.iter().enumerate() {
            let normal = support.normal();
            let target = -normal;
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
            let pose = Se3::new(rotated.rotation, rotated.translation - normal * gap);
            best = Some(RestingPlace {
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

    /// A square face at height `z` whose outward normal is +z (`up`) or -z.
    fn square(z: f64, half: f64, up: bool) -> ConvexPolygon {
        let mut points = [
            [-half, -half, z],
            [half, -half, z],
            [half, half, z],
            [-half, half, z],
        ];
        if !up {
            points.reverse();
        }
        ConvexPolygon::new(&points).unwrap()
    }

    #[test]
    fn tilted_box_rests_flat_on_the_table() {
        // Box of half height 0.02 whose bottom face (normal -z) is 3 cm above a table at z=0.
        let bottom = square(-0.02, 0.02, false);
        let table = square(0.0, 0.5, true);
        let x = Se3::from_rpy(0.1, -0.05, 0.7, Vector3::new(0.1, 0.2, 0.05));
        let s = rest_on_support(
            &x,
            std::slice::from_ref(&bottom),
            std::slice::from_ref(&table),
            &RestingTolerances::default(),
        )
        .unwrap();
        // Flat: the box z axis is the world z axis, yaw kept approximately.
        assert!((s.pose.rotation.column(2) - Vector3::z()).norm() < 1e-9);
        assert!((s.pose.translation.z - 0.02).abs() < 1e-9);
        assert!(s.drop_m > 0.02 && s.drop_m < 0.04);
        // Nothing under it: falls.
        let far = Se3::from_translation(Vector3::new(2.0, 0.0, 0.05));
        assert!(rest_on_support(&far, &[bottom], &[table], &Default::default()).is_none());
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
