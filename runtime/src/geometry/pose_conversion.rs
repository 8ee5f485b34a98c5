//! Conversion of the model's placements ([`Se3`], nalgebra) to parry's ([`ShapePose`], glam).
//!
//! Conventions: a placement `X_AB` keeps its meaning across the conversion (B in A); the
//! rotation matrix becomes a unit quaternion (x, y, z, w).

use parry3d_f64::math::{Rotation, Vector};

use crate::math::{quaternion_from_rotation, Se3};

/// parry's rigid placement (glam quaternion + translation).
pub type ShapePose = parry3d_f64::math::Pose;

/// Converts a placement `X_AB` from the model's [`Se3`] to parry's [`ShapePose`].
#[inline]
pub fn shape_pose_from_se3(x: &Se3) -> ShapePose {
    let [qx, qy, qz, qw] = quaternion_from_rotation(&x.rotation);
    ShapePose::from_parts(
        Vector::new(x.translation.x, x.translation.y, x.translation.z),
        Rotation::from_xyzw(qx, qy, qz, qw),
    )
}
