//! [`random_shortcut`]: shortens a manipulation path without leaving its leaves.
//!
//! # Method
//!
//! Only pieces of one transition (one leaf, right-hand sides from the piece's first
//! configuration) are shortcut: two points of a piece are drawn uniformly along its length,
//! the straight path between them is projected onto the piece's leaf and validated, and it
//! replaces the part between them only if it is strictly shorter. The path therefore never
//! gets longer, and its sequence of transitions does not change. A pair of points whose
//! distance is not shorter than the part between them (a straight part) is not tried: no
//! path between them would be shorter.
//!
//! Where a state's loop meets the transition that enters or leaves that state, the junction
//! moves too: a point of one piece and a point of the other are joined on the loop's leaf
//! (the junction configuration in the state and on both leaves), so the loop absorbs what
//! the other piece wandered (the lift after a grasp that rises far above the table before
//! the carry). The sequence of transitions still does not change, and no piece is emptied.

use std::time::Instant;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::graph::{StateId, TransitionId};
use crate::planner::{
    ManipulationPath, PlanGraph, PlannerSettings, PlanningContext, Polyline, PolylineValidity,
};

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
    graph: &PlanGraph,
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
    // The transitions of the pieces do not change: neither do their junctions.
    let junctions = loop_junctions(graph, path);
    for _ in 0..settings.shortcut_iterations {
        if start.elapsed() >= settings.shortcut_time_budget || settings.stop.is_raised() {
            break;
        }
        let total: f64 = lengths.iter().sum();
        if total <= 0.0 {
            break;
        }
        report.attempts += 1;
        // Every other attempt, a junction of a loop, when the path has one.
        if !junctions.is_empty() && report.attempts % 2 == 0 {
            let j = junctions[rng.random_range(0..junctions.len())];
            let mut buffers = Buffers {
                q1: &mut q1,
                q2: &mut q2,
                projected: &mut projected,
            };
            if shortcut_junction(ctx, path, j, &mut cumulatives, rng, &mut buffers) {
                for k in [j.first, j.first + 1] {
                    lengths[k] = path.pieces[k].path.length(ctx);
                    cumulatives[k] = None;
                }
                report.accepted += 1;
            }
            continue;
        }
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
        if !shorter_on_leaf(
            ctx,
            transition,
            &q_from,
            &q1,
            &q2,
            old_length,
            &mut projected,
        ) {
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

/// Consecutive pieces `first` and `first + 1`, one of them a loop of the state the other
/// enters (`first + 1` is the loop) or leaves (`first` is the loop).
#[derive(Clone, Copy, Debug)]
struct Junction {
    first: usize,
    /// The loop's transition: the junction's shortcut lies on its leaf.
    looped: TransitionId,
    /// The loop's state.
    state: StateId,
    /// Whether the loop is the second piece.
    loop_second: bool,
}

/// The junctions of `path` whose shortcut may move.
fn loop_junctions(graph: &PlanGraph, path: &ManipulationPath) -> Vec<Junction> {
    let is_loop = |t: TransitionId| {
        let t = graph.transition(t);
        t.from == t.to
    };
    path.pieces
        .windows(2)
        .enumerate()
        .filter_map(|(first, w)| {
            let (a, b) = (w[0].transition, w[1].transition);
            if a == b {
                return None;
            }
            if is_loop(b) && graph.transition(a).to == graph.transition(b).from {
                Some(Junction {
                    first,
                    looped: b,
                    state: graph.transition(b).from,
                    loop_second: true,
                })
            } else if is_loop(a) && graph.transition(b).from == graph.transition(a).to {
                Some(Junction {
                    first,
                    looped: a,
                    state: graph.transition(a).from,
                    loop_second: false,
                })
            } else {
                None
            }
        })
        .collect()
}

/// The scratch configurations and path of a shortcut attempt.
struct Buffers<'b> {
    q1: &'b mut Vec<f64>,
    q2: &'b mut Vec<f64>,
    projected: &'b mut Polyline,
}

/// One shortcut across junction `j`: a point of each piece, joined on the loop's leaf.
/// Returns whether the path changed (the two pieces' entries of `cumulatives` are then
/// stale).
fn shortcut_junction<C: PlanningContext>(
    ctx: &mut C,
    path: &mut ManipulationPath,
    j: Junction,
    cumulatives: &mut [Option<Vec<f64>>],
    rng: &mut ChaCha8Rng,
    buf: &mut Buffers<'_>,
) -> bool {
    let nq = ctx.nq();
    let (p1, p2) = (&path.pieces[j.first].path, &path.pieces[j.first + 1].path);
    if p1.len() < 2 || p2.len() < 2 {
        return false;
    }
    let (before, after) = cumulatives.split_at_mut(j.first + 1);
    let c1 = before[j.first].get_or_insert_with(|| p1.cumulative_lengths(&*ctx));
    let c2 = after[0].get_or_insert_with(|| p2.cumulative_lengths(&*ctx));
    let (l1, l2) = (c1[c1.len() - 1], c2[c2.len() - 1]);
    if l1 <= 0.0 || l2 <= 0.0 {
        return false;
    }
    // Snap outwards to vertices; the piece that does not absorb the shortcut keeps two
    // points at least.
    let a = p1.point_at(ctx, c1, rng.random_range(0.0..l1), buf.q1);
    let b = (p2.point_at(ctx, c2, rng.random_range(0.0..l2), buf.q2) + 1).min(p2.len() - 1);
    if (j.loop_second && a == 0) || (!j.loop_second && b + 1 >= p2.len()) {
        return false;
    }
    buf.q1.copy_from_slice(p1.point(a));
    buf.q2.copy_from_slice(p2.point(b));
    let old_length = (l1 - c1[a]) + c2[b];
    if ctx.distance(buf.q1, buf.q2) >= old_length * (1.0 - MIN_RELATIVE_GAIN) {
        return false;
    }
    // The new junction configuration must be in the loop's state and on the loop's leaf.
    let (loop_start, junction) = if j.loop_second {
        (p2.point(0), &*buf.q1)
    } else {
        (p1.point(0), &*buf.q2)
    };
    if !ctx.satisfies_state(j.state, junction)
        || !ctx.on_leaf(j.looped, loop_start, junction)
        || !shorter_on_leaf(
            ctx,
            j.looped,
            loop_start,
            buf.q1,
            buf.q2,
            old_length,
            buf.projected,
        )
    {
        return false;
    }
    let (first, second) = if j.loop_second {
        // The entering piece ends at q1; the loop runs from q1 along the shortcut.
        let first = Polyline::from_points(nq, p1.points().take(a + 1));
        let mut second = buf.projected.clone();
        for q in p2.points().skip(b + 1) {
            second.push(q);
        }
        (first, second)
    } else {
        // The loop runs along the shortcut to q2; the leaving piece starts there.
        let mut first = Polyline::from_points(nq, p1.points().take(a));
        for q in buf.projected.points() {
            first.push(q);
        }
        (first, Polyline::from_points(nq, p2.points().skip(b)))
    };
    path.pieces[j.first].path = first;
    path.pieces[j.first + 1].path = second;
    true
}

/// Projects the straight path from `q1` to `q2` onto the leaf of `transition` through
/// `q_from` into `projected`, ending exactly at `q2`; whether it is shorter than
/// `old_length` and valid.
fn shorter_on_leaf<C: PlanningContext>(
    ctx: &mut C,
    transition: TransitionId,
    q_from: &[f64],
    q1: &[f64],
    q2: &[f64],
    old_length: f64,
    projected: &mut Polyline,
) -> bool {
    if !ctx.project_path(transition, q_from, q1, q2, projected) {
        return false;
    }
    if projected.len() < 2 || projected.last().is_none_or(|q| ctx.distance(q, q2) > 1e-6) {
        return false;
    }
    let n = projected.len();
    projected.truncate(n - 1);
    projected.push(q2);
    projected.length(ctx) < old_length * (1.0 - MIN_RELATIVE_GAIN)
        && all_valid(ctx, transition, projected)
}

fn all_valid<C: PlanningContext>(ctx: &mut C, transition: TransitionId, path: &Polyline) -> bool {
    ctx.validate_polyline(transition, path) == PolylineValidity::Valid
}
