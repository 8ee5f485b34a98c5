//! The exponential and logarithm maps of SO(3).
//!
//! Conventions: a rotation vector `ω` (rad) has angle `|ω|` about the unit axis `ω / |ω|`;
//! `exp3(ω)` is Rodrigues' formula. `log3` returns the rotation vector of angle in `[0, π]`.

use nalgebra::{Matrix3, Vector3};

use super::{quaternion_from_rotation, skew};

/// Below this angle (rad), closed forms are replaced by their Taylor series.
pub(crate) const SMALL_ANGLE: f64 = 1e-4;

/// The rotation `exp([ω]×)` of a rotation vector `ω` (rad).
pub fn exp3(omega: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = omega.norm_squared();
    let theta = t2.sqrt();
    let (a, b) = if theta < SMALL_ANGLE {
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0)
    } else {
        let (s, c) = theta.sin_cos();
        (s / theta, (1.0 - c) / t2)
    };
    let k = skew(omega);
    Matrix3::identity() + k * a + k * k * b
}

/// The rotation vector `ω` (rad, `|ω| ≤ π`) with `exp3(ω) = r`.
///
/// At exactly `|ω| = π` both `ω` and `-ω` are valid; either may be returned.
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let [x, y, z, w] = quaternion_from_rotation(r);
    let v = Vector3::new(x, y, z);
    let n = v.norm();
    // theta = 2 atan2(n, w), w >= 0, so theta in [0, pi].
    let scale = if n < 1e-8 {
        // theta / n = 2/w (1 - n^2 / (3 w^2) + ...)
        2.0 / w * (1.0 - n * n / (3.0 * w * w))
    } else {
        2.0 * n.atan2(w) / n
    };
    v * scale
}
