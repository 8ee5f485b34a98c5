//! [`Se3`]: a rigid transformation (rotation matrix + translation).
//!
//! Conventions: `X_AB` maps coordinates in frame B to coordinates in frame A:
//! `p_A = X_AB.rotation * p_B + X_AB.translation`. Composition `X_AC = X_AB * X_BC`.
//! Quaternions are read and written (x, y, z, w); roll-pitch-yaw follows URDF:
//! `R = Rz(yaw) · Ry(pitch) · Rx(roll)`. Spatial motion vectors are `Vector6` ordered
//! (linear, angular); translations in metres, angles in radians.

use std::ops::Mul;

use nalgebra::{
    Isometry3, Matrix3, Matrix6, Quaternion, Translation3, UnitQuaternion, Vector3, Vector6,
};

use super::{skew, Pose};

/// A rigid transformation of SE(3): `p ↦ rotation · p + translation`.
///
/// The rotation is kept as a 3×3 matrix (fast composition and action); it is assumed
/// orthonormal with determinant 1 (constructors guarantee it up to rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation matrix `R_AB`.
    pub rotation: Matrix3<f64>,
    /// Translation `p_AB` (m): position of the origin of B in A.
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Se3::identity()
    }
}

impl Se3 {
    /// The identity transformation.
    #[inline]
    pub fn identity() -> Se3 {
        Se3 {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A transformation from its rotation matrix and translation (m).
    #[inline]
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Se3 {
        Se3 {
            rotation,
            translation,
        }
    }

    /// A pure translation (m).
    #[inline]
    pub fn from_translation(translation: Vector3<f64>) -> Se3 {
        Se3 {
            rotation: Matrix3::identity(),
            translation,
        }
    }

    /// A transformation from a quaternion stored (x, y, z, w) and a translation (m).
    ///
    /// The quaternion is normalised; a zero quaternion gives the identity rotation.
    pub fn from_quaternion_xyzw(quat_xyzw: [f64; 4], translation: Vector3<f64>) -> Se3 {
        Se3 {
            rotation: rotation_from_quaternion_xyzw(quat_xyzw),
            translation,
        }
    }

    /// A transformation from roll, pitch, yaw (rad, URDF convention
    /// `R = Rz(yaw) Ry(pitch) Rx(roll)`) and a translation (m).
    pub fn from_rpy(roll: f64, pitch: f64, yaw: f64, translation: Vector3<f64>) -> Se3 {
        let (sr, cr) = roll.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        let (sy, cy) = yaw.sin_cos();
        let rotation = Matrix3::new(
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        );
        Se3 {
            rotation,
            translation,
        }
    }

    /// From the plain [`Pose`] form (quaternion (x, y, z, w), normalised; a zero quaternion
    /// gives the identity rotation).
    pub fn from_pose(pose: &Pose) -> Se3 {
        Se3::from_quaternion_xyzw(pose.quat_xyzw, Vector3::from(pose.xyz))
    }

    /// To the plain [`Pose`] form; the quaternion has `w ≥ 0`.
    pub fn to_pose(&self) -> Pose {
        let q = self.quaternion_xyzw();
        Pose {
            xyz: [self.translation.x, self.translation.y, self.translation.z],
            quat_xyzw: q,
        }
    }

    /// The rotation as a unit quaternion (x, y, z, w) with `w ≥ 0`.
    pub fn quaternion_xyzw(&self) -> [f64; 4] {
        let q = quaternion_from_rotation(&self.rotation);
        [q[0], q[1], q[2], q[3]]
    }

    /// From an nalgebra isometry (as used by parry).
    pub fn from_isometry(iso: &Isometry3<f64>) -> Se3 {
        Se3 {
            rotation: *iso.rotation.to_rotation_matrix().matrix(),
            translation: iso.translation.vector,
        }
    }

    /// To an nalgebra isometry (as used by parry).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let q = self.quaternion_xyzw();
        Isometry3::from_parts(
            Translation3::from(self.translation),
            UnitQuaternion::new_unchecked(Quaternion::new(q[3], q[0], q[1], q[2])),
        )
    }

    /// The inverse transformation: if `self` is `X_AB`, the result is `X_BA`.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 {
            translation: -(rt * self.translation),
            rotation: rt,
        }
    }

    /// `self.inverse() * other`, without forming the inverse.
    #[inline]
    pub fn inverse_mul(&self, other: &Se3) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 {
            rotation: rt * other.rotation,
            translation: rt * (other.translation - self.translation),
        }
    }

    /// Maps a point: `R p + t`.
    #[inline]
    pub fn act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Maps a free vector (direction): `R v`.
    #[inline]
    pub fn act_vector(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * v
    }

    /// Maps a point by the inverse: `Rᵀ (p - t)`.
    #[inline]
    pub fn inverse_act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(&(p - self.translation))
    }

    /// Maps a spatial motion vector (linear, angular) from frame B to frame A (adjoint action
    /// `Ad_X`): `ω_A = R ω_B`, `v_A = R v_B + t × ω_A`.
    #[inline]
    pub fn act_motion(&self, m: &Vector6<f64>) -> Vector6<f64> {
        let w = self.rotation * m.fixed_rows::<3>(3);
        let v = self.rotation * m.fixed_rows::<3>(0) + self.translation.cross(&w);
        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }

    /// Maps a spatial motion vector (linear, angular) by the inverse adjoint `Ad_X⁻¹`.
    #[inline]
    pub fn inverse_act_motion(&self, m: &Vector6<f64>) -> Vector6<f64> {
        let w_a = m.fixed_rows::<3>(3).into_owned();
        let v_a = m.fixed_rows::<3>(0).into_owned();
        let w = self.rotation.tr_mul(&w_a);
        let v = self.rotation.tr_mul(&(v_a - self.translation.cross(&w_a)));
        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }

    /// The 6×6 adjoint matrix `Ad_X` acting on (linear, angular) motion vectors:
    /// `[[R, [t]× R], [0, R]]`.
    pub fn action_matrix(&self) -> Matrix6<f64> {
        let mut ad = Matrix6::zeros();
        ad.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        ad.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        ad.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(skew(&self.translation) * self.rotation));
        ad
    }

    /// Whether `self` and `other` differ by at most `tol` in every rotation and translation
    /// coefficient.
    pub fn approx_eq(&self, other: &Se3, tol: f64) -> bool {
        (self.rotation - other.rotation).amax() <= tol
            && (self.translation - other.translation).amax() <= tol
    }
}

/// `a * b`: `X_AC = X_AB · X_BC`.
#[inline]
fn compose(a: &Se3, b: &Se3) -> Se3 {
    Se3 {
        rotation: a.rotation * b.rotation,
        translation: a.rotation * b.translation + a.translation,
    }
}

impl Mul for Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, rhs: Se3) -> Se3 {
        compose(&self, &rhs)
    }
}

impl Mul<&Se3> for &Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, rhs: &Se3) -> Se3 {
        compose(self, rhs)
    }
}

impl Mul<Se3> for &Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, rhs: Se3) -> Se3 {
        compose(self, &rhs)
    }
}

impl Mul<&Se3> for Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, rhs: &Se3) -> Se3 {
        compose(&self, rhs)
    }
}

impl Pose {
    /// The [`Se3`] of this pose (quaternion normalised).
    pub fn to_se3(&self) -> Se3 {
        Se3::from_pose(self)
    }

    /// The pose of an [`Se3`] (quaternion with `w ≥ 0`).
    pub fn from_se3(x: &Se3) -> Pose {
        x.to_pose()
    }
}

/// The rotation matrix of a quaternion stored (x, y, z, w), normalised first; a zero
/// quaternion gives the identity.
pub fn rotation_from_quaternion_xyzw(q: [f64; 4]) -> Matrix3<f64> {
    let [x, y, z, w] = q;
    let n2 = x * x + y * y + z * z + w * w;
    if n2 == 0.0 || !n2.is_finite() {
        return Matrix3::identity();
    }
    let s = 2.0 / n2;
    let (xx, yy, zz) = (x * x * s, y * y * s, z * z * s);
    let (xy, xz, yz) = (x * y * s, x * z * s, y * z * s);
    let (wx, wy, wz) = (w * x * s, w * y * s, w * z * s);
    Matrix3::new(
        1.0 - yy - zz,
        xy - wz,
        xz + wy,
        xy + wz,
        1.0 - xx - zz,
        yz - wx,
        xz - wy,
        yz + wx,
        1.0 - xx - yy,
    )
}

/// The unit quaternion (x, y, z, w), `w ≥ 0`, of a rotation matrix (Shepperd's method:
/// accurate for every rotation angle).
pub fn quaternion_from_rotation(r: &Matrix3<f64>) -> [f64; 4] {
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let mut q = if tr >= r[(0, 0)].max(r[(1, 1)]).max(r[(2, 2)]) {
        let s = (1.0 + tr).max(0.0).sqrt() * 2.0;
        let inv = 1.0 / s;
        [
            (r[(2, 1)] - r[(1, 2)]) * inv,
            (r[(0, 2)] - r[(2, 0)]) * inv,
            (r[(1, 0)] - r[(0, 1)]) * inv,
            0.25 * s,
        ]
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).max(0.0).sqrt() * 2.0;
        let inv = 1.0 / s;
        [
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) * inv,
            (r[(0, 2)] + r[(2, 0)]) * inv,
            (r[(2, 1)] - r[(1, 2)]) * inv,
        ]
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = (1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)]).max(0.0).sqrt() * 2.0;
        let inv = 1.0 / s;
        [
            (r[(0, 1)] + r[(1, 0)]) * inv,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) * inv,
            (r[(0, 2)] - r[(2, 0)]) * inv,
        ]
    } else {
        let s = (1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)]).max(0.0).sqrt() * 2.0;
        let inv = 1.0 / s;
        [
            (r[(0, 2)] + r[(2, 0)]) * inv,
            (r[(1, 2)] + r[(2, 1)]) * inv,
            0.25 * s,
            (r[(1, 0)] - r[(0, 1)]) * inv,
        ]
    };
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let sign = if q[3] < 0.0 { -1.0 } else { 1.0 };
    for c in &mut q {
        *c *= sign / n;
    }
    q
}
