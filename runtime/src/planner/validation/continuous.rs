//! [`ContinuousValidator`]: certified continuous collision checking of a path (HPP's
//! progressive continuous validation).
//!
//! Conventions: the path parameter t ∈ [0, 1]; lengths in m; speeds per unit t.
//! [`PathValidation::valid_until`] is the end of the certified prefix: the path is
//! collision-free on `[0, valid_until)` (the whole of `[0, 1]` when valid). A verdict is
//! a function of the path alone: the warm starts of the distance bounds are kept along one
//! path, never from one path to the next (several validators of one pair set, on several
//! threads, answer alike).
//!
//! # Method
//!
//! At a sample t where pair k has signed distance s_k and margin m_k, its clearance `c_k =
//! s_k - m_k` cannot vanish before `t + c_k / ρ_k`, where ρ_k bounds how fast the pair's
//! distance can change ([`MotionBounds`]). Each pair is re-evaluated only when its
//! certified interval ends; the path parameter jumps to the earliest such end. The path is
//! declared valid only if every pair is certified up to t = 1. A pair whose clearance at a
//! sample is below `tolerance_m` while it still moves stops the progress: the path is
//! declared invalid there (a conservative answer: a path grazing an obstacle closer than
//! the tolerance is refused, and a path that is valid is never refused because of
//! sampling). Pairs that no joint of the path moves apart are checked once.
//!
//! A path may be made of `n` pieces of equal parameter length `1/n` (a polyline: one
//! straight segment per piece), each with its own velocity bound: a pair's interval then
//! runs until the integral of its piecewise-constant rate reaches its clearance, so a pair
//! far from contact is certified across many pieces by one distance query, and each
//! configuration is sampled once instead of once per segment end.

use std::ops::Range;

use parry3d_f64::math::Vector;

use crate::geometry::{
    first_collision, pair_aabb_distance, pair_collides, pair_distance_lower_bound,
    pair_signed_distance, Collision, CollisionPair, CollisionPairs, GeometryData, GeometryModel,
};
use crate::model::configuration::{difference, interpolate};
use crate::model::{forward_kinematics, Data, JointId, Model};

use crate::planner::joint_speeds;
use crate::planner::{JointSpeed, MotionBounds, Polyline, ValidationError};

/// Relative gap between the lower bound of a pair's distance and the distance at which the
/// GJK iterations of [`pair_distance_lower_bound`] stop.
const LOWER_BOUND_GAP: f64 = 1e-2;

/// Pieces per block of a polyline: a pair's interval crosses a block in one step when the
/// block's speed bound allows it.
const BLOCK: usize = 8;

/// Pairs per group of [`ContinuousValidator`]'s earliest-interval bookkeeping.
const PAIR_GROUP: usize = 32;

/// Relative rounding allowed for in a lower bound of a distance.
const BOUND_ROUNDING: f64 = 1e-9;

/// Relative accuracy of the narrow-phase distances (parry's GJK stops within about 1e-7
/// of the distance): clearances are shrunk by this fraction before computing intervals.
const DISTANCE_RELATIVE_ACCURACY: f64 = 1e-6;

/// A path `t ↦ q(t)` on `[0, 1]` made of [`pieces`](Self::pieces) pieces of equal
/// parameter length, with a bound on its velocity on each piece.
pub trait ConfigurationPath {
    /// Writes `q(t)` (length nq) into `out`, for `t ∈ [0, 1]`.
    fn configuration(&self, model: &Model, t: f64, out: &mut [f64]);

    /// The number `n ≥ 1` of pieces; piece `i` is `t ∈ [i/n, (i+1)/n]`.
    fn pieces(&self) -> usize {
        1
    }

    /// Writes bounds on `|dq/dt|` per velocity coordinate (length nv, tangent coordinates
    /// as in [`crate::math::JointSpace`]) valid on the whole of piece `piece` into `out`.
    fn velocity_bound(&self, model: &Model, piece: usize, out: &mut [f64]);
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

    fn velocity_bound(&self, model: &Model, _piece: usize, out: &mut [f64]) {
        difference(model, self.q0, self.q1, out);
        for v in out.iter_mut() {
            *v = v.abs();
        }
    }
}

/// A polyline as a path: its `n` straight segments are its pieces, traversed in equal
/// parameter time (segment `i` is `t ∈ [i/n, (i+1)/n]`, its velocity `n (p_{i+1} ⊖ p_i)`).
/// A polyline of one point is the constant path.
#[derive(Clone, Copy, Debug)]
pub struct PolylinePath<'a> {
    /// The points (at least one).
    pub polyline: &'a Polyline,
}

impl PolylinePath<'_> {
    /// The segment holding parameter `t` and the parameter within it, in `[0, 1]`.
    fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.pieces();
        let s = (t * n as f64).clamp(0.0, n as f64);
        let i = (s.floor() as usize).min(n - 1);
        (i, s - i as f64)
    }

    /// The number of leading points of the polyline inside the open prefix `[0, t)` of the
    /// path, at least 1 (the first point, where a path starts, is the caller's to have
    /// checked). A point within `1e-9` of a piece of `t` counts as outside.
    pub fn points_before(&self, t: f64) -> usize {
        let n = self.polyline.len().saturating_sub(1);
        let s = t * n as f64 - 1e-9;
        (s.ceil().max(1.0) as usize).min(self.polyline.len())
    }
}

impl ConfigurationPath for PolylinePath<'_> {
    fn configuration(&self, model: &Model, t: f64, out: &mut [f64]) {
        if self.polyline.len() < 2 {
            out.copy_from_slice(self.polyline.point(0));
            return;
        }
        let (i, local) = self.locate(t);
        interpolate(
            model,
            self.polyline.point(i),
            self.polyline.point(i + 1),
            local,
            out,
        );
    }

    fn pieces(&self) -> usize {
        self.polyline.len().saturating_sub(1).max(1)
    }

    fn velocity_bound(&self, model: &Model, piece: usize, out: &mut [f64]) {
        if self.polyline.len() < 2 {
            out.fill(0.0);
            return;
        }
        let n = self.pieces() as f64;
        difference(
            model,
            self.polyline.point(piece),
            self.polyline.point(piece + 1),
            out,
        );
        for v in out.iter_mut() {
            *v = n * v.abs();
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
    /// Fraction of the remaining piece of the path (unitless, in [0, 1]) within which a
    /// pair whose certified interval ends is re-evaluated at the current sample rather than
    /// at a sample of its own. 0 evaluates each pair exactly when due (most samples, fewest
    /// distance queries).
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
    /// Per geometry: placed at the present sample (after the first sample of a path, a
    /// geometry is placed when a pair of it is evaluated).
    placed: Vec<bool>,
    q: Vec<f64>,
    v_abs: Vec<f64>,
    /// Joint speed bounds of every piece, `njoints` per piece (grown to the longest path).
    piece_speeds: Vec<JointSpeed>,
    /// Their maximum over each block of [`BLOCK`] pieces, `njoints` per block.
    block_speeds: Vec<JointSpeed>,
    /// Their maximum over the pieces.
    speeds: Vec<JointSpeed>,
    /// Per pair, the rate bound of `speeds`: a bound on every piece.
    rates: Vec<f64>,
    next: Vec<f64>,
    /// Per group of [`PAIR_GROUP`] consecutive pairs, the least of their `next`: a sample
    /// skips the groups not due, and the earliest interval end is found group by group.
    next_min: Vec<f64>,
    /// Per pair: `next` comes from an AABB distance (a looser bound than the exact one).
    loose: Vec<bool>,
    /// Per pair: the last separating direction found along the present path (frame of the
    /// pair's first geometry), which starts the next distance bound.
    directions: Vec<Vector>,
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
            placed: vec![false; geometry.len()],
            q: vec![0.0; model.nq()],
            v_abs: vec![0.0; model.nv()],
            piece_speeds: vec![JointSpeed::default(); model.joints().len()],
            block_speeds: Vec::new(),
            speeds: vec![JointSpeed::default(); model.joints().len()],
            rates: vec![0.0; pairs.len()],
            next: vec![0.0; pairs.len()],
            next_min: vec![0.0; pairs.len().div_ceil(PAIR_GROUP)],
            loose: vec![false; pairs.len()],
            directions: vec![Vector::ZERO; pairs.len()],
        })
    }

    /// This validator for paths along which the frames of the joints of each pair of
    /// `rigid` keep their relative pose ([`MotionBounds::with_rigid_joints`]); `pairs` is
    /// the set the validator was made for.
    pub fn with_rigid_joints(
        mut self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        rigid: &[(Option<JointId>, Option<JointId>)],
    ) -> ContinuousValidator {
        self.bounds = self.bounds.with_rigid_joints(model, geometry, pairs, rigid);
        self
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

    /// Validates `polyline` (at least one point) as one path of [`PolylinePath`]; the valid
    /// prefix in points is [`PolylinePath::points_before`] of
    /// [`PathValidation::valid_until`].
    pub fn validate_polyline(
        &mut self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        polyline: &Polyline,
    ) -> PathValidation {
        self.validate_path(model, geometry, pairs, &PolylinePath { polyline })
    }

    /// Evaluates pair `k`'s exact clearance at the current sample `t` and its interval; the
    /// failure's kind and pair when it is in collision or closer than the tolerance.
    fn evaluate_exactly(
        &mut self,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        k: usize,
        t: f64,
        pieces: usize,
    ) -> Result<(), (PathFailureKind, Collision)> {
        let pair = &pairs.pairs()[k];
        self.place_pair(geometry, pair);
        let collision = Collision {
            pair: k,
            a: pair.a,
            b: pair.b,
        };
        // A lower bound within 1 % of the distance serves as well as the distance, and
        // costs a few GJK iterations; near contact, the distance decides.
        let remaining = self.rates[k] * (1.0 - t);
        let bound = pair_distance_lower_bound(
            geometry,
            &self.geometry_data,
            pair,
            LOWER_BOUND_GAP,
            remaining + pair.margin_m,
            &mut self.directions[k],
        )
        .map(|d| d - d * BOUND_ROUNDING - pair.margin_m);
        if let Some(clearance) = bound.filter(|&c| c >= self.options.tolerance_m) {
            self.next[k] = self.certified_until(k, t, clearance, pieces);
            self.loose[k] = false;
            return Ok(());
        }
        let signed = pair_signed_distance(geometry, &self.geometry_data, pair);
        // GJK stops within a relative accuracy; never trust more than the lower end.
        let clearance = signed - signed.abs() * DISTANCE_RELATIVE_ACCURACY - pair.margin_m;
        // The narrow-phase collision test decides the failure's kind near contact only: a
        // nonnegative clearance of at least the tolerance already says the pair is apart by
        // more than its margin.
        let near = clearance < self.options.tolerance_m;
        if clearance < 0.0 || (near && pair_collides(geometry, &self.geometry_data, pair)) {
            return Err((PathFailureKind::Collision, collision));
        }
        if near {
            return Err((PathFailureKind::ClearanceBelowTolerance, collision));
        }
        self.next[k] = self.certified_until(k, t, clearance, pieces);
        self.loose[k] = false;
        Ok(())
    }

    /// The parameter until which pair `pair`, of clearance `clearance ≥ 0` at `t`, is
    /// certified: where the integral of its piecewise rate from `t` reaches the clearance;
    /// infinite when that is past the end of the path.
    fn certified_until(&self, pair: usize, t: f64, clearance: f64, pieces: usize) -> f64 {
        let rate = self.rates[pair];
        if clearance > rate * (1.0 - t) {
            return f64::INFINITY;
        }
        if pieces == 1 {
            return t + clearance / rate;
        }
        let nj = self.speeds.len();
        let n = pieces as f64;
        let mut left = clearance;
        let mut s = t;
        let mut i = ((t * n) as usize).min(pieces - 1);
        loop {
            // A whole block at once when its bound (the maximum speeds over its pieces)
            // keeps the pair clear: the clearance left is then underestimated, never over.
            if i % BLOCK == 0 && i + BLOCK <= pieces {
                let b = i / BLOCK;
                let rate = self
                    .bounds
                    .pair_rate(pair, &self.block_speeds[b * nj..(b + 1) * nj]);
                let end = (i + BLOCK) as f64 / n;
                let span = (end - s).max(0.0);
                if rate * span <= left {
                    left -= rate * span;
                    i += BLOCK;
                    if i == pieces {
                        return f64::INFINITY;
                    }
                    s = end;
                    continue;
                }
            }
            let end = (i + 1) as f64 / n;
            let rate = self
                .bounds
                .pair_rate(pair, &self.piece_speeds[i * nj..(i + 1) * nj]);
            let span = (end - s).max(0.0);
            if rate * span > left {
                return s + left / rate;
            }
            left -= rate * span;
            i += 1;
            if i == pieces {
                return f64::INFINITY;
            }
            s = end;
        }
    }

    /// Places the two geometries of `pair` at the present sample, if not yet.
    fn place_pair(&mut self, geometry: &GeometryModel, pair: &CollisionPair) {
        for g in [pair.a.index(), pair.b.index()] {
            if !self.placed[g] {
                self.geometry_data.update_geometry(geometry, g);
                self.placed[g] = true;
            }
        }
    }

    /// The pairs of group `g`.
    fn group(&self, g: usize) -> Range<usize> {
        g * PAIR_GROUP..((g + 1) * PAIR_GROUP).min(self.next.len())
    }

    /// The least `next` of pair group `g`.
    fn group_min(&self, g: usize) -> f64 {
        argmin(&self.next[self.group(g)]).1
    }

    /// The pair whose interval ends first and that end (the lowest index among equals;
    /// `(0, ∞)` without pairs).
    fn earliest(&self) -> (usize, f64) {
        let (g, _) = argmin(&self.next_min);
        let group = self.group(g);
        let (k, t) = argmin(&self.next[group.clone()]);
        (group.start + k, t)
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
        let pieces = path.pieces().max(1);
        let nj = self.speeds.len();
        if self.piece_speeds.len() < pieces * nj {
            self.piece_speeds.resize(pieces * nj, JointSpeed::default());
        }
        for i in 0..pieces {
            path.velocity_bound(model, i, &mut self.v_abs);
            joint_speeds(
                model,
                &self.v_abs,
                &mut self.piece_speeds[i * nj..(i + 1) * nj],
            );
        }
        let blocks = pieces / BLOCK;
        if self.block_speeds.len() < blocks * nj {
            self.block_speeds.resize(blocks * nj, JointSpeed::default());
        }
        for b in 0..blocks {
            let (block, all) = (b * nj..(b + 1) * nj, b * BLOCK * nj..(b + 1) * BLOCK * nj);
            max_speeds(&mut self.block_speeds[block], &self.piece_speeds[all]);
        }
        max_speeds(&mut self.speeds, &self.piece_speeds[..pieces * nj]);
        let piece_length = 1.0 / pieces as f64;
        for k in 0..pairs.len() {
            self.rates[k] = self.bounds.pair_rate(k, &self.speeds);
            self.next[k] = 0.0;
            self.loose[k] = false;
        }
        self.next_min.fill(0.0);
        // Warm starts only along this path: the verdict is a function of the path alone,
        // whatever the validator checked before.
        self.directions.fill(Vector::ZERO);
        let lookahead = self.options.lookahead.clamp(0.0, 1.0);
        let mut t = 0.0;
        let mut last_clear_sample = 0.0;
        let mut samples = 0;
        loop {
            path.configuration(model, t, &mut self.q);
            forward_kinematics(model, &mut self.data, &self.q);
            samples += 1;
            if t == 0.0 {
                // Start configuration: every geometry placed, and one broad-phase check
                // catches any collision early.
                self.geometry_data.update_placements(geometry, &self.data);
                self.placed.fill(true);
                if let Some(c) = first_collision(geometry, &self.geometry_data, pairs) {
                    return failed(0.0, 0.0, PathFailureKind::Collision, Some(c), samples);
                }
            } else {
                self.geometry_data.set_joint_placements(&self.data);
                self.placed.fill(false);
            }
            let remaining = 1.0 - t;
            // Pairs due soon are evaluated now as well: an earlier evaluation never ends
            // before the current interval does, and it saves forward-kinematics samples.
            let due = t + lookahead * remaining.min(piece_length);
            for g in 0..self.next_min.len() {
                if self.next_min[g] > due {
                    continue;
                }
                let group = self.group(g);
                for (k, pair) in group.clone().zip(&pairs.pairs()[group]) {
                    if self.next[k] > due {
                        continue;
                    }
                    self.place_pair(geometry, pair);
                    let rate = self.rates[k];
                    if rate == 0.0 {
                        // Never moves relative: valid along the whole path iff valid now.
                        if pair_collides(geometry, &self.geometry_data, pair) {
                            let collision = Collision {
                                pair: k,
                                a: pair.a,
                                b: pair.b,
                            };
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
                    let aabb_clearance =
                        pair_aabb_distance(&self.geometry_data, pair) - pair.margin_m;
                    if aabb_clearance > rate * remaining {
                        self.next[k] = f64::INFINITY;
                        continue;
                    }
                    if pieces > 1 && aabb_clearance > 0.0 {
                        // Along a polyline, the AABB's interval stands until it binds.
                        self.next[k] = self.certified_until(k, t, aabb_clearance, pieces);
                        self.loose[k] = true;
                        continue;
                    }
                    if let Err(f) = self.evaluate_exactly(geometry, pairs, k, t, pieces) {
                        return failed(t, last_clear_sample, f.0, Some(f.1), samples);
                    }
                }
                self.next_min[g] = self.group_min(g);
            }
            // The sample ends at the earliest interval end; while that interval is an AABB
            // bound, the exact distance at this sample may move it later.
            let t_next = loop {
                let (k, t_next) = self.earliest();
                if t_next > 1.0 || !self.loose[k] {
                    break t_next;
                }
                if let Err(f) = self.evaluate_exactly(geometry, pairs, k, t, pieces) {
                    return failed(t, last_clear_sample, f.0, Some(f.1), samples);
                }
                self.next_min[k / PAIR_GROUP] = self.group_min(k / PAIR_GROUP);
            };
            last_clear_sample = t;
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

/// The index and value of the least of `values` (the lowest index among equals; `(0, ∞)`
/// when none is below infinity).
fn argmin(values: &[f64]) -> (usize, f64) {
    (values.iter().copied().enumerate()).fold(
        (0, f64::INFINITY),
        |b, (k, x)| if x < b.1 { (k, x) } else { b },
    )
}

/// Writes into `max` (one per joint) the largest speeds of `speeds` (whole groups of one
/// per joint).
fn max_speeds(max: &mut [JointSpeed], speeds: &[JointSpeed]) {
    let nj = max.len();
    max.copy_from_slice(&speeds[..nj]);
    for piece in speeds[nj..].chunks_exact(nj) {
        for (m, s) in max.iter_mut().zip(piece) {
            m.linear = m.linear.max(s.linear);
            m.angular = m.angular.max(s.angular);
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
