//! [`ConstraintError`]: why a constraint or a constraint set could not be built.

use thiserror::Error;

/// Why a constraint, or a constraint set, could not be built from its definition.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ConstraintError {
    /// A frame named by the constraint is not in the model.
    #[error("constraint `{constraint}`: frame `{frame}` is not in the model")]
    UnknownFrame {
        /// Constraint name.
        constraint: String,
        /// The missing frame.
        frame: String,
    },
    /// A joint named by the constraint is not in the model.
    #[error("constraint `{constraint}`: joint `{joint}` is not in the model")]
    UnknownJoint {
        /// Constraint name.
        constraint: String,
        /// The missing joint.
        joint: String,
    },
    /// A body (robot, object) named by the constraint is not in the model.
    #[error("constraint `{constraint}`: body `{body}` is not in the model")]
    UnknownBody {
        /// Constraint name.
        constraint: String,
        /// The missing body.
        body: String,
    },
    /// A contact surface named by the constraint is not among the known contacts.
    #[error("constraint `{constraint}`: contact surface `{contact}` is not defined")]
    UnknownContact {
        /// Constraint name.
        constraint: String,
        /// The missing contact.
        contact: String,
    },
    /// A contact polygon cannot define a contact frame.
    #[error("contact polygon `{contact}` is degenerate: {reason}")]
    DegeneratePolygon {
        /// Contact name.
        contact: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A list that must not be empty is empty (contacts, feet, mask rows).
    #[error("constraint `{constraint}`: no {what} given")]
    Empty {
        /// Constraint name.
        constraint: String,
        /// What is missing ("object contacts", "feet", "mask rows").
        what: &'static str,
    },
    /// A locked joint is a mimic joint (it has no coordinate of its own).
    #[error(
        "constraint `{constraint}`: joint `{joint}` mimics another joint and has no coordinate"
    )]
    MimicJoint {
        /// Constraint name.
        constraint: String,
        /// The mimic joint.
        joint: String,
    },
    /// A robot whose centre of mass is constrained has no mass.
    #[error("constraint `{constraint}`: body `{body}` has no mass")]
    Massless {
        /// Constraint name.
        constraint: String,
        /// The massless body.
        body: String,
    },
    /// A length or distance parameter is not a finite number (or is negative).
    #[error(
        "constraint `{constraint}`: {parameter} = {value_m} m is not a finite non-negative length"
    )]
    InvalidLength {
        /// Constraint name.
        constraint: String,
        /// Parameter name ("margin_m", "distance_m", "clearance_m").
        parameter: &'static str,
        /// The value given (m).
        value_m: f64,
    },
    /// A vector has the wrong length (a right-hand side, a configuration).
    #[error("{what}: expected length {expected}, found {found}")]
    DimensionMismatch {
        /// What was given.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// A priority level index beyond the set's levels.
    #[error("priority level {level} does not exist (the set has {levels} levels)")]
    NoSuchLevel {
        /// Level asked for.
        level: usize,
        /// Number of levels.
        levels: usize,
    },
    /// A constraint was built for a model with another number of velocity coordinates.
    #[error(
        "constraint `{constraint}` was built for nv = {expected}, the set is for nv = {found}"
    )]
    ModelMismatch {
        /// Constraint name.
        constraint: String,
        /// nv of the constraint's model.
        expected: usize,
        /// nv of the set's model.
        found: usize,
    },
}
