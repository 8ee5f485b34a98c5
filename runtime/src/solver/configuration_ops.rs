//! Configuration-space operations the projector needs, joint by joint on the model's
//! [`crate::math::JointSpace`]s: `integrate`, `difference`, bound saturation, distance.
//!
//! Conventions: `q` has nq coordinates, `v` nv; mimic joints have none. Bounds are the
//! model's position limits (`±∞` = unbounded); quaternion and (cos, sin) coordinates are
//! never clamped (they are renormalised), free-flyer and planar translations are clamped to
//! their bounds (the root translation bounds of the system description). Nothing allocates.

use crate::model::Model;

/// `out = q ⊕ v` (`out` must not alias `q`).
pub(crate) fn integrate(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) {
    for j in model.joints() {
        if j.nq == 0 {
            continue;
        }
        j.kind.space().integrate(
            &q[j.idx_q..j.idx_q + j.nq],
            &v[j.idx_v..j.idx_v + j.nv],
            &mut out[j.idx_q..j.idx_q + j.nq],
        );
    }
}

/// `out = q1 ⊖ q0` (nv).
pub(crate) fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) {
    for j in model.joints() {
        if j.nq == 0 {
            continue;
        }
        j.kind.space().difference(
            &q0[j.idx_q..j.idx_q + j.nq],
            &q1[j.idx_q..j.idx_q + j.nq],
            &mut out[j.idx_v..j.idx_v + j.nv],
        );
    }
}

/// `|q1 ⊖ q0|` (Euclidean norm in the tangent space; m and rad mixed, as HPP).
pub(crate) fn distance(model: &Model, q0: &[f64], q1: &[f64]) -> f64 {
    model
        .joints()
        .iter()
        .filter(|j| j.nq > 0)
        .map(|j| {
            j.kind.space().squared_distance(
                &q0[j.idx_q..j.idx_q + j.nq],
                &q1[j.idx_q..j.idx_q + j.nq],
                None,
            )
        })
        .sum::<f64>()
        .sqrt()
}

/// Number of leading "linear" coordinates of a joint's q that bounds apply to.
fn bounded_coordinates(nq: usize) -> usize {
    match nq {
        1 => 1,
        4 => 2,
        7 => 3,
        _ => 0,
    }
}

/// Clamps `q` to the model's bounds; for scalar joints, marks in `at_lower` / `at_upper`
/// (length nv) the velocity coordinates that sit on a bound. Returns whether anything was
/// clamped.
pub(crate) fn saturate(
    model: &Model,
    q: &mut [f64],
    at_lower: &mut [bool],
    at_upper: &mut [bool],
) -> bool {
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut clamped = false;
    at_lower.fill(false);
    at_upper.fill(false);
    for j in model.joints() {
        if j.nq == 0 {
            continue;
        }
        for k in 0..bounded_coordinates(j.nq) {
            let i = j.idx_q + k;
            if q[i] < lo[i] {
                q[i] = lo[i];
                clamped = true;
            } else if q[i] > hi[i] {
                q[i] = hi[i];
                clamped = true;
            }
            if j.nq == 1 {
                at_lower[j.idx_v] = q[i] <= lo[i];
                at_upper[j.idx_v] = q[i] >= hi[i];
            }
        }
        j.kind.space().normalize(&mut q[j.idx_q..j.idx_q + j.nq]);
    }
    clamped
}
