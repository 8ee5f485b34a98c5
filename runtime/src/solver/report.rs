//! [`ProjectionReport`]: the outcome of one projection.

/// Why a projection failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FailureReason {
    /// The iteration bound was reached with a level above its threshold.
    MaxIterations,
    /// No step along the Newton direction decreased the error (a local minimum of the
    /// squared error off the manifold, or a singular configuration).
    NoDescent,
    /// `max_stalled_steps` consecutive steps decreased the error by less than the Armijo
    /// condition asks (a local minimum of the squared error approached, not the manifold).
    Stalled,
    /// The error or the configuration became NaN or infinite.
    NonFinite,
}

/// The outcome of [`super::Projector::project`]. Per-constraint residuals are in
/// [`super::Projector::residuals`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectionReport {
    /// Whether every required level is under its threshold.
    pub success: bool,
    /// Newton steps taken.
    pub iterations: usize,
    /// Norm of the stacked error of the required levels at the returned configuration.
    pub error_norm: f64,
    /// The first required level above its threshold (`None` on success).
    pub worst_level: Option<usize>,
    /// Why it failed (`None` on success).
    pub failure: Option<FailureReason>,
}
