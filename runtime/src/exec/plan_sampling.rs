//! Sampling a planned segment's reference at any time, between its timed samples.
//!
//! Conventions: `tau` is the time since the start of the segment (s), clamped to
//! [0, duration]; configurations are interpolated along the geodesic of the configuration
//! space between the two samples around `tau`, velocities linearly. Does not allocate.

use super::ConfigLayout;
use crate::planner::PlanSegment;

/// Duration of a segment (s).
pub fn segment_duration(segment: &PlanSegment) -> f64 {
    (segment.end_time_s - segment.start_time_s).max(0.0)
}

/// Writes the reference configuration and velocity of `segment` at `tau` (s since its
/// start) into `q_out` (nq) and `v_out` (nv). A segment without samples leaves them as is.
pub fn sample_segment(
    layout: &ConfigLayout,
    segment: &PlanSegment,
    tau: f64,
    q_out: &mut [f64],
    v_out: &mut [f64],
) {
    let s = &segment.samples;
    if s.is_empty() {
        return;
    }
    let t = segment.start_time_s + tau.clamp(0.0, segment_duration(segment));
    // First sample with time > t.
    let k = s.partition_point(|p| p.t <= t);
    if k == 0 {
        q_out.copy_from_slice(&s[0].q);
        v_out.copy_from_slice(&s[0].v);
        return;
    }
    if k >= s.len() {
        let last = &s[s.len() - 1];
        q_out.copy_from_slice(&last.q);
        v_out.copy_from_slice(&last.v);
        return;
    }
    let (a, b) = (&s[k - 1], &s[k]);
    let span = b.t - a.t;
    let alpha = if span > 0.0 { (t - a.t) / span } else { 1.0 };
    layout.interpolate(&a.q, &b.q, alpha, q_out);
    for ((o, va), vb) in v_out.iter_mut().zip(&a.v).zip(&b.v) {
        *o = va + alpha * (vb - va);
    }
}

/// The configuration at the end of the segment (its last sample), if it has samples.
pub fn segment_end(segment: &PlanSegment) -> Option<&[f64]> {
    segment.samples.last().map(|s| s.q.as_slice())
}
