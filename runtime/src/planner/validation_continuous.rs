//! [`ContinuousValidator`]: certified continuous collision checking of a path (HPP's
//! progressive continuous validation).
//!
//! At a sample t where pair k has signed distance s_k and margin m_k, its clearance
//! `c_k = s_k - m_k` cannot vanish before `t + c_k / ρ_k`, where ρ_k bounds how fast the
//! pair's distance can change ([`MotionBounds`]). Each pair is re-evaluated only when its
//! certified interval ends; the path parameter jumps to the earliest such end. The path is
//! declared valid only if every pair is certified up to t = 1. A pair whose clearance at a
//! sample is below `tolerance_m` while it still moves stops the progress: the path is
//! declared invalid there (a conservative answer: a path grazing an obstacle closer than the
//! tolerance is refused, and a path that is valid is never refused because of sampling).
//! Pairs that no joint of the path moves apart are checked once.
//!
//! Conventions: the path parameter t ∈ [0, 1]; lengths in m; speeds per unit t.
//! [`PathValidation::valid_until`] is the end of the certified prefix: the path is
//! collision-free on `[0, valid_until)` (the whole of `[0, 1]` when valid).

use crate::geometry::{
    first_collision, pair_aabb_distance, pair_collides, pair_signed_distance, Collision,
    CollisionPairs, GeometryData, GeometryModel,
};
use crate::model::configuration::{difference, interpolate};
use crate::model::{forward_kinematics, Data, Model};

use super::validation_bounds::joint_speeds;
use super::{JointSpeed, MotionBounds, ValidationError};

/// Relative accuracy of the narrow-phase distances (parry's GJK stops within about 1e-7
/// of the distance): clearances are shrunk by this fraction before computing intervals.
const DISTANCE_RELATIVE_ACCURACY: f64 = 1e-6;

/// A path `t ↦ q(t)` on `[0, 1]` with a bound on its velocity.
pub trait ConfigurationPath {
    /// Writes `q(t)` (length nq) into `out`, for `t ∈ [0, 1]`.
    fn configuration(&self, model: &Model, t: f64, out: &mut [f64]);

    /// Writes bounds on `|dq/dt|` per velocity coordinate (length nv, tangent coordinates
    /// as in [`crate::math::JointSpace`]) valid on the whole of `[0, 1]` into `out`.
    fn velocity_bound(&self, model: &Model, out: &mut [f64]);
}

/// The straight interpolation `q(t) = q0 ⊕ t (q1 ⊖ q0)` (geodesic for free-flyers), whose
/// velocity is the constant `q1 ⊖ q0`.
#[derive(Clone, Copy, Debug)]
pub struct StraightPath<'a> {
    /// Start configuration (length nq).
    pub q0: &'a [f64],
    /// End configuration (length nq).
    pub q1: &'a [f64],
}

impl ConfigurationPath for StraightPath<'_> {
    fn configuration(&self, model: &Model, t: f64, out: &mut [f64]) {
        interpolate(model, self.q0, self.q1, t, out);
    }

    fn velocity_bound(&self, model: &Model, out: &mut [f64]) {
        difference(model, self.q0, self.q1, out);
        for v in out.iter_mut() {
            *v = v.abs();
        }
    }
}

/// Settings of continuous validation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousOptions {
    /// Smallest clearance (m) above a pair's margin at which progress continues while the
    /// pair moves; below it the path is declared invalid at that parameter.
    pub tolerance_m: f64,
    /// Most samples (forward kinematics + due pairs) per path before giving up (the path
    /// is then declared invalid at the last sample).
    pub max_samples: usize,
    /// Fraction of the remaining path (unitless, in [0, 1]) within which a pair whose
    /// certified interval ends is re-evaluated at the current sample rather than at a sample
    /// of its own. 0 evaluates each pair exactly when due (most samples, fewest distance
    /// queries).
    pub lookahead: f64,
}

impl Default for ContinuousOptions {
    fn default() -> Self {
        ContinuousOptions {
            tolerance_m: 1e-4,
            max_samples: 100_000,
            lookahead: 0.2,
        }
    }
}

/// Why a path was declared invalid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum PathFailureKind {
    /// The pair collides at the sample (distance below its margin).
    Collision,
    /// The pair's clearance fell below the tolerance while it was still moving.
    ClearanceBelowTolerance,
    /// [`ContinuousOptions::max_samples`] samples were used.
    SampleLimit,
}

/// Where and why a path failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathFailure {
    /// The path parameter of the failing sample.
    pub t: f64,
    /// What happened.
    pub kind: PathFailureKind,
    /// The pair responsible (`None` for [`PathFailureKind::SampleLimit`]).
    pub collision: Option<Collision>,
}

/// The result of validating a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathValidation {
    /// End of the certified collision-free prefix `[0, valid_until)`; 1 when valid.
    pub valid_until: f64,
    /// The last sample parameter at which every evaluated pair was clear by at least the
    /// tolerance (a configuration safe to keep, `≤ valid_until`); 1 when valid.
    pub last_clear_sample: f64,
    /// `None` when the whole path is valid.
    pub failure: Option<PathFailure>,
    /// Number of samples (forward kinematics evaluations) used.
    pub samples: usize,
}

impl PathValidation {
    /// Whether the whole path is collision-free.
    #[inline]
    pub fn is_valid(&self) -> bool {
        self.failure.is_none()
    }
}

/// Scratch and precomputed bounds of continuous validation for one pair set.
#[derive(Clone, Debug)]
pub struct ContinuousValidator {
    bounds: MotionBounds,
    options: ContinuousOptions,
    data: Data,
    geometry_data: GeometryData,
    q: Vec<f64>,
    v_abs: Vec<f64>,
    speeds: Vec<JointSpeed>,
    rates: Vec<f64>,
    next: Vec<f64>,
}

impl ContinuousValidator {
    /// Precomputes the motion bounds of `pairs` and allocates the scratch.
    pub fn new(
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        options: ContinuousOptions,
    ) -> Result<ContinuousValidator, ValidationError> {
        Ok(ContinuousValidator {
            bounds: MotionBounds::new(model, geometry, pairs)?,
            options,
            data: Data::new(model),
            geometry_data: GeometryData::new(geometry),
            q: vec![0.0; model.nq()],
            v_abs: vec![0.0; model.nv()],
            speeds: vec![JointSpeed::default(); model.joints().len()],
            rates: vec![0.0; pairs.len()],
            next: vec![0.0; pairs.len()],
        })
    }

    /// The options in use.
    #[inline]
    pub fn options(&self) -> &ContinuousOptions {
        &self.options
    }

    /// Validates the straight segment `q0 → q1`.
    pub fn validate_segment(
        &mut self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        q0: &[f64],
        q1: &[f64],
    ) -> PathValidation {
        self.validate_path(model, geometry, pairs, &StraightPath { q0, q1 })
    }

    /// Validates `path` for `pairs` (the same pair set the validator was made for).
    ///
    /// # Panics
    /// If `pairs` has a different number of pairs than the set the validator was made for.
    pub fn validate_path(
        &mut self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        path: &dyn ConfigurationPath,
    ) -> PathValidation {
        assert_eq!(
            pairs.len(),
            self.rates.len(),
            "validator made for another pair set"
        );
        path.velocity_bound(model, &mut self.v_abs);
        joint_speeds(model, &self.v_abs, &mut self.speeds);
        for k in 0..pairs.len() {
            self.rates[k] = self.bounds.pair_rate(k, &self.speeds);
            self.next[k] = 0.0;
        }
        let tolerance = self.options.tolerance_m;
        let lookahead = self.options.lookahead.clamp(0.0, 1.0);
        let mut t = 0.0;
        let mut last_clear_sample = 0.0;
        let mut samples = 0;
        loop {
            path.configuration(model, t, &mut self.q);
            forward_kinematics(model, &mut self.data, &self.q);
            self.geometry_data.update_placements(geometry, &self.data);
            samples += 1;
            if t == 0.0 {
                // Start configuration: one broad-phase check catches any collision early.
                if let Some(c) = first_collision(geometry, &self.geometry_data, pairs) {
                    return failed(0.0, 0.0, PathFailureKind::Collision, Some(c), samples);
                }
            }
            let remaining = 1.0 - t;
            // Pairs due soon are evaluated now as well: an earlier evaluation never ends
            // before the current interval does, and it saves forward-kinematics samples.
            let due = t + lookahead * remaining;
            for (k, pair) in pairs.pairs().iter().enumerate() {
                if self.next[k] > due {
                    continue;
                }
                let rate = self.rates[k];
                let collision = Collision {
                    pair: k,
                    a: pair.a,
                    b: pair.b,
                };
                if rate == 0.0 {
                    // Never moves relative: valid along the whole path iff valid now.
                    if pair_collides(geometry, &self.geometry_data, pair) {
                        return failed(
                            t,
                            last_clear_sample,
                            PathFailureKind::Collision,
                            Some(collision),
                            samples,
                        );
                    }
                    self.next[k] = f64::INFINITY;
                    continue;
                }
                // Cheap lower bound first: the AABB distance.
                let aabb_clearance = pair_aabb_distance(&self.geometry_data, pair) - pair.margin_m;
                if aabb_clearance > rate * remaining {
                    self.next[k] = f64::INFINITY;
                    continue;
                }
                let signed = pair_signed_distance(geometry, &self.geometry_data, pair);
                // GJK stops within a relative accuracy; never trust more than the lower end.
                let clearance = signed - signed.abs() * DISTANCE_RELATIVE_ACCURACY - pair.margin_m;
                // The narrow-phase collision test decides the failure's kind near contact
                // only: a nonnegative clearance of at least the tolerance already says the pair is
                // apart by more than its margin.
                let near = clearance < tolerance;
                if clearance < 0.0 || (near && pair_collides(geometry, &self.geometry_data, pair)) {
                    return failed(
                        t,
                        last_clear_sample,
                        PathFailureKind::Collision,
                        Some(collision),
                        samples,
                    );
                }
                if near {
                    return failed(
                        t,
                        last_clear_sample,
                        PathFailureKind::ClearanceBelowTolerance,
                        Some(collision),
                        samples,
                    );
                }
                self.next[k] = t + clearance / rate;
            }
            last_clear_sample = t;
            let t_next = self.next.iter().copied().fold(f64::INFINITY, f64::min);
            if t_next > 1.0 {
                return PathValidation {
                    valid_until: 1.0,
                    last_clear_sample: 1.0,
                    failure: None,
                    samples,
                };
            }
            if samples >= self.options.max_samples {
                return failed(
                    t_next,
                    last_clear_sample,
                    PathFailureKind::SampleLimit,
                    None,
                    samples,
                );
            }
            t = t_next;
        }
    }
}

fn failed(
    t: f64,
    last_clear_sample: f64,
    kind: PathFailureKind,
    collision: Option<Collision>,
    samples: usize,
) -> PathValidation {
    PathValidation {
        valid_until: t,
        last_clear_sample,
        failure: Some(PathFailure { t, kind, collision }),
        samples,
    }
}
