//! Jacobians of the SE(3) exponential and logarithm (right, or "local", Jacobians).
//!
//! Conventions: twists ordered (linear, angular); `exp6(ξ + δ) ≈ exp6(ξ) · exp6(jexp6(ξ) δ)`
//! and `log6(X · exp6(δ)) ≈ log6(X) + jlog6(X) δ`; `jlog6(exp6(ξ)) · jexp6(ξ) = I` for
//! rotation angles below π.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::{jexp3, jexp3_inverse, log6, skew, so3::SMALL_ANGLE, Se3};

/// The coupling block `Q(ρ, φ)` of the left Jacobian of SE(3) (Barfoot's notation).
fn coupling(rho: &Vector3<f64>, phi: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = phi.norm_squared();
    let theta = t2.sqrt();
    let (a, b, c) = if theta < SMALL_ANGLE {
        (
            1.0 / 6.0 - t2 / 120.0,
            1.0 / 24.0 - t2 / 720.0,
            1.0 / 120.0 - t2 / 2520.0,
        )
    } else {
        let (s, co) = theta.sin_cos();
        let t4 = t2 * t2;
        (
            (theta - s) / (t2 * theta),
            (t2 + 2.0 * co - 2.0) / (2.0 * t4),
            (2.0 * theta - 3.0 * s + theta * co) / (2.0 * t4 * theta),
        )
    };
    let p = skew(phi);
    let r = skew(rho);
    let pr = p * r;
    let rp = r * p;
    let prp = pr * p;
    let pp = p * p;
    r * 0.5 + (pr + rp + prp) * a + (pp * r + r * pp - prp * 3.0) * b + (prp * p + p * prp) * c
}

/// The right Jacobian of `exp6` at the twist `ξ = (ρ, ω)`:
/// `exp6(ξ + δ) ≈ exp6(ξ) exp6(jexp6(ξ) δ)`.
pub fn jexp6(xi: &Vector6<f64>) -> Matrix6<f64> {
    let rho = xi.fixed_rows::<3>(0).into_owned();
    let omega = xi.fixed_rows::<3>(3).into_owned();
    let jr = jexp3(&omega);
    let q = coupling(&(-rho), &(-omega));
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&jr);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&jr);
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&q);
    j
}

/// The inverse of [`jexp6`] (for rotation angles below π).
pub fn jexp6_inverse(xi: &Vector6<f64>) -> Matrix6<f64> {
    let rho = xi.fixed_rows::<3>(0).into_owned();
    let omega = xi.fixed_rows::<3>(3).into_owned();
    let jinv = jexp3_inverse(&omega);
    let q = coupling(&(-rho), &(-omega));
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&jinv);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&jinv);
    j.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-(jinv * q * jinv)));
    j
}

/// The Jacobian of `log6` at `x` in the local sense:
/// `log6(x exp6(δ)) ≈ log6(x) + jlog6(x) δ`.
pub fn jlog6(x: &Se3) -> Matrix6<f64> {
    jexp6_inverse(&log6(x))
}
