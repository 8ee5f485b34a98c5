//! [`PostureTask`]: track a reference configuration and velocity on a set of joints —
//! the whole-body posture, or the finger joints of a gripper.
//!
//! Error: `e = difference(q*, q)` restricted to the velocity coordinates of the chosen joints
//! (the difference on the configuration manifold: `integrate(q*, e) = q`; rad or m). Jacobian:
//! the same rows of `∂ difference(q*, q) / ∂q` (identity rows for scalar joints). A reference
//! moving at `v*` adds the feed-forward `−(∂ difference / ∂q*) v*` (= `v*` for scalar
//! joints).
//!
//! Both derivatives are block diagonal (one block per joint), so the task writes its rows
//! joint by joint, never forming an `nv × nv` matrix: a scalar joint's Jacobian row is a
//! single 1 (and its feed-forward `v*`); a free-flyer or planar joint's block is
//! [`JointSpace::ddifference_dq1`], and its `∂ difference / ∂q*` block
//! ([`JointSpace::ddifference_dq0`]) is computed only when the reference velocity is non-zero
//! on that joint (otherwise its feed-forward is zero). Every other entry of the rows is zero.
//! The values are those of the dense derivatives of `model::configuration` (the same
//! operations on the non-zero entries).

use nalgebra::DVector;

use crate::math::JointSpace;
use crate::model::configuration::difference;
use crate::model::{JointId, Model};

use super::TaskOutput;

/// Posture tracking on the velocity coordinates of a set of joints.
#[derive(Clone, Debug)]
pub struct PostureTask {
    rows: Vec<usize>,
    reference: DVector<f64>,
    reference_velocity: DVector<f64>,
    diff: DVector<f64>,
    /// One entry per regulated joint, in increasing `idx_v`.
    blocks: Vec<PostureBlock>,
}

/// A regulated joint: its space, its coordinates and its first row in the task.
#[derive(Clone, Copy, Debug)]
struct PostureBlock {
    space: JointSpace,
    idx_q: usize,
    idx_v: usize,
    row: usize,
}

impl PostureTask {
    /// A posture task on `joints` (mimic joints, which have no coordinates, are skipped).
    /// The reference starts at the neutral configuration with zero velocity.
    pub fn new(model: &Model, joints: &[JointId]) -> Self {
        let mut rows = Vec::new();
        for &id in joints {
            let j = model.joint(id);
            rows.extend(j.idx_v..j.idx_v + j.nv);
        }
        rows.sort_unstable();
        rows.dedup();
        let mut blocks: Vec<PostureBlock> = joints
            .iter()
            .map(|&id| model.joint(id))
            .filter(|j| j.nv > 0)
            .map(|j| PostureBlock {
                space: j.kind.space(),
                idx_q: j.idx_q,
                idx_v: j.idx_v,
                // Whole joints are regulated, so the joint's rows are consecutive.
                row: rows
                    .binary_search(&j.idx_v)
                    .expect("joint rows are regulated"),
            })
            .collect();
        blocks.sort_unstable_by_key(|b| b.idx_v);
        blocks.dedup_by_key(|b| b.idx_v);
        let nv = model.nv();
        PostureTask {
            rows,
            reference: model.neutral().clone(),
            reference_velocity: DVector::zeros(nv),
            diff: DVector::zeros(nv),
            blocks,
        }
    }

    /// Number of rows.
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// The velocity coordinates regulated, increasing.
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }

    /// Sets the reference configuration (nq) and velocity (nv); no allocation.
    pub fn set_reference(&mut self, q: &[f64], v: &[f64]) {
        self.reference.as_mut_slice().copy_from_slice(q);
        self.reference_velocity.as_mut_slice().copy_from_slice(v);
    }

    /// Mutable access to the reference configuration (nq), e.g. to move finger targets.
    pub fn reference_mut(&mut self) -> (&mut DVector<f64>, &mut DVector<f64>) {
        (&mut self.reference, &mut self.reference_velocity)
    }

    /// Evaluates error, Jacobian and feed-forward at `q`.
    pub fn evaluate(&mut self, model: &Model, q: &[f64], out: &mut TaskOutput<'_>) {
        let q_ref = self.reference.as_slice();
        difference(model, q_ref, q, self.diff.as_mut_slice());
        for (k, &r) in self.rows.iter().enumerate() {
            out.error[k] = self.diff[r];
        }
        out.jacobian.fill(0.0);
        let v_ref = self.reference_velocity.as_slice();
        for b in &self.blocks {
            if b.space == JointSpace::Scalar {
                out.jacobian[(b.row, b.idx_v)] = 1.0;
                out.feedforward[b.row] = v_ref[b.idx_v];
                continue;
            }
            let (nq, nv) = (b.space.nq(), b.space.nv());
            let (q0, q1) = (&q_ref[b.idx_q..b.idx_q + nq], &q[b.idx_q..b.idx_q + nq]);
            let d1 = b.space.ddifference_dq1(q0, q1);
            for a in 0..nv {
                for c in 0..nv {
                    out.jacobian[(b.row + a, b.idx_v + c)] = d1[(a, c)];
                }
            }
            let v = &v_ref[b.idx_v..b.idx_v + nv];
            if v.iter().all(|&x| x == 0.0) {
                out.feedforward[b.row..b.row + nv].fill(0.0);
            } else {
                let d0 = b.space.ddifference_dq0(q0, q1);
                for a in 0..nv {
                    let mut ff = 0.0;
                    for (c, &vc) in v.iter().enumerate() {
                        ff -= d0[(a, c)] * vc;
                    }
                    out.feedforward[b.row + a] = ff;
                }
            }
        }
    }
}
