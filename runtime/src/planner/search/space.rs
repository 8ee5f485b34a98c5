//! [`ConfigurationSpace`]: what the planner needs of the configuration space.
//!
//! Conventions: configurations have length `nq`, tangent vectors length `nv`;
//! `difference(q0, q1)` is `q1 ⊖ q0` (so that `q0 ⊕ (q1 ⊖ q0) = q1`), `interpolate(q0, q1,
//! t)` is `q0 ⊕ t (q1 ⊖ q0)`, `distance` is a norm of the difference. Rotations are
//! quaternions (x, y, z, w). Sampling respects the bounds, free-flyer translations included.

use rand_chacha::ChaCha8Rng;

/// A configuration space with sampling, distance and geodesic interpolation.
pub trait ConfigurationSpace {
    /// Length of a configuration.
    fn nq(&self) -> usize;
    /// Dimension of the tangent space.
    fn nv(&self) -> usize;
    /// A uniformly random configuration within the sampling bounds.
    fn random_configuration(&self, rng: &mut ChaCha8Rng, out: &mut [f64]);
    /// Distance between two configurations (a norm of `q1 ⊖ q0`).
    fn distance(&self, q0: &[f64], q1: &[f64]) -> f64;
    /// `out = q0 ⊕ t (q1 ⊖ q0)`.
    fn interpolate(&self, q0: &[f64], q1: &[f64], t: f64, out: &mut [f64]);
    /// `out = q1 ⊖ q0` (length nv).
    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]);
    /// Velocity limits (length nv; rad/s or m/s; `+∞` when unknown).
    fn velocity_limits(&self) -> &[f64];
}
