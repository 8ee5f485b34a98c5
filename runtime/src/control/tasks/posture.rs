//! [`PostureTask`]: track a reference configuration and velocity on a set of joints —
//! the whole-body posture, or the finger joints of a gripper.
//!
//! Error: `e = difference(q*, q)` restricted to the velocity coordinates of the chosen joints
//! (the difference on the configuration manifold: `integrate(q*, e) = q`; rad or m). Jacobian:
//! the same rows of `∂ difference(q*, q) / ∂q` (identity rows for scalar joints). A reference
//! moving at `v*` adds the feed-forward `−(∂ difference / ∂q*) v*` (= `v*` for scalar
//! joints).

use nalgebra::{DMatrix, DVector};

use crate::model::configuration::{ddifference_dq0, ddifference_dq1, difference};
use crate::model::{JointId, Model};

use super::TaskOutput;

/// Posture tracking on the velocity coordinates of a set of joints.
#[derive(Clone, Debug)]
pub struct PostureTask {
    rows: Vec<usize>,
    reference: DVector<f64>,
    reference_velocity: DVector<f64>,
    diff: DVector<f64>,
    d0: DMatrix<f64>,
    d1: DMatrix<f64>,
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
        let nv = model.nv();
        PostureTask {
            rows,
            reference: model.neutral().clone(),
            reference_velocity: DVector::zeros(nv),
            diff: DVector::zeros(nv),
            d0: DMatrix::zeros(nv, nv),
            d1: DMatrix::zeros(nv, nv),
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
        ddifference_dq1(model, q_ref, q, &mut self.d1);
        ddifference_dq0(model, q_ref, q, &mut self.d0);
        for (k, &r) in self.rows.iter().enumerate() {
            out.error[k] = self.diff[r];
            let mut ff = 0.0;
            for c in 0..self.d0.ncols() {
                out.jacobian[(k, c)] = self.d1[(r, c)];
                ff -= self.d0[(r, c)] * self.reference_velocity[c];
            }
            out.feedforward[k] = ff;
        }
    }
}
