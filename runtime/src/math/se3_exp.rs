//! The exponential and logarithm maps of SE(3).
//!
//! Conventions: a twist `ξ = (ρ, ω)` is ordered (linear, angular); `exp6(ξ)` is the
//! transformation reached after unit time at constant body twist `ξ`, i.e.
//! `exp6(ξ) = (exp3(ω), V(ω) ρ)` with `V` the left Jacobian of SO(3). `log6` inverts it
//! for rotation angles in `[0, π)`.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::{exp3, jexp3, log3, skew, so3_jacobian::inverse_coefficient, Se3};

/// The left Jacobian `V(ω)` of SO(3) (the matrix mapping ρ to the translation of `exp6`):
/// `Jl(ω) = Jr(−ω)` ([`jexp3`]; negating ω flips the sign of the odd term exactly, so the
/// two agree to the bit).
pub(crate) fn left_jacobian3(omega: &Vector3<f64>) -> Matrix3<f64> {
    jexp3(&-omega)
}

/// The transformation `exp6(ξ)` of a twist `ξ = (linear ρ (m), angular ω (rad))`.
pub fn exp6(xi: &Vector6<f64>) -> Se3 {
    let rho = xi.fixed_rows::<3>(0).into_owned();
    let omega = xi.fixed_rows::<3>(3).into_owned();
    Se3 {
        rotation: exp3(&omega),
        translation: left_jacobian3(&omega) * rho,
    }
}

/// The twist `ξ = (ρ, ω)`, `|ω| ≤ π`, with `exp6(ξ) = x`.
pub fn log6(x: &Se3) -> Vector6<f64> {
    let omega = log3(&x.rotation);
    let theta = omega.norm();
    let k = skew(&omega);
    let v_inv = Matrix3::identity() - k * 0.5 + k * k * inverse_coefficient(theta);
    let rho = v_inv * x.translation;
    Vector6::new(rho.x, rho.y, rho.z, omega.x, omega.y, omega.z)
}
