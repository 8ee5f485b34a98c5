//! Hierarchical task-space control: stacks of tasks solved with strict priorities at 1 kHz.
//!
//! - [`HierarchicalSolver`]: eq. (5) of the Agimus paper, least squares in nested orthonormal
//!   null-space bases, with damping near singularities and velocity bounds as inequalities;
//!   [`ExplicitNullSpaceSolver`]: the classic formulation with explicit `nv × nv` null-space
//!   projector matrices, eq. (2a)/(2b), as a baseline. Both solve for a *velocity*; the
//!   configuration projectors (`crate::solver::Projector`, the execution's
//!   `crate::exec::ProjectorPort`) are another concept: they move a configuration onto a
//!   state's constraints.
//! - [`StackProblem`]: the Jacobians and desired velocities of one tick.
//!
//! Conventions: velocities live in the tangent space of the configuration space (`nv`
//! coordinates, free-flyer first as the model orders them), SI units (m, rad, s); level 0 has
//! the highest priority. Nothing here allocates once set up: every workspace is sized at
//! construction.

mod attachment;
mod clamping;
mod controller;
mod controller_build;
mod decomposition;
mod error;
mod explicit_null_space;
mod hierarchical;
mod joint_limits;
mod settings;
mod stack_problem;
mod tasks;

pub use attachment::Attachment;
pub use clamping::SolveReport;
pub use controller::{
    Controller, ControllerSettings, ControllerStatus, FingerPhase, ReferenceSource, References,
    StackTask, StepReport,
};
pub use error::ControlError;
pub use explicit_null_space::ExplicitNullSpaceSolver;
pub use hierarchical::HierarchicalSolver;
pub use joint_limits::set_joint_limit_bounds;
pub use settings::StackSolverSettings;
pub use stack_problem::{StackProblem, TaskLevel, VelocityBounds};
pub use tasks::{
    CenterOfMassTask, ErrorUnit, PostureTask, RelativePoseTask, SupportPolygon, Task, TaskOutput,
    TranslationAlongAxisTask,
};
