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
//! lie on that transition's leaf through the first, the straight path between them must
//! project onto the leaf to its end and be collision-free. A connection replaces the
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
    let nq = ctx.nq();
    let mut projected = Polyline::new(nq);
    let mut pieces: Vec<PathPiece> = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let from = state_at(i);
        let q_i = junction(path, i).to_vec();
        let mut cut = None;
        for &j in junctions.iter().rev().take_while(|&&j| j >= i + 2) {
            let to = state_at(j);
            let detour = (i..j).any(|k| state_at(k) != from);
            let before: f64 = path.pieces[i..j].iter().map(|p| p.path.length(ctx)).sum();
            let q_j = junction(path, j).to_vec();
            let transitions: Vec<TransitionId> = graph.connecting_transitions(from, to).collect();
            for t in transitions {
                if !ctx.on_leaf(t, &q_i, &q_j) {
                    continue;
                }
                report.attempts += 1;
                if !ctx.project_path(t, &q_i, &q_i, &q_j, &mut projected)
                    || !(projected.last()).is_some_and(|q| ctx.distance(q, &q_j) < REACHED_DISTANCE)
                {
                    continue;
                }
                projected.truncate(projected.len() - 1);
                projected.push(&q_j);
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

/// Junction `k` of `path`: the first configuration of piece `k`, or the path's last one.
fn junction(path: &ManipulationPath, k: usize) -> &[f64] {
    match path.pieces.get(k) {
        Some(p) => p.path.first().unwrap_or_default(),
        None => (path.pieces.last())
            .and_then(|p| p.path.last())
            .unwrap_or_default(),
    }
}
