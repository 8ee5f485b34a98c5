//! [`time_parameterize`]: time-optimal timing of a path within joint velocity and
//! acceleration limits, at rest at both ends (TOPP-RA: reachability analysis on a grid).
//!
//! The path `q(s)` is parameterised by the Euclidean arc length `s` of its tangent
//! differences. On the grid `s_0 < ... < s_N` (the path's points, intervals longer than the
//! grid step subdivided), with `x = ṡ²` and `u = s̈` constant on each interval
//! (`x_{i+1} = x_i + 2 Δs_i u_i`), the constraints at point `i` are
//! `|q'_k(s_i)| √x ≤ v_k` and `|q'_k u + q''_k x| ≤ a_k` for every joint `k` (rad/s, m/s,
//! rad/s², m/s²). A backward pass computes the largest controllable `x` at each point
//! (`x_N = 0`), a forward pass from `x_0 = 0` takes the largest admissible `u` that stays
//! controllable. Both sets are intervals containing 0; the controllable one ends at the
//! first `x` where a lower bound of `u` (affine in `x`) crosses an upper one. Times follow
//! from `Δt_i = 2 Δs_i / (√x_i + √x_{i+1})`.

use crate::planner::{ConfigurationSpace, Polyline};

/// A path with a time and a velocity at each point.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedPath {
    /// The points (the input's, plus subdivisions).
    pub points: Polyline,
    /// Time of each point (s), from 0.
    pub times: Vec<f64>,
    /// Velocity at each point (length nv each, rad/s or m/s), flat.
    pub velocities: Vec<f64>,
}

/// Limits of the time parameterisation (length nv each).
#[derive(Clone, Copy, Debug)]
pub struct TimingLimits<'a> {
    /// Velocity limits (rad/s or m/s), finite and positive.
    pub velocity: &'a [f64],
    /// Acceleration limits (rad/s² or m/s²), finite and positive.
    pub acceleration: &'a [f64],
    /// Largest grid step (arc length).
    pub grid_step: f64,
}

/// Intervals of at least this arc length are kept; shorter ones are merged away.
const MIN_STEP: f64 = 1e-9;
/// Least number of grid intervals (rest-to-rest needs at least two).
const MIN_INTERVALS: usize = 4;

/// Times `path` rest-to-rest within `limits`.
pub fn time_parameterize(
    space: &impl ConfigurationSpace,
    path: &Polyline,
    limits: TimingLimits<'_>,
) -> TimedPath {
    let nq = path.nq();
    let nv = space.nv();
    let points = resample(space, path, limits.grid_step);
    let n = points.len();
    if n < 2 {
        return TimedPath {
            times: vec![0.0; n],
            velocities: vec![0.0; n * nv],
            points,
        };
    }
    // Tangent differences d_i = g_{i+1} ⊖ g_i and interval lengths.
    let mut d = vec![0.0; (n - 1) * nv];
    let mut ds = vec![0.0; n - 1];
    for i in 0..n - 1 {
        let di = &mut d[i * nv..(i + 1) * nv];
        space.difference(points.point(i), points.point(i + 1), di);
        ds[i] = di.iter().map(|x| x * x).sum::<f64>().sqrt();
        for c in di.iter_mut() {
            *c /= ds[i];
        }
    }
    // q'_i and q''_i at the points.
    let mut dq = vec![0.0; n * nv];
    let mut ddq = vec![0.0; n * nv];
    for i in 0..n {
        for k in 0..nv {
            let before = (i > 0).then(|| d[(i - 1) * nv + k]);
            let after = (i < n - 1).then(|| d[i * nv + k]);
            dq[i * nv + k] = match (before, after) {
                (Some(b), Some(a)) => 0.5 * (a + b),
                (Some(b), None) => b,
                (None, Some(a)) => a,
                (None, None) => 0.0,
            };
            if let (Some(b), Some(a)) = (before, after) {
                ddq[i * nv + k] = (a - b) / (0.5 * (ds[i - 1] + ds[i]));
            }
        }
    }
    let point = |i: usize| GridPoint {
        dq: &dq[i * nv..(i + 1) * nv],
        ddq: &ddq[i * nv..(i + 1) * nv],
        limits: &limits,
    };
    // Backward pass: largest controllable x at each point.
    let mut k_max = vec![0.0; n];
    let mut bounds = AffineBounds::default();
    for i in (0..n - 1).rev() {
        let g = point(i);
        k_max[i] = bounds.largest_controllable(&g, ds[i], k_max[i + 1]);
    }
    // Forward pass.
    let mut x = vec![0.0; n];
    for i in 0..n - 1 {
        let g = point(i);
        let (lo, hi) = g.u_interval(x[i]);
        let hi = hi.min((k_max[i + 1] - x[i]) / (2.0 * ds[i]));
        let lo = lo.max(-x[i] / (2.0 * ds[i]));
        let u = if lo <= hi { hi } else { lo.min(hi) };
        x[i + 1] = (x[i] + 2.0 * ds[i] * u).clamp(0.0, k_max[i + 1]);
    }
    x[n - 1] = 0.0;
    let mut times = vec![0.0; n];
    for i in 0..n - 1 {
        let denom = x[i].sqrt() + x[i + 1].sqrt();
        let dt = if denom > 0.0 {
            2.0 * ds[i] / denom
        } else {
            // Both ends at rest: the fastest rest-to-rest motion over this interval.
            let a = point(i).acceleration_bound().max(1e-12);
            2.0 * (ds[i] / a).sqrt()
        };
        times[i + 1] = times[i] + dt;
    }
    let mut velocities = vec![0.0; n * nv];
    for i in 0..n {
        let sd = x[i].sqrt();
        for k in 0..nv {
            velocities[i * nv + k] = dq[i * nv + k] * sd;
        }
    }
    debug_assert_eq!(points.nq(), nq);
    TimedPath {
        points,
        times,
        velocities,
    }
}

struct GridPoint<'a> {
    dq: &'a [f64],
    ddq: &'a [f64],
    limits: &'a TimingLimits<'a>,
}

impl GridPoint<'_> {
    /// Largest x allowed by the velocity limits and by the joints whose q' vanishes.
    fn velocity_bound(&self) -> f64 {
        let mut x = f64::INFINITY;
        for k in 0..self.dq.len() {
            let (v, a) = (self.limits.velocity[k], self.limits.acceleration[k]);
            if self.dq[k].abs() > 1e-12 {
                x = x.min((v / self.dq[k]).powi(2));
            } else if self.ddq[k].abs() > 1e-12 {
                x = x.min(a / self.ddq[k].abs());
            }
        }
        x
    }

    /// Largest |s̈| usable from rest.
    fn acceleration_bound(&self) -> f64 {
        (0..self.dq.len())
            .filter(|&k| self.dq[k].abs() > 1e-12)
            .map(|k| self.limits.acceleration[k] / self.dq[k].abs())
            .fold(f64::INFINITY, f64::min)
    }

    /// The interval of u = s̈ allowed at x = ṡ² (empty when lo > hi).
    fn u_interval(&self, x: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..self.dq.len() {
            let a = self.limits.acceleration[k];
            let (p, c) = (self.dq[k], self.ddq[k] * x);
            if p.abs() > 1e-12 {
                let (u1, u2) = ((-a - c) / p, (a - c) / p);
                lo = lo.max(u1.min(u2));
                hi = hi.min(u1.max(u2));
            } else if c.abs() > a {
                return (1.0, -1.0);
            }
        }
        (lo, hi)
    }
}

/// Largest `x` considered where the velocity limits leave it unbounded.
const X_CAP: f64 = 1e12;

/// The lower and upper bounds of `u` at one grid point, each affine in `x`:
/// `u ≥ l₀ + l₁ x`, `u ≤ h₀ + h₁ x` (scratch reused along the grid).
#[derive(Default)]
struct AffineBounds {
    lower: Vec<(f64, f64)>,
    upper: Vec<(f64, f64)>,
}

impl AffineBounds {
    /// The largest `x` in `[0, x_hi]` (`x_hi` the velocity bound of `g`, capped at
    /// [`X_CAP`]) from which some admissible `u` keeps `x + 2 Δs u` in `[0, k_next]`: every
    /// lower bound of `u` below every upper bound. Each pair holds at `x = 0` (the set
    /// contains 0) and is affine in `x`, so it fails past one crossing point at most; the
    /// answer is the first crossing.
    fn largest_controllable(&mut self, g: &GridPoint, ds: f64, k_next: f64) -> f64 {
        let x_hi = g.velocity_bound();
        let mut best = if x_hi.is_finite() { x_hi } else { X_CAP };
        self.lower.clear();
        self.upper.clear();
        // x_{i+1} = x + 2 Δs u within [0, k_next].
        self.lower.push((0.0, -1.0 / (2.0 * ds)));
        self.upper.push((k_next / (2.0 * ds), -1.0 / (2.0 * ds)));
        for k in 0..g.dq.len() {
            let (a, p, c) = (g.limits.acceleration[k], g.dq[k], g.ddq[k]);
            if p.abs() > 1e-12 {
                // |p u + c x| ≤ a.
                let (u1, u2) = ((-a / p, -c / p), (a / p, -c / p));
                let (lo, hi) = if p > 0.0 { (u1, u2) } else { (u2, u1) };
                self.lower.push(lo);
                self.upper.push(hi);
            } else if c.abs() > 0.0 {
                best = best.min(a / c.abs());
            }
        }
        for &(l0, l1) in &self.lower {
            for &(h0, h1) in &self.upper {
                // l₀ + l₁ x ≤ h₀ + h₁ x.
                let (c0, c1) = (l0 - h0, l1 - h1);
                if c0 > 0.0 {
                    return 0.0;
                }
                if c1 > 0.0 {
                    best = best.min(-c0 / c1);
                }
            }
        }
        best.max(0.0)
    }
}

/// The path's points without repeats, intervals longer than `step` subdivided, and at least
/// [`MIN_INTERVALS`] intervals.
fn resample(space: &impl ConfigurationSpace, path: &Polyline, step: f64) -> Polyline {
    let nq = path.nq();
    let mut unique = Polyline::new(nq);
    for q in path.points() {
        match unique.last() {
            Some(last) if space.distance(last, q) < MIN_STEP => {}
            _ => unique.push(q),
        }
    }
    if unique.len() < 2 {
        return unique;
    }
    let total = unique.length(space);
    let step = step.min(total / MIN_INTERVALS as f64).max(MIN_STEP);
    let mut out = Polyline::new(nq);
    let mut q = vec![0.0; nq];
    out.push(unique.point(0));
    for i in 1..unique.len() {
        let (a, b) = (unique.point(i - 1), unique.point(i));
        let pieces = (space.distance(a, b) / step).ceil().max(1.0) as usize;
        for j in 1..pieces {
            space.interpolate(a, b, j as f64 / pieces as f64, &mut q);
            out.push(&q);
        }
        out.push(b);
    }
    out
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::{AffineBounds, GridPoint, TimingLimits, X_CAP};

    /// The largest controllable x by 200 bisections of the admissibility test itself.
    fn by_bisection(g: &GridPoint, ds: f64, k_next: f64) -> f64 {
        let ok = |x: f64| {
            let (lo, hi) = g.u_interval(x);
            lo.max(-x / (2.0 * ds)) <= hi.min((k_next - x) / (2.0 * ds))
        };
        let x_hi = g.velocity_bound();
        let mut hi = if x_hi.is_finite() { x_hi } else { X_CAP };
        if ok(hi) {
            return hi;
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if ok(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    #[test]
    fn the_controllable_bound_is_the_first_crossing_of_the_u_bounds() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut bounds = AffineBounds::default();
        let (mut capped, mut interior) = (0, 0);
        for _ in 0..2000 {
            let nv = rng.random_range(1..8);
            let velocity: Vec<f64> = (0..nv).map(|_| rng.random_range(0.5..3.0)).collect();
            let acceleration: Vec<f64> = (0..nv).map(|_| rng.random_range(0.5..5.0)).collect();
            // Some coordinates still (q' = 0), some curving hard.
            let dq: Vec<f64> = (0..nv)
                .map(|_| {
                    if rng.random_bool(0.2) {
                        0.0
                    } else {
                        rng.random_range(-1.0..1.0)
                    }
                })
                .collect();
            let ddq: Vec<f64> = (0..nv).map(|_| rng.random_range(-20.0..20.0)).collect();
            let limits = TimingLimits {
                velocity: &velocity,
                acceleration: &acceleration,
                grid_step: 0.05,
            };
            let g = GridPoint {
                dq: &dq,
                ddq: &ddq,
                limits: &limits,
            };
            let ds = rng.random_range(0.001..0.05);
            let k_next = rng.random_range(0.0..4.0);
            let exact = bounds.largest_controllable(&g, ds, k_next);
            let reference = by_bisection(&g, ds, k_next);
            assert!(
                (exact - reference).abs() <= 1e-9 * reference.max(1.0),
                "{exact} vs {reference}"
            );
            if exact == g.velocity_bound().min(X_CAP) {
                capped += 1;
            } else {
                interior += 1;
            }
        }
        // Both the velocity bound and the acceleration crossings decide some points.
        assert!(capped > 100 && interior > 100, "{capped} {interior}");
    }
}
