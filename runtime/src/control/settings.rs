//! [`StackSolverSettings`]: rank decision, singular-value damping and bound handling of the
//! hierarchical solvers.
//!
//! Conventions: singular values are those of `J_i K_i` (task units per unit of velocity,
//! e.g. m/rad for a position task, rad/rad for a posture task). The rank tolerance is
//! relative to the largest singular value of the level; the damping threshold and the damping
//! itself are absolute, in the same units as the singular values.

/// Numerical settings of [`super::HierarchicalSolver`] and [`super::ExplicitNullSpaceSolver`].
///
/// **Rank.** A singular value `σ_k` of a level counts (is part of the level's range) when
/// `σ_k > max(rank_tolerance · σ_max, singular_value_floor)`; the others are treated as exact
/// zeros and their directions stay in the null space given to the levels below.
///
/// **Damping.** A counted singular value `σ` is inverted as `σ / (σ² + μ(σ)²)` with
/// `μ(σ)² = max_damping² · (1 − (σ / damping_threshold)²)` when `σ < damping_threshold`, and
/// `μ = 0` above it. The inverse gain is therefore exactly `1/σ` away from singularities, is a
/// continuous function of `σ`, goes to zero as `σ → 0`, and never exceeds about
/// `1 / max_damping`; so a near-singular task yields a bounded velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackSolverSettings {
    /// Relative rank tolerance (dimensionless). Default `1e-8`.
    pub rank_tolerance: f64,
    /// Absolute floor under which a singular value is always zero. Default `1e-10`.
    pub singular_value_floor: f64,
    /// Singular value under which damping starts (task units per velocity unit). Default `1e-2`.
    pub damping_threshold: f64,
    /// Damping `μ` reached at `σ = 0` (same units). Default `1e-2`.
    pub max_damping: f64,
    /// Maximum number of sweeps of the one-sided Jacobi SVD. Default 60 (convergence is
    /// quadratic; preconditioned by a pivoted QR it typically takes 3 to 6 sweeps).
    pub max_jacobi_sweeps: usize,
    /// Slack allowed on velocity bounds before a coordinate is clamped (velocity units).
    /// Default `1e-12`.
    pub bound_tolerance: f64,
}

impl Default for StackSolverSettings {
    fn default() -> Self {
        StackSolverSettings {
            rank_tolerance: 1e-8,
            singular_value_floor: 1e-10,
            damping_threshold: 1e-2,
            max_damping: 1e-2,
            max_jacobi_sweeps: 60,
            bound_tolerance: 1e-12,
        }
    }
}

impl StackSolverSettings {
    /// Settings without damping (plain pseudo-inverse above the rank tolerance); used by tests
    /// that compare with exact least-squares solutions.
    pub fn undamped() -> Self {
        StackSolverSettings {
            damping_threshold: 0.0,
            max_damping: 0.0,
            ..StackSolverSettings::default()
        }
    }

    /// The gain `g(σ) = 1 / (σ² + μ(σ)²)` such that the damped inverse of `σ` is `σ · g(σ)`.
    #[inline]
    pub(crate) fn inverse_gain(&self, sigma: f64) -> f64 {
        let s2 = sigma * sigma;
        if sigma >= self.damping_threshold {
            1.0 / s2
        } else {
            let ratio = sigma / self.damping_threshold;
            let mu2 = self.max_damping * self.max_damping * (1.0 - ratio * ratio);
            1.0 / (s2 + mu2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damped_inverse_is_continuous_and_bounded() {
        let s = StackSolverSettings::default();
        // Exactly 1/σ above the threshold.
        assert_eq!(s.inverse_gain(0.5) * 0.5, 2.0);
        // Continuous at the threshold.
        let below = s.inverse_gain(s.damping_threshold * (1.0 - 1e-9)) * s.damping_threshold;
        let above = 1.0 / s.damping_threshold;
        assert!((below - above).abs() / above < 1e-6);
        // Bounded by about 1/μ_max everywhere below.
        for k in 1..1000 {
            let sigma = s.damping_threshold * k as f64 / 1000.0;
            assert!(sigma * s.inverse_gain(sigma) <= 1.0 / s.max_damping + 1e-9);
        }
    }
}
