//! Configuration-space operations the projector needs, joint by joint on the model's
//! [`crate::math::JointSpace`]s: `integrate`, `difference`, distance.
//!
//! Conventions: `q` has nq coordinates, `v` nv; mimic joints have none. Nothing allocates.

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

/// `out = q1 ⊖ q0` on the joints whose first velocity coordinate `k` has `mask[k]` true;
/// the other joints' entries of `out` are left as they are.
pub(crate) fn difference_where(
    model: &Model,
    q0: &[f64],
    q1: &[f64],
    mask: &[bool],
    out: &mut [f64],
) {
    for j in model.joints() {
        if j.nq == 0 || j.nv == 0 || !mask[j.idx_v] {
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
