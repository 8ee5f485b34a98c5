//! [`SolverError`]: misuse of a projector (wrong sizes, bad settings). Failing to converge is
//! not an error: it is reported in a [`super::ProjectionReport`].

use thiserror::Error;

/// Why a projection could not even start.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SolverError {
    /// A vector has the wrong length.
    #[error("{what}: expected length {expected}, found {found}")]
    DimensionMismatch {
        /// What was given ("configuration", ...).
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// The constraint set was built for another model.
    #[error("the constraint set is for nq = {set_nq}, nv = {set_nv}; the model has nq = {model_nq}, nv = {model_nv}")]
    ModelMismatch {
        /// nq of the set.
        set_nq: usize,
        /// nv of the set.
        set_nv: usize,
        /// nq of the model.
        model_nq: usize,
        /// nv of the model.
        model_nv: usize,
    },
    /// The constraint set refused the operation.
    #[error(transparent)]
    Constraint(#[from] crate::constraints::ConstraintError),
    /// A setting is out of its range.
    #[error("setting `{name}` = {value} is out of range ({range})")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range.
        range: &'static str,
    },
}
