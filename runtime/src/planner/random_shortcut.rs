//! [`random_shortcut`]: shortens a manipulation path without leaving its leaves.
//!
//! Only pieces of one transition (one leaf, right-hand sides from the piece's first
//! configuration) are shortcut: two points of a piece are drawn uniformly along its
//! length, the straight path between them is projected onto the piece's leaf and
//! validated, and it replaces the part between them only if it is strictly shorter. The
//! path therefore never gets longer, and its sequence of transitions does not change. A
//! pair of points whose distance is not shorter than the part between them (a straight
//! part) is not tried: no path between them would be shorter.

use std::time::Instant;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{ManipulationPath, PlannerSettings, PlanningContext, Polyline, PolylineValidity};

/// What the shortcut did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShortcutReport {
    /// Length before (configuration-space distance).
    pub length_before: f64,
    /// Length after.
    pub length_after: f64,
    /// Shortcuts tried.
    pub attempts: usize,
    /// Shortcuts kept.
    pub accepted: usize,
}

/// Relative length gain below which a shortcut is not worth keeping.
const MIN_RELATIVE_GAIN: f64 = 1e-6;

/// Shortens `path` in place (its pieces of one transition merged first).
pub fn random_shortcut<C: PlanningContext>(
    ctx: &mut C,
    path: &mut ManipulationPath,
    settings: &PlannerSettings,
    rng: &mut ChaCha8Rng,
) -> ShortcutReport {
    let start = Instant::now();
    path.merge_runs();
    let length_before = path.length(ctx);
    let mut report = ShortcutReport {
        length_before,
        length_after: length_before,
        attempts: 0,
        accepted: 0,
    };
    if path.pieces.is_empty() {
        return report;
    }
    let nq = ctx.nq();
    let (mut q1, mut q2) = (vec![0.0; nq], vec![0.0; nq]);
    let mut projected = Polyline::new(nq);
    // Lengths and cumulative lengths of the pieces, recomputed for a piece when it changes.
    let mut lengths: Vec<f64> = path.pieces.iter().map(|p| p.path.length(ctx)).collect();
    let mut cumulatives: Vec<Option<Vec<f64>>> = vec![None; path.pieces.len()];
    for _ in 0..settings.shortcut_iterations {
        if start.elapsed() >= settings.shortcut_time_budget || settings.stop.is_raised() {
            break;
        }
        let total: f64 = lengths.iter().sum();
        if total <= 0.0 {
            break;
        }
        report.attempts += 1;
        // A piece, drawn in proportion to its length.
        let mut r = rng.random_range(0.0..total);
        let mut k = 0;
        while k + 1 < lengths.len() && r >= lengths[k] {
            r -= lengths[k];
            k += 1;
        }
        let piece = &path.pieces[k];
        if piece.path.len() < 3 {
            continue;
        }
        let cumulative = cumulatives[k].get_or_insert_with(|| piece.path.cumulative_lengths(&*ctx));
        let len = lengths[k];
        let (mut s1, mut s2) = (rng.random_range(0.0..len), rng.random_range(0.0..len));
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        // Snap outwards to vertices (projected points, on the leaf): a <= s1 < s2 <= b.
        let a = piece.path.point_at(ctx, cumulative, s1, &mut q1);
        let b = (piece.path.point_at(ctx, cumulative, s2, &mut q2) + 1).min(piece.path.len() - 1);
        if b < a + 2 {
            continue; // one straight interval: nothing to gain
        }
        let transition = piece.transition;
        let old_length = cumulative[b] - cumulative[a];
        q1.copy_from_slice(piece.path.point(a));
        q2.copy_from_slice(piece.path.point(b));
        // A path between the two points is no shorter than their distance: when that is
        // not shorter than the part it would replace (a straight part, say), nothing is
        // projected.
        if ctx.distance(&q1, &q2) >= old_length * (1.0 - MIN_RELATIVE_GAIN) {
            continue;
        }
        let q_from = piece.path.point(0).to_vec();
        if !ctx.project_path(transition, &q_from, &q1, &q2, &mut projected) {
            continue;
        }
        if projected.len() < 2 || projected.last().is_none_or(|q| ctx.distance(q, &q2) > 1e-6) {
            continue;
        }
        let n = projected.len();
        projected.truncate(n - 1);
        projected.push(&q2);
        let new_length = projected.length(ctx);
        if new_length >= old_length * (1.0 - MIN_RELATIVE_GAIN) {
            continue;
        }
        if !all_valid(ctx, transition, &projected) {
            continue;
        }
        let old = &path.pieces[k].path;
        let mut spliced = Polyline::new(nq);
        for p in old.points().take(a) {
            spliced.push(p);
        }
        for p in projected.points() {
            spliced.push(p);
        }
        for p in old.points().skip(b + 1) {
            spliced.push(p);
        }
        path.pieces[k].path = spliced;
        lengths[k] = path.pieces[k].path.length(ctx);
        cumulatives[k] = None;
        report.accepted += 1;
    }
    report.length_after = path.length(ctx);
    report
}

fn all_valid<C: PlanningContext>(
    ctx: &mut C,
    transition: crate::graph::TransitionId,
    path: &Polyline,
) -> bool {
    ctx.validate_polyline(transition, path) == PolylineValidity::Valid
}
