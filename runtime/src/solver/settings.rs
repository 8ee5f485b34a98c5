//! [`ProjectorSettings`]: iteration bounds, line search and rank decisions of the
//! Newton-Raphson projector.

use super::RankSettings;

/// Settings of [`super::Projector`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectorSettings {
    /// Largest number of Newton steps.
    pub max_iterations: usize,
    /// Rank decision and damping of the hierarchical least-squares step.
    pub rank: RankSettings,
    /// Armijo sufficient-decrease constant `c`: a step of length `α` is accepted when the
    /// squared error drops to at most `(1 - 2 c α)` times its value (unitless, in (0, 0.5)).
    pub armijo: f64,
    /// Number of halvings of the step before the line search gives up on decreasing the
    /// error (the smallest step is `2^-max_halvings`).
    pub max_halvings: u32,
    /// Largest norm of a Newton step in the tangent space (m and rad mixed); longer steps
    /// are scaled down before the line search. `f64::INFINITY` disables it.
    pub max_step_norm: f64,
    /// Number of consecutive steps without sufficient decrease (no step length met the
    /// Armijo condition; the smallest one was taken because it decreased the error a
    /// little) after which the projection stops with [`super::FailureReason::Stalled`]:
    /// the iterate is crawling into a local minimum of the error off the manifold, where
    /// the remaining iterations would be spent for nothing. `usize::MAX` disables it.
    pub max_stalled_steps: usize,
    /// Whether to clamp configurations to the model's joint bounds after every step.
    pub saturate: bool,
    /// Whether to solve the constraints that have an explicit form (locked joints, grasps of
    /// free-flying objects) by substitution instead of by Newton steps.
    pub explicit: bool,
}

impl Default for ProjectorSettings {
    fn default() -> Self {
        ProjectorSettings {
            max_iterations: 40,
            rank: RankSettings::default(),
            armijo: 1e-4,
            max_halvings: 10,
            max_step_norm: 1.0,
            max_stalled_steps: 3,
            saturate: true,
            explicit: true,
        }
    }
}
