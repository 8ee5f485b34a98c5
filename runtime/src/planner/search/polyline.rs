//! [`Polyline`]: a path as a sequence of configurations joined by straight interpolation.
//!
//! Conventions: configurations of length `nq` stored back to back in one `Vec<f64>`;
//! lengths are sums of configuration-space distances between consecutive points.

use crate::planner::ConfigurationSpace;

/// A piecewise-straight path in configuration space.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    nq: usize,
    data: Vec<f64>,
}

impl Polyline {
    /// An empty polyline of configurations of length `nq`.
    pub fn new(nq: usize) -> Self {
        Polyline {
            nq,
            data: Vec::new(),
        }
    }

    /// A polyline from its points.
    pub fn from_points<'a>(nq: usize, points: impl IntoIterator<Item = &'a [f64]>) -> Self {
        let mut p = Polyline::new(nq);
        for q in points {
            p.push(q);
        }
        p
    }

    /// Length of each configuration.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.nq).unwrap_or(0)
    }

    /// Whether it has no point.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Removes every point (keeps the allocation).
    pub fn clear(&mut self) {
        self.data.clear();
    }

    /// Appends a point (length `nq`).
    pub fn push(&mut self, q: &[f64]) {
        debug_assert_eq!(q.len(), self.nq);
        self.data.extend_from_slice(q);
    }

    /// Point `i`.
    pub fn point(&self, i: usize) -> &[f64] {
        &self.data[i * self.nq..(i + 1) * self.nq]
    }

    /// The first point.
    pub fn first(&self) -> Option<&[f64]> {
        (!self.is_empty()).then(|| self.point(0))
    }

    /// The last point.
    pub fn last(&self) -> Option<&[f64]> {
        (!self.is_empty()).then(|| self.point(self.len() - 1))
    }

    /// The points in order.
    pub fn points(&self) -> impl DoubleEndedIterator<Item = &[f64]> + ExactSizeIterator {
        self.data.chunks_exact(self.nq.max(1))
    }

    /// Keeps the first `n` points.
    pub fn truncate(&mut self, n: usize) {
        self.data.truncate(n * self.nq);
    }

    /// The same points in reverse order.
    pub fn reversed(&self) -> Polyline {
        Polyline::from_points(self.nq, self.points().rev())
    }

    /// Appends `other`, skipping its first point when it equals this one's last.
    pub fn append(&mut self, other: &Polyline) {
        let skip = match (self.last(), other.first()) {
            (Some(a), Some(b)) => usize::from(a == b),
            _ => 0,
        };
        for q in other.points().skip(skip) {
            self.push(q);
        }
    }

    /// Length, sum of the distances between consecutive points.
    pub fn length(&self, space: &impl ConfigurationSpace) -> f64 {
        (1..self.len())
            .map(|i| space.distance(self.point(i - 1), self.point(i)))
            .sum()
    }

    /// Cumulative lengths: `out[i]` is the length from point 0 to point `i`.
    pub fn cumulative_lengths(&self, space: &impl ConfigurationSpace) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len());
        let mut s = 0.0;
        for i in 0..self.len() {
            if i > 0 {
                s += space.distance(self.point(i - 1), self.point(i));
            }
            out.push(s);
        }
        out
    }

    /// The point at arc length `s` (clamped to the ends), written into `out`, and the index
    /// of the interval it lies in (`s` between points `k` and `k + 1`).
    pub fn point_at(
        &self,
        space: &impl ConfigurationSpace,
        cumulative: &[f64],
        s: f64,
        out: &mut [f64],
    ) -> usize {
        let n = self.len();
        if n == 1 || s <= 0.0 {
            out.copy_from_slice(self.point(0));
            return 0;
        }
        let k = cumulative.partition_point(|&c| c <= s).clamp(1, n - 1) - 1;
        let span = cumulative[k + 1] - cumulative[k];
        let t = if span > 0.0 {
            ((s - cumulative[k]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        space.interpolate(self.point(k), self.point(k + 1), t, out);
        k
    }
}
