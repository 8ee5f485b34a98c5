//! Joint-limit queries: [`within_limits`], [`saturate`].
//!
//! Conventions: bounds are [`super::Model::lower_limits`] / `upper_limits` (rad or m);
//! quaternion and (cos, sin) coordinates are bounded by ±1 and so always within limits once
//! normalised. Mimic joints have no coordinates of their own and are not checked.

use super::Model;

/// Whether every coordinate of `q` lies within `[lower - tol, upper + tol]`.
///
/// # Panics
/// If `q.len() != nq`.
pub fn within_limits(model: &Model, q: &[f64], tol: f64) -> bool {
    assert_eq!(q.len(), model.nq(), "configuration must have length nq");
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    q.iter()
        .enumerate()
        .all(|(k, &x)| x >= lo[k] - tol && x <= hi[k] + tol)
}

/// Clamps the scalar joint coordinates and root translations of `q` into their bounds
/// (rotation coordinates are left alone). Returns whether anything changed.
///
/// # Panics
/// If `q.len() != nq`.
pub fn saturate(model: &Model, q: &mut [f64]) -> bool {
    assert_eq!(q.len(), model.nq(), "configuration must have length nq");
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut changed = false;
    for j in model.joints().iter().filter(|j| j.mimic.is_none()) {
        let linear = match j.kind.space() {
            crate::math::JointSpace::Scalar => 1,
            crate::math::JointSpace::Planar => 2,
            crate::math::JointSpace::FreeFlyer => 3,
        };
        for k in j.idx_q..j.idx_q + linear {
            let x = q[k].clamp(lo[k], hi[k]);
            changed |= x != q[k];
            q[k] = x;
        }
    }
    changed
}
