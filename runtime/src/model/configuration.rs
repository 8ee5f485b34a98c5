//! Whole-configuration operations over a [`Model`]: the product of the joints' Lie groups.
//!
//! Conventions: `q` has length nq, `v` length nv (see [`crate::math::JointSpace`] for each
//! joint's coordinates); `integrate(q, v)` moves every joint along its own group,
//! `difference(q0, q1)` is the `v` with `integrate(q0, v) = q1`. Tangent-space Jacobians are
//! nv × nv and block diagonal (one block per joint, right/"local" Jacobians). Mimic joints
//! have no coordinates and are skipped. Outputs go to caller buffers; nothing allocates.
//!
//! # Panics
//! Every function panics if a slice or matrix does not have the documented size.

use nalgebra::{Dim, Matrix, Matrix6, StorageMut};
use rand::Rng;

use super::{JointKind, Model, ModelError};
use crate::math::{JointSpace, MAX_JOINT_NQ};

fn moving(model: &Model) -> impl Iterator<Item = &super::Joint> {
    model.joints().iter().filter(|j| j.mimic.is_none())
}

fn check_q(model: &Model, q: &[f64]) {
    assert_eq!(q.len(), model.nq(), "configuration must have length nq");
}

fn check_v(model: &Model, v: &[f64]) {
    assert_eq!(v.len(), model.nv(), "velocity must have length nv");
}

/// Writes the neutral configuration into `out` (length nq).
pub fn neutral(model: &Model, out: &mut [f64]) {
    check_q(model, out);
    out.copy_from_slice(model.neutral().as_slice());
}

/// `out = q ⊕ v` (lengths nq, nv, nq).
pub fn integrate(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) {
    check_q(model, q);
    check_v(model, v);
    check_q(model, out);
    for j in moving(model) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        j.kind.space().integrate(
            &q[iq..iq + j.nq],
            &v[iv..iv + j.nv],
            &mut out[iq..iq + j.nq],
        );
    }
}

/// `out = q1 ⊖ q0`, the tangent vector with `integrate(q0, out) = q1` (lengths nq, nq, nv).
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) {
    check_q(model, q0);
    check_q(model, q1);
    check_v(model, out);
    for j in moving(model) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        j.kind.space().difference(
            &q0[iq..iq + j.nq],
            &q1[iq..iq + j.nq],
            &mut out[iv..iv + j.nv],
        );
    }
}

/// `out = q1 ⊖ q0` on the joints whose first velocity coordinate `k` has `mask[k]` true
/// (`mask.len() == nv`); the other joints' entries of `out` are left as they are.
pub fn difference_where(model: &Model, q0: &[f64], q1: &[f64], mask: &[bool], out: &mut [f64]) {
    check_q(model, q0);
    check_q(model, q1);
    check_v(model, out);
    for j in moving(model) {
        if j.nv == 0 || !mask[j.idx_v] {
            continue;
        }
        let (iq, iv) = (j.idx_q, j.idx_v);
        j.kind.space().difference(
            &q0[iq..iq + j.nq],
            &q1[iq..iq + j.nq],
            &mut out[iv..iv + j.nv],
        );
    }
}

/// `out = q0 ⊕ t (q1 ⊖ q0)`; `t = 0` gives q0 and `t = 1` gives q1.
pub fn interpolate(model: &Model, q0: &[f64], q1: &[f64], t: f64, out: &mut [f64]) {
    check_q(model, q0);
    check_q(model, q1);
    check_q(model, out);
    for j in moving(model) {
        let iq = j.idx_q;
        j.kind.space().interpolate(
            &q0[iq..iq + j.nq],
            &q1[iq..iq + j.nq],
            t,
            &mut out[iq..iq + j.nq],
        );
    }
}

/// `|q1 ⊖ q0|`, the Euclidean norm of the difference (rad and m mixed, unit weights).
pub fn distance(model: &Model, q0: &[f64], q1: &[f64]) -> f64 {
    squared(model, q0, q1, None).sqrt()
}

/// `sqrt(Σ w_k d_k²)` with `d = q1 ⊖ q0` and one weight per velocity coordinate
/// (`weights.len() == nv`).
pub fn weighted_distance(model: &Model, q0: &[f64], q1: &[f64], weights: &[f64]) -> f64 {
    check_v(model, weights);
    squared(model, q0, q1, Some(weights)).sqrt()
}

fn squared(model: &Model, q0: &[f64], q1: &[f64], weights: Option<&[f64]>) -> f64 {
    check_q(model, q0);
    check_q(model, q1);
    moving(model)
        .map(|j| {
            let iq = j.idx_q;
            j.kind.space().squared_distance(
                &q0[iq..iq + j.nq],
                &q1[iq..iq + j.nq],
                weights.map(|w| &w[j.idx_v..j.idx_v + j.nv]),
            )
        })
        .sum()
}

/// Normalises the quaternions and (cos, sin) pairs of `q` in place.
pub fn normalize(model: &Model, q: &mut [f64]) {
    check_q(model, q);
    for j in moving(model) {
        j.kind.space().normalize(&mut q[j.idx_q..j.idx_q + j.nq]);
    }
}

/// A uniformly random configuration within the model's position limits (rotations uniform;
/// a continuous joint without limits uniform in `[-π, π]`).
///
/// Fails with [`ModelError::UnboundedJoint`] when a translation or prismatic coordinate has
/// no finite bounds (set them with [`Model::with_joint_bounds`] or the body's
/// `translation_bounds`), leaving `out` partly written.
pub fn random_configuration(
    model: &Model,
    rng: &mut impl Rng,
    out: &mut [f64],
) -> Result<(), ModelError> {
    random_configuration_within(
        model,
        model.lower_limits().as_slice(),
        model.upper_limits().as_slice(),
        rng,
        out,
    )
}

/// Like [`random_configuration`] with explicit bounds `lower`, `upper` (length nq).
pub fn random_configuration_within(
    model: &Model,
    lower: &[f64],
    upper: &[f64],
    rng: &mut impl Rng,
    out: &mut [f64],
) -> Result<(), ModelError> {
    check_q(model, lower);
    check_q(model, upper);
    check_q(model, out);
    for j in moving(model) {
        let r = j.idx_q..j.idx_q + j.nq;
        let (mut lo, mut hi) = ([0.0; MAX_JOINT_NQ], [0.0; MAX_JOINT_NQ]);
        lo[..j.nq].copy_from_slice(&lower[r.clone()]);
        hi[..j.nq].copy_from_slice(&upper[r.clone()]);
        if matches!(j.kind, JointKind::Continuous { .. })
            && !(lo[0].is_finite() && hi[0].is_finite())
        {
            lo[0] = -std::f64::consts::PI;
            hi[0] = std::f64::consts::PI;
        }
        j.kind
            .space()
            .random(rng, &lo[..j.nq], &hi[..j.nq], &mut out[r])
            .map_err(|k| ModelError::UnboundedJoint {
                joint: j.name.clone(),
                coordinate: k,
                lower: lo[k],
                upper: hi[k],
            })?;
    }
    Ok(())
}

fn block_diagonal<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    jac: &mut Matrix<f64, R, C, S>,
    mut block: impl FnMut(JointSpace, usize, usize) -> Matrix6<f64>,
) {
    assert!(
        jac.nrows() == model.nv() && jac.ncols() == model.nv(),
        "tangent Jacobian must be nv x nv"
    );
    jac.fill(0.0);
    for j in moving(model) {
        let b = block(j.kind.space(), j.idx_q, j.idx_v);
        for r in 0..j.nv {
            for c in 0..j.nv {
                jac[(j.idx_v + r, j.idx_v + c)] = b[(r, c)];
            }
        }
    }
}

/// `d integrate(q, v) / dv` (nv × nv, block diagonal): with `p = integrate(q, v)`,
/// `integrate(q, v + δ) ≈ integrate(p, J δ)`.
pub fn dintegrate_dv<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    q: &[f64],
    v: &[f64],
    jac: &mut Matrix<f64, R, C, S>,
) {
    check_q(model, q);
    check_v(model, v);
    block_diagonal(model, jac, |s, iq, iv| {
        s.dintegrate_dv(&q[iq..iq + s.nq()], &v[iv..iv + s.nv()])
    });
}

/// `d integrate(q, v) / dq` (nv × nv): `integrate(integrate(q, δ), v) ≈ integrate(p, J δ)`.
pub fn dintegrate_dq<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    q: &[f64],
    v: &[f64],
    jac: &mut Matrix<f64, R, C, S>,
) {
    check_q(model, q);
    check_v(model, v);
    block_diagonal(model, jac, |s, iq, iv| {
        s.dintegrate_dq(&q[iq..iq + s.nq()], &v[iv..iv + s.nv()])
    });
}

/// `d difference(q0, q1) / dq0` (nv × nv), for a perturbation `q0 ← integrate(q0, δ)`.
pub fn ddifference_dq0<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    q0: &[f64],
    q1: &[f64],
    jac: &mut Matrix<f64, R, C, S>,
) {
    check_q(model, q0);
    check_q(model, q1);
    block_diagonal(model, jac, |s, iq, _| {
        s.ddifference_dq0(&q0[iq..iq + s.nq()], &q1[iq..iq + s.nq()])
    });
}

/// `d difference(q0, q1) / dq1` (nv × nv), for a perturbation `q1 ← integrate(q1, δ)`.
pub fn ddifference_dq1<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    q0: &[f64],
    q1: &[f64],
    jac: &mut Matrix<f64, R, C, S>,
) {
    check_q(model, q0);
    check_q(model, q1);
    block_diagonal(model, jac, |s, iq, _| {
        s.ddifference_dq1(&q0[iq..iq + s.nq()], &q1[iq..iq + s.nq()])
    });
}
