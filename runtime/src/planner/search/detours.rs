//! [`remove_detours`]: cuts the detours of a manipulation path through other graph states
//! (a grasp, a release and a re-grasp of the same handle; an object put down and picked
//! up again where it was) where one transition joins their ends directly.
//!
//! Contract: the path keeps its first and last configurations, every piece stays inside
//! one transition's leaf (right-hand sides from its first configuration) and is projected
//! and collision-checked as the search's pieces are; configurations after a cut are
//! unchanged, so the pieces that follow keep their leaves. Nothing random: the result is a
//! function of the path.
//!
//! # Method
//!
//! The *junctions* of the path are its first configuration and the ends of its pieces that
//! lie in a non-waypoint state. From the first junction, the farthest later junction that
//! one transition from the first's state to the other's (a state's loop when both are in
//! one state, never a waypoint transition) joins directly is looked for: the second must
//! lie on that transition's leaf through the first, and the straight path between them —
//! or, failing that, the path through the first and the last configurations between them
//! that lie on the leaf too (where a release lifted the object, where a re-grasp lifts it)
//! — must project onto the leaf to its end and be collision-free. A connection replaces the
//! pieces between the two junctions when they leave the state (a detour) or when it is
//! shorter; the walk goes on from the junction reached.

use crate::graph::{StateId, TransitionId};
use crate::planner::{
    ManipulationPath, PathPiece, PlanGraph, PlanningContext, Polyline, PolylineValidity,
};

/// What [`remove_detours`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DetourReport {
    /// Direct connections tried (projection and collision checking).
    pub attempts: usize,
    /// Detours cut.
    pub cuts: usize,
    /// Pieces removed in all (a cut replaces several pieces by one).
    pub pieces_removed: usize,
}

/// How close (configuration distance) a projected path must end to the junction it aims at.
const REACHED_DISTANCE: f64 = 1e-4;

/// Cuts the detours of `path` in place; see the module doc.
pub fn remove_detours<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    path: &mut ManipulationPath,
) -> DetourReport {
    let mut report = DetourReport::default();
    let n = path.pieces.len();
    if n < 2 {
        return report;
    }
    // Junction k is the configuration before piece k (k = n: the path's end).
    let state_at = |k: usize| -> StateId {
        match k {
            0 => graph.transition(path.pieces[0].transition).from,
            _ => graph.transition(path.pieces[k - 1].transition).to,
        }
    };
    let junctions: Vec<usize> = (0..=n)
        .filter(|&k| !graph.state(state_at(k)).is_waypoint)
        .collect();
    // Length of the path up to junction k (the pieces between two junctions replaced by a
    // connection that does not leave the state must be longer than it).
    let mut length_to = Vec::with_capacity(n + 1);
    length_to.push(0.0);
    for p in &path.pieces {
        length_to.push(length_to.last().copied().unwrap_or(0.0) + p.path.length(ctx));
    }
    let nq = ctx.nq();
    let mut projected = Polyline::new(nq);
    let mut leg = Polyline::new(nq);
    let mut pieces: Vec<PathPiece> = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let from = state_at(i);
        let q_i = junction(path, i).to_vec();
        let mut cut = None;
        for &j in junctions.iter().rev().take_while(|&&j| j >= i + 2) {
            let to = state_at(j);
            let detour = (i..j).any(|k| state_at(k) != from);
            let before = length_to[j] - length_to[i];
            let q_j = junction(path, j).to_vec();
            let transitions: Vec<TransitionId> = graph.connecting_transitions(from, to).collect();
            for t in transitions {
                if !ctx.on_leaf(t, &q_i, &q_j) {
                    continue;
                }
                // Straight, else through the first and last configurations between the two
                // junctions that lie on the leaf too (the lifts of a release and a re-grasp).
                let via: Vec<usize> = ((i + 1)..j)
                    .filter(|&k| ctx.on_leaf(t, &q_i, junction(path, k)))
                    .collect();
                let mut routes = vec![vec![i, j]];
                match (via.first(), via.last()) {
                    (Some(&a), Some(&b)) if a == b => routes.push(vec![i, a, j]),
                    (Some(&a), Some(&b)) => routes.push(vec![i, a, b, j]),
                    _ => {}
                }
                for route in routes {
                    report.attempts += 1;
                    let points: Vec<&[f64]> = route.iter().map(|&k| junction(path, k)).collect();
                    if !project_route(ctx, t, &points, &mut projected, &mut leg) {
                        continue;
                    }
                    if !(detour || projected.length(ctx) < before) {
                        continue;
                    }
                    if matches!(
                        ctx.validate_polyline(t, &projected),
                        PolylineValidity::Valid
                    ) {
                        cut = Some((j, t));
                        break;
                    }
                }
                if cut.is_some() {
                    break;
                }
            }
            if cut.is_some() {
                break;
            }
        }
        match cut {
            Some((j, t)) => {
                pieces.push(PathPiece {
                    transition: t,
                    parent: None,
                    path: std::mem::replace(&mut projected, Polyline::new(nq)),
                });
                report.cuts += 1;
                report.pieces_removed += j - i - 1;
                i = j;
            }
            None => {
                pieces.push(path.pieces[i].clone());
                i += 1;
            }
        }
    }
    path.pieces = pieces;
    report
}

/// Projects the straight legs between consecutive `points` onto the leaf of `transition`
/// through the first, into `out` (the points themselves kept exactly); whether every leg
/// was projected to its end.
fn project_route<C: PlanningContext>(
    ctx: &mut C,
    transition: TransitionId,
    points: &[&[f64]],
    out: &mut Polyline,
    leg: &mut Polyline,
) -> bool {
    out.clear();
    out.push(points[0]);
    for w in points.windows(2) {
        if !ctx.project_path(transition, points[0], w[0], w[1], leg)
            || !(leg.last()).is_some_and(|q| ctx.distance(q, w[1]) < REACHED_DISTANCE)
        {
            return false;
        }
        // The leg's first point is the previous leg's end; its last is replaced by the
        // point itself.
        for q in leg.points().skip(1).take(leg.len().saturating_sub(2)) {
            out.push(q);
        }
        out.push(w[1]);
    }
    true
}

/// Junction `k` of `path`: the first configuration of piece `k`, or the path's last one.
fn junction(path: &ManipulationPath, k: usize) -> &[f64] {
    match path.pieces.get(k) {
        Some(p) => p.path.first().unwrap_or_default(),
        None => (path.pieces.last())
            .and_then(|p| p.path.last())
            .unwrap_or_default(),
    }
}
