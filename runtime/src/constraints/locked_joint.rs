//! [`LockedJoint`]: one joint held at a configuration (the right-hand side).
//!
//! Value: the joint's own coordinates `q_j` (its nq numbers, e.g. a free-flyer's
//! `(x, y, z, qx, qy, qz, qw)`). Error: `q_j ⊖ rhs`, the joint-space difference
//! `difference(rhs, q_j)` (its nv numbers), so the error is in the tangent space of the
//! joint. Jacobian: `d difference(rhs, q_j) / d q_j` on the joint's velocity columns, zero
//! elsewhere. The right-hand side is usually taken from a configuration.

use nalgebra::DMatrixViewMut;

use super::{
    zero_columns, ConstraintError, DifferentiableFunction, ExplicitForm, Requirements, Workspace,
};
use crate::math::JointSpace;
use crate::model::{Data, JointId, Model};

/// A joint locked at its right-hand side; see the module doc.
#[derive(Clone, Debug)]
pub struct LockedJoint {
    name: String,
    nv: usize,
    joint: JointId,
    space: JointSpace,
    idx_q: usize,
    idx_v: usize,
}

impl LockedJoint {
    /// Locks the joint `joint` of `model`. Fails for a mimic joint (no coordinate).
    pub fn new(name: &str, model: &Model, joint: JointId) -> Result<LockedJoint, ConstraintError> {
        let j = model.joint(joint);
        if j.nq == 0 {
            return Err(ConstraintError::MimicJoint {
                constraint: name.to_owned(),
                joint: j.name.clone(),
            });
        }
        Ok(LockedJoint {
            name: name.to_owned(),
            nv: model.nv(),
            joint,
            space: j.kind.space(),
            idx_q: j.idx_q,
            idx_v: j.idx_v,
        })
    }

    /// The locked joint.
    pub fn joint(&self) -> JointId {
        self.joint
    }
}

impl DifferentiableFunction for LockedJoint {
    fn name(&self) -> &str {
        &self.name
    }

    fn value_size(&self) -> usize {
        self.space.nq()
    }

    fn error_size(&self) -> usize {
        self.space.nv()
    }

    fn nv(&self) -> usize {
        self.nv
    }

    fn depends_on(&self, _model: &Model, joint: JointId) -> bool {
        joint == self.joint
    }

    fn requirements(&self) -> Requirements {
        Requirements::default()
    }

    fn default_rhs(&self, rhs: &mut [f64]) {
        self.space.neutral(rhs);
    }

    fn value(&self, _model: &Model, _data: &Data, q: &[f64], value: &mut [f64]) {
        let nq = self.space.nq();
        value[..nq].copy_from_slice(&q[self.idx_q..self.idx_q + nq]);
    }

    fn error(&self, _model: &Model, _data: &Data, q: &[f64], rhs: &[f64], error: &mut [f64]) {
        let nq = self.space.nq();
        self.space
            .difference(rhs, &q[self.idx_q..self.idx_q + nq], error);
    }

    fn jacobian(
        &self,
        _model: &Model,
        _data: &Data,
        q: &[f64],
        rhs: &[f64],
        _workspace: &mut Workspace,
        mut jacobian: DMatrixViewMut<'_, f64>,
    ) {
        let (nq, nv) = (self.space.nq(), self.space.nv());
        zero_columns(&mut jacobian);
        let block = self
            .space
            .ddifference_dq1(rhs, &q[self.idx_q..self.idx_q + nq]);
        for i in 0..nv {
            for k in 0..nv {
                jacobian[(i, self.idx_v + k)] = block[(i, k)];
            }
        }
    }

    fn explicit_form(&self, _model: &Model) -> Option<ExplicitForm> {
        Some(ExplicitForm::Locked { joint: self.joint })
    }
}
