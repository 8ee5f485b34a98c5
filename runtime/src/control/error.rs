//! [`ControlError`]: what can go wrong when setting up or running a controller.
//!
//! Conventions: dimensions are counts of rows (task coordinates) or columns (velocity
//! coordinates, `nv`); velocities in SI units (m/s, rad/s).

use thiserror::Error;

/// Errors of the control layer (solvers, tasks, controllers).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ControlError {
    /// A stack level's Jacobian does not have the size the solver was set up for.
    #[error(
        "level {level}: Jacobian is {rows} × {cols}, expected {expected_rows} × {expected_cols}"
    )]
    JacobianSize {
        /// Index of the level (0 = highest priority).
        level: usize,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// Rows expected (the level's dimension given at set-up).
        expected_rows: usize,
        /// Columns expected (`nv`).
        expected_cols: usize,
    },
    /// A stack level's desired velocity does not have as many rows as its Jacobian.
    #[error("level {level}: desired task velocity has {found} rows, expected {expected}")]
    DesiredSize {
        /// Index of the level.
        level: usize,
        /// Rows found.
        found: usize,
        /// Rows expected.
        expected: usize,
    },
    /// The problem has a different number of levels than the solver was set up for.
    #[error("stack has {found} levels, the solver was set up for {expected}")]
    LevelCount {
        /// Levels found.
        found: usize,
        /// Levels expected.
        expected: usize,
    },
    /// A vector does not have the length `nv` (or `nq`) it must have.
    #[error("{what} has length {found}, expected {expected}")]
    VectorSize {
        /// Which vector.
        what: &'static str,
        /// Length found.
        found: usize,
        /// Length expected.
        expected: usize,
    },
    /// A Jacobian or desired velocity contains NaN or an infinity.
    #[error("level {level}: Jacobian or desired velocity is not finite")]
    NonFinite {
        /// Index of the level.
        level: usize,
    },
    /// A velocity bound interval is empty or not a number.
    #[error("velocity bound {index}: lower {lower_per_s} > upper {upper_per_s} (units/s)")]
    InvalidBounds {
        /// Velocity coordinate.
        index: usize,
        /// Lower bound (m/s or rad/s).
        lower_per_s: f64,
        /// Upper bound (m/s or rad/s).
        upper_per_s: f64,
    },
    /// A time step that is not strictly positive and finite.
    #[error("time step {dt_s} s is not strictly positive")]
    InvalidTimeStep {
        /// The time step (s).
        dt_s: f64,
    },
    /// A frame named by a controller definition is not in the model.
    #[error("unknown frame `{name}`")]
    UnknownFrame {
        /// The name looked up.
        name: String,
    },
    /// A joint named by a controller definition is not in the model.
    #[error("unknown joint `{name}`")]
    UnknownJoint {
        /// The name looked up.
        name: String,
    },
    /// A robot (body) named by a controller definition is not in the model.
    #[error("unknown robot `{name}`")]
    UnknownBody {
        /// The name looked up.
        name: String,
    },
    /// A contact surface named by a controller definition is not in the artifact.
    #[error("unknown contact surface `{name}`")]
    UnknownContact {
        /// The name looked up.
        name: String,
    },
    /// A task's gain is negative or not finite.
    #[error("task `{task}`: gain {gain_per_s} 1/s is not a finite non-negative number")]
    InvalidGain {
        /// Task name.
        task: String,
        /// The gain (1/s).
        gain_per_s: f64,
    },
    /// A controller with no task at all.
    #[error("controller `{controller}` has no task")]
    EmptyStack {
        /// Controller name.
        controller: String,
    },
    /// The support polygon of a centre-of-mass task cannot be formed (fewer than 3
    /// non-collinear points).
    #[error("task `{task}`: the feet do not make a support polygon")]
    DegenerateSupport {
        /// Task name.
        task: String,
    },
}
