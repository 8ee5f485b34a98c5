//! [`DifferentiableFunction`]: a function of the configuration with an analytic Jacobian, the
//! building block of every numerical constraint.
//!
//! Conventions:
//! - A function has a *value* `f(q)` stored in `value_size` numbers (a vector, or the
//!   coordinates of a Lie-group element: a joint configuration, a pose `(x, y, z, qx, qy, qz,
//!   qw)`), and an *error* `f(q) ⊖ rhs ∈ ℝ^m`, `m = error_size`, for a right-hand side `rhs`
//!   of the value's kind. For vector values, `f(q) ⊖ rhs = f(q) - rhs` (the default
//!   [`DifferentiableFunction::error`]).
//! - The Jacobian is `d/dv (f(q ⊕ v) ⊖ rhs)` at `v = 0` (`m × nv`), with `⊕` the model's
//!   `integrate`: derivatives are taken in the tangent space at q, never in the coordinates
//!   of q.
//! - Evaluation is two-phase, as in Pinocchio: the caller brings the [`Data`] up to date at q
//!   for the [`Requirements`] of the function (see [`super::update_kinematics`]), then calls
//!   `value`/`error`/`jacobian`, which read it. Nothing allocates: the caller owns the
//!   output buffers and a [`Workspace`] of scratch matrices.

use std::fmt::Debug;

use nalgebra::{DMatrix, DMatrixViewMut};

use super::AttachedFrame;
use crate::model::{Data, JointId, Model};

/// What a function reads from the [`Data`]; the evaluating set computes the union once per
/// configuration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Requirements {
    /// Frame placements (forward kinematics); needed by every kinematic function.
    pub kinematics: bool,
    /// Centre-of-mass quantities.
    pub center_of_mass: bool,
}

impl Requirements {
    /// The union of two requirement sets.
    pub fn union(self, other: Requirements) -> Requirements {
        Requirements {
            kinematics: self.kinematics || other.kinematics,
            center_of_mass: self.center_of_mass || other.center_of_mass,
        }
    }
}

/// Scratch matrices shared by the functions of a set (sized for the model's nv once).
#[derive(Clone, Debug)]
pub struct Workspace {
    /// A 6 × nv frame Jacobian.
    pub jacobian_a: DMatrix<f64>,
    /// A second 6 × nv frame Jacobian.
    pub jacobian_b: DMatrix<f64>,
    /// A 3 × nv Jacobian (centre of mass).
    pub jacobian_c: DMatrix<f64>,
}

impl Workspace {
    /// A workspace for a model with `nv` velocity coordinates.
    pub fn new(nv: usize) -> Workspace {
        Workspace {
            jacobian_a: DMatrix::zeros(6, nv),
            jacobian_b: DMatrix::zeros(6, nv),
            jacobian_c: DMatrix::zeros(3, nv),
        }
    }
}

/// How a constraint `f(q) ⊖ rhs = 0` can be solved by substitution, as HPP's explicit
/// constraints are: some coordinates of q are then a function of the others, and a solver
/// may compute them instead of iterating on them.
// Built once per projector: the size difference of the variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum ExplicitForm {
    /// The coordinates of `joint` equal the right-hand side (a [`super::LockedJoint`]).
    Locked {
        /// The locked joint.
        joint: JointId,
    },
    /// `X_W1⁻¹ X_W2 = exp6(rhs)` for the pose of frame 1 and frame 2 (a full-mask
    /// [`super::RelativeTransformation`]: a grasp, a pregrasp or a grasp complement), where
    /// frame 2 moves with `joint` only, a free-flyer attached to the world: the joint's
    /// configuration is then the pose that puts frame 2 where frame 1 and the right-hand
    /// side say (an object held in a gripper follows the gripper).
    Attached {
        /// The reference frame (the gripper).
        frame1: AttachedFrame,
        /// The frame that follows it (the handle).
        frame2: AttachedFrame,
        /// The free-flyer root joint that frame 2 moves with.
        joint: JointId,
    },
}

/// A differentiable function of the configuration; see the module doc for the conventions.
pub trait DifferentiableFunction: Debug + Send + Sync {
    /// Name, for reports and messages (HPP's name when built from an artifact).
    fn name(&self) -> &str;

    /// Number of stored coordinates of a value (and of a right-hand side).
    fn value_size(&self) -> usize;

    /// Dimension `m` of the error (rows of the Jacobian).
    fn error_size(&self) -> usize;

    /// Number of velocity coordinates of the model the function was built for.
    fn nv(&self) -> usize;

    /// What the function reads from the [`Data`].
    fn requirements(&self) -> Requirements;

    /// Writes the default right-hand side (`value_size` numbers): zero for vector values, the
    /// identity element for Lie-group values.
    fn default_rhs(&self, rhs: &mut [f64]) {
        rhs.fill(0.0);
    }

    /// Writes `f(q)` (`value_size` numbers). `data` is up to date at `q`.
    fn value(&self, model: &Model, data: &Data, q: &[f64], value: &mut [f64]);

    /// Writes `f(q) ⊖ rhs` (`error_size` numbers). `data` is up to date at `q`.
    ///
    /// The default is `f(q) - rhs`, for functions whose value is a vector
    /// (`value_size == error_size`).
    fn error(&self, model: &Model, data: &Data, q: &[f64], rhs: &[f64], error: &mut [f64]) {
        self.value(model, data, q, error);
        for (e, r) in error.iter_mut().zip(rhs) {
            *e -= r;
        }
    }

    /// Writes `d/dv (f(q ⊕ v) ⊖ rhs)` at `v = 0` into `jacobian` (`error_size × nv`, every
    /// entry written). `data` is up to date at `q`.
    fn jacobian(
        &self,
        model: &Model,
        data: &Data,
        q: &[f64],
        rhs: &[f64],
        workspace: &mut Workspace,
        jacobian: DMatrixViewMut<'_, f64>,
    );

    /// Whether `f(q)` may change when the coordinates of `joint` change and the others do
    /// not. `false` is a promise (a solver that changes only those coordinates need not
    /// evaluate the function again); the default, `true`, promises nothing.
    fn depends_on(&self, _model: &Model, _joint: JointId) -> bool {
        true
    }

    /// The form in which `f(q) ⊖ rhs = 0` can be solved by substitution, if it can (by
    /// default it cannot). A solver may use it or ignore it: the zero set is the same.
    fn explicit_form(&self, _model: &Model) -> Option<ExplicitForm> {
        None
    }
}

/// Sets every entry of a Jacobian block to zero, column by column (each column of a row
/// block of a column-major matrix is contiguous; nalgebra's `fill` walks an iterator).
pub(crate) fn zero_columns(jacobian: &mut DMatrixViewMut<'_, f64>) {
    for k in 0..jacobian.ncols() {
        jacobian.column_mut(k).as_mut_slice().fill(0.0);
    }
}
