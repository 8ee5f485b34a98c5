//! [`Task`]: one task of a stack — an error `e(q, t)` to regulate to zero, its Jacobian
//! `∂e/∂q` (in the tangent space, `dim × nv`) and a feed-forward from its moving reference —
//! and [`TaskOutput`], the rows of a stack level it writes into.
//!
//! Conventions: the desired task velocity is `ė* = −λ e + feed-forward` (λ the gain, 1/s);
//! error units are the task's (m, rad). [`Task::evaluate`] expects forward kinematics to have
//! been run at `q` in `data` (the controller runs it once per tick).

use nalgebra::{DMatrix, DVector, Dyn, MatrixViewMut, U1};

use crate::model::{Data, Model};

use super::{CenterOfMassTask, PostureTask, RelativePoseTask, TranslationAlongAxisTask};

/// Where a task writes: its rows of a level's error, Jacobian and feed-forward.
#[derive(Debug)]
pub struct TaskOutput<'a> {
    /// Error rows (`dim`).
    pub error: &'a mut [f64],
    /// Jacobian rows (`dim × nv`).
    pub jacobian: MatrixViewMut<'a, f64, Dyn, Dyn, U1, Dyn>,
    /// Feed-forward rows (`dim`).
    pub feedforward: &'a mut [f64],
}

/// The unit of a task's error row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorUnit {
    /// Metres (a translation, a prismatic joint).
    Metre,
    /// Radians (a rotation, a revolute joint).
    Radian,
}

impl ErrorUnit {
    /// The units, in the order of [`crate::control::Controller::error_norms_by_unit`].
    pub const ALL: [ErrorUnit; 2] = [ErrorUnit::Metre, ErrorUnit::Radian];

    /// The symbol (`m`, `rad`).
    pub fn symbol(self) -> &'static str {
        match self {
            ErrorUnit::Metre => "m",
            ErrorUnit::Radian => "rad",
        }
    }
}

/// The unit of velocity coordinate `iv` of `model` (a free-flyer's or planar joint's
/// translation in m, its rotation in rad; a prismatic joint in m, others in rad).
fn velocity_unit(model: &Model, iv: usize) -> ErrorUnit {
    use crate::model::JointKind;
    for j in model.joints() {
        let nv = j.kind.space().nv();
        if iv >= j.idx_v && iv < j.idx_v + nv {
            let k = iv - j.idx_v;
            return match j.kind {
                JointKind::Prismatic { .. } => ErrorUnit::Metre,
                JointKind::FreeFlyer if k < 3 => ErrorUnit::Metre,
                JointKind::Planar if k < 2 => ErrorUnit::Metre,
                _ => ErrorUnit::Radian,
            };
        }
    }
    ErrorUnit::Radian
}

/// A task of a stack.
///
/// Stored by value: a stack is built once per segment and evaluated every tick, so the size
/// of the largest variant costs nothing while a box would add an indirection to the hot loop.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum Task {
    /// Pose of a frame relative to another or to the world (frame pose, foot placement,
    /// grasp held).
    RelativePose(RelativePoseTask),
    /// Centre of mass (balance).
    CenterOfMass(CenterOfMassTask),
    /// Joint posture (whole body, or finger joints of a gripper).
    Posture(PostureTask),
    /// Displacement of a frame along a world axis (lift, lower).
    TranslationAlongAxis(TranslationAlongAxisTask),
}

impl Task {
    /// Number of rows.
    pub fn dim(&self) -> usize {
        match self {
            Task::RelativePose(t) => t.dim(),
            Task::CenterOfMass(t) => t.dim(),
            Task::Posture(t) => t.dim(),
            Task::TranslationAlongAxis(t) => t.dim(),
        }
    }

    /// The unit of every error row (allocates: for set-up, not for the tick).
    pub fn row_units(&self, model: &Model) -> Vec<ErrorUnit> {
        match self {
            Task::RelativePose(t) => t
                .rows()
                .iter()
                .map(|&k| {
                    if k < 3 {
                        ErrorUnit::Metre
                    } else {
                        ErrorUnit::Radian
                    }
                })
                .collect(),
            Task::CenterOfMass(t) => vec![ErrorUnit::Metre; t.dim()],
            Task::Posture(t) => t
                .rows()
                .iter()
                .map(|&iv| velocity_unit(model, iv))
                .collect(),
            Task::TranslationAlongAxis(t) => vec![ErrorUnit::Metre; t.dim()],
        }
    }

    /// Writes error, Jacobian and feed-forward at `q` (forward kinematics at `q` in `data`).
    pub fn evaluate(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        out: &mut TaskOutput<'_>,
    ) {
        match self {
            Task::RelativePose(t) => t.evaluate(model, data, out),
            Task::CenterOfMass(t) => t.evaluate_from_placements(model, data, out),
            Task::Posture(t) => t.evaluate(model, q, out),
            Task::TranslationAlongAxis(t) => t.evaluate(model, data, out),
        }
    }

    /// Evaluates into freshly allocated buffers (for tests and tools, not for the tick):
    /// returns `(e, J, feed-forward)`.
    pub fn evaluate_owned(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
    ) -> (DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let dim = self.dim();
        let mut e = DVector::zeros(dim);
        let mut j = DMatrix::zeros(dim, model.nv());
        let mut ff = DVector::zeros(dim);
        crate::model::forward_kinematics(model, data, q);
        let mut out = TaskOutput {
            error: e.as_mut_slice(),
            jacobian: j.rows_mut(0, dim),
            feedforward: ff.as_mut_slice(),
        };
        self.evaluate(model, data, q, &mut out);
        (e, j, ff)
    }
}
