//! Jacobians of the SO(3) exponential and logarithm (right, or "local", Jacobians).
//!
//! Conventions: `exp3(ω + δ) ≈ exp3(ω) · exp3(jexp3(ω) δ)` and
//! `log3(R · exp3(δ)) ≈ log3(R) + jlog3(R) δ`, so `jlog3(exp3(ω)) · jexp3(ω) = I` for
//! `|ω| < π`. Angles in radians.

use nalgebra::{Matrix3, Vector3};

use super::{log3, skew, so3::SMALL_ANGLE};

/// The right Jacobian `Jr(ω)` of `exp3`: `exp3(ω + δ) ≈ exp3(ω) exp3(Jr(ω) δ)`.
pub fn jexp3(omega: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = omega.norm_squared();
    let theta = t2.sqrt();
    let (a, b) = if theta < SMALL_ANGLE {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let (s, c) = theta.sin_cos();
        ((1.0 - c) / t2, (theta - s) / (t2 * theta))
    };
    let k = skew(omega);
    Matrix3::identity() - k * a + k * k * b
}

/// The inverse `Jr(ω)⁻¹` of the right Jacobian, for a rotation vector `ω` with `|ω| < π`.
pub fn jexp3_inverse(omega: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = omega.norm_squared();
    let theta = t2.sqrt();
    let k = skew(omega);
    Matrix3::identity() + k * 0.5 + k * k * inverse_coefficient(theta)
}

/// The Jacobian of `log3` at `r` in the local sense: `log3(r exp3(δ)) ≈ log3(r) + jlog3(r) δ`.
pub fn jlog3(r: &Matrix3<f64>) -> Matrix3<f64> {
    jexp3_inverse(&log3(r))
}

/// `1/θ² - (1 + cos θ) / (2 θ sin θ)`, written with `cot(θ/2)` so it stays finite at `θ = π`.
pub(crate) fn inverse_coefficient(theta: f64) -> f64 {
    if theta < SMALL_ANGLE {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        let half = 0.5 * theta;
        1.0 / (theta * theta) - half.cos() / (half.sin() * 2.0 * theta)
    }
}
