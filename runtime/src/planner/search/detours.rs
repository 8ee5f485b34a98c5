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
//!
//! A later junction in another state, reached through more than one state change, may also
//! be *relayed*: one state-changing transition from the first junction's state to the
//! other's is solved anew from the first junction (its waypoint configurations projected
//! onto their targets through the configuration before them, aimed at the later junction),
//! and its end is joined to the later junction by the target state's loop as above. An
//! object picked up, put down elsewhere and picked up by the other hand is then picked up
//! by that hand where it lay. Failing that, the step back from the later state is solved
//! from the later junction, joined to the first by the first state's loop, and run
//! backwards: a hand puts an object down exactly where the other hand would have.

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
    /// Of the cuts, the relays (a transition solved anew, then the target state's loop).
    pub relays: usize,
}

/// How close (configuration distance) a projected path must end to the junction it aims at.
const REACHED_DISTANCE: f64 = 1e-4;

/// Fractions of the way from the configuration before a waypoint to the configuration
/// aimed at, from which a relay's waypoint is projected in turn (the aim itself first; 0:
/// the target nearest the configuration before it).
const RELAY_FRACTIONS: [f64; 4] = [1.0, 0.5, 0.2, 0.0];

/// Cuts the detours of `path` in place; see the module doc.
pub fn remove_detours<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    path: &mut ManipulationPath,
) -> DetourReport {
    let n = path.pieces.len();
    if n < 2 {
        return DetourReport::default();
    }
    // Junction k is the configuration before piece k (k = n: the path's end).
    let states: Vec<StateId> = (0..=n)
        .map(|k| match k {
            0 => graph.transition(path.pieces[0].transition).from,
            _ => graph.transition(path.pieces[k - 1].transition).to,
        })
        .collect();
    let junctions: Vec<usize> = (0..=n)
        .filter(|&k| !graph.state(states[k]).is_waypoint)
        .collect();
    // Length of the path up to junction k (the pieces between two junctions replaced by a
    // connection that does not leave the state must be longer than it).
    let mut length_to = Vec::with_capacity(n + 1);
    length_to.push(0.0);
    for p in &path.pieces {
        length_to.push(length_to.last().copied().unwrap_or(0.0) + p.path.length(ctx));
    }
    let nq = ctx.nq();
    let mut cutter = Cutter {
        ctx,
        graph,
        path,
        states,
        junctions,
        length_to,
        report: DetourReport::default(),
        projected: Polyline::new(nq),
        leg: Polyline::new(nq),
    };
    let mut pieces: Vec<PathPiece> = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let later: Vec<usize> = (cutter.junctions.iter().rev())
            .copied()
            .take_while(|&j| j >= i + 2)
            .collect();
        let cut = later.into_iter().find_map(|j| {
            let cut = cutter.direct(i, j).or_else(|| cutter.relay(i, j));
            cut.map(|c| (j, c))
        });
        match cut {
            Some((j, replacement)) => {
                cutter.report.cuts += 1;
                cutter.report.pieces_removed += (j - i).saturating_sub(replacement.len());
                pieces.extend(replacement);
                i = j;
            }
            None => {
                pieces.push(cutter.path.pieces[i].clone());
                i += 1;
            }
        }
    }
    let report = cutter.report;
    path.pieces = pieces;
    report
}

/// The state of one [`remove_detours`] pass over a path.
struct Cutter<'a, C> {
    ctx: &'a mut C,
    graph: &'a PlanGraph,
    path: &'a ManipulationPath,
    /// The state of each junction (configuration before piece k; k = n: the end).
    states: Vec<StateId>,
    /// The junctions in a non-waypoint state, in order.
    junctions: Vec<usize>,
    /// The path's length up to each junction.
    length_to: Vec<f64>,
    report: DetourReport,
    projected: Polyline,
    leg: Polyline,
}

impl<C: PlanningContext> Cutter<'_, C> {
    /// One piece of a transition from junction `i`'s state to junction `j`'s joining them
    /// directly (straight, else through the first and last configurations between them on
    /// its leaf), when it cuts a detour or is shorter.
    fn direct(&mut self, i: usize, j: usize) -> Option<Vec<PathPiece>> {
        let (from, to) = (self.states[i], self.states[j]);
        let detour = (i..j).any(|k| self.states[k] != from);
        let before = self.length_to[j] - self.length_to[i];
        let q_i = junction(self.path, i);
        let q_j = junction(self.path, j);
        let transitions: Vec<TransitionId> = self.graph.connecting_transitions(from, to).collect();
        for t in transitions {
            if !self.ctx.on_leaf(t, q_i, q_j) {
                continue;
            }
            // Straight, else through the first and last configurations between the two
            // junctions that lie on the leaf too (the lifts of a release and a re-grasp).
            let via: Vec<usize> = ((i + 1)..j)
                .filter(|&k| self.ctx.on_leaf(t, q_i, junction(self.path, k)))
                .collect();
            let mut routes = vec![vec![i, j]];
            match (via.first(), via.last()) {
                (Some(&a), Some(&b)) if a == b => routes.push(vec![i, a, j]),
                (Some(&a), Some(&b)) => routes.push(vec![i, a, b, j]),
                _ => {}
            }
            for route in routes {
                self.report.attempts += 1;
                let points: Vec<&[f64]> = route.iter().map(|&k| junction(self.path, k)).collect();
                if !project_route(self.ctx, t, &points, &mut self.projected, &mut self.leg) {
                    continue;
                }
                if !(detour || self.projected.length(self.ctx) < before) {
                    continue;
                }
                if matches!(
                    self.ctx.validate_polyline(t, &self.projected),
                    PolylineValidity::Valid
                ) {
                    let path = std::mem::replace(&mut self.projected, Polyline::new(q_i.len()));
                    return Some(vec![PathPiece {
                        transition: t,
                        parent: None,
                        path,
                    }]);
                }
            }
        }
        None
    }

    /// The pieces of a relay from junction `i` to junction `j` in another state, reached
    /// through more than one state change: a state step between their states solved anew
    /// from `i` (aimed at where the path last entered `j`'s state), then that state's loop
    /// to `j`; else the step back from `j`'s state solved from `j` (aimed at where the path
    /// last left `i`'s state), joined to `i` by its state's loop, and run backwards (an
    /// object put down exactly where the goal has it).
    fn relay(&mut self, i: usize, j: usize) -> Option<Vec<PathPiece>> {
        let (from, to) = (self.states[i], self.states[j]);
        let between = || self.junctions.iter().copied().filter(|&k| k >= i && k <= j);
        let mut changes = 0;
        let mut prev = from;
        for k in between() {
            changes += usize::from(self.states[k] != prev);
            prev = self.states[k];
        }
        if to == from || changes < 2 {
            return None;
        }
        let entry = (between().rev())
            .take_while(|&k| self.states[k] == to)
            .last()
            .unwrap_or(j);
        let exit = between()
            .take_while(|&k| self.states[k] == from)
            .last()
            .unwrap_or(i);
        let q = |k: usize| junction(self.path, k);
        // The configurations next to the path's own entry into `to` and exit from `from`
        // (a grasp's lift, a release's lift) route the loops that join a relay.
        let lift_before_entry = (entry > i + 1).then(|| q(entry - 1));
        let lift_after_exit = (exit + 1 < j).then(|| q(exit + 1));
        // Forward: a step from `from` to `to` solved from `i`; backward: a step from `to`
        // to `from` solved from `j`, run backwards.
        let directions = [
            (false, (from, to), (i, entry, j), lift_before_entry),
            (true, (to, from), (j, exit, i), lift_after_exit),
        ];
        for (backward, (a, b), (start, aim, end), via) in directions {
            let steps: Vec<TransitionId> = self.graph.state_steps(a, b).collect();
            for w in steps {
                self.report.attempts += 1;
                let Some(pieces) = relay(self.ctx, self.graph, w, q(start), q(aim), via, q(end))
                else {
                    continue;
                };
                let pieces = if backward {
                    let reversed: Option<Vec<PathPiece>> = pieces
                        .iter()
                        .rev()
                        .map(|p| p.reversed(self.graph))
                        .collect();
                    let Some(reversed) = reversed else { continue };
                    reversed
                } else {
                    pieces
                };
                self.report.relays += 1;
                return Some(pieces);
            }
        }
        None
    }
}

/// The pieces of a relay from `q_i` to `q_j` through the state-changing transition `w`
/// (its sub-edges for a waypoint transition, the first aimed at `q_aim`), then the loop of
/// `w`'s target state to `q_j` — straight, else through `q_via` (the path's configuration
/// before it entered that state: a grasp's lift); `None` when a projection does not
/// converge or a piece collides.
fn relay<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    w: TransitionId,
    q_i: &[f64],
    q_aim: &[f64],
    q_via: Option<&[f64]>,
    q_j: &[f64],
) -> Option<Vec<PathPiece>> {
    let tr = graph.transition(w);
    let (chain, parent) = graph.pieces_of(w);
    let nq = ctx.nq();
    let mut pieces = Vec::with_capacity(chain.len() + 1);
    let mut q_prev = q_i.to_vec();
    let mut target = vec![0.0; nq];
    for (m, &e) in chain.iter().enumerate() {
        // The first configuration aims at the later junction, else nearer the configuration
        // before it (fractions of the way): the first whose piece projects and is
        // collision-free. The waypoints after it stay near the one before (the target
        // state's loop joins the later junction): one projection from there.
        let (aim, fractions): (&[f64], &[f64]) = if m == 0 {
            (q_aim, &RELAY_FRACTIONS)
        } else {
            (&q_prev, &[1.0])
        };
        let level_set = !graph.transition(e).leaf_sources.is_empty();
        let path = fractions.iter().find_map(|&f| {
            ctx.interpolate(&q_prev, aim, f, &mut target);
            let converged = if level_set {
                ctx.project_target_on_leaf(e, &q_prev, q_aim, &mut target)
            } else {
                ctx.project_target(e, &q_prev, &mut target)
            };
            if converged {
                route_piece(ctx, e, &[&q_prev, &target])
            } else {
                None
            }
        })?;
        q_prev.copy_from_slice(&target);
        pieces.push(PathPiece {
            transition: e,
            parent,
            path,
        });
    }
    if ctx.distance(&q_prev, q_j) >= REACHED_DISTANCE {
        let mut routes: Vec<Vec<&[f64]>> = vec![vec![&q_prev, q_j]];
        routes.extend(q_via.map(|v| vec![&q_prev[..], v, q_j]));
        // A last sub-edge that lies in the target state and did not move carries on to `q_j`
        // itself when `q_j` is on its leaf (no piece of zero length).
        let last = pieces.last_mut()?;
        let e = last.transition;
        if last.path.length(&*ctx) < REACHED_DISTANCE
            && graph.transition(e).containing_state == tr.to
        {
            if let Some(path) = join(ctx, e, &routes) {
                last.path = path;
                return Some(pieces);
            }
        }
        let loops: Vec<TransitionId> = graph.connecting_transitions(tr.to, tr.to).collect();
        let (t, path) = loops
            .into_iter()
            .find_map(|t| join(ctx, t, &routes).map(|p| (t, p)))?;
        pieces.push(PathPiece {
            transition: t,
            parent: None,
            path,
        });
    }
    Some(pieces)
}

/// The first of `routes` (each from its first configuration through the others) that lies
/// on the leaf of `transition` through its first configuration and makes a
/// [`route_piece`].
fn join<C: PlanningContext>(
    ctx: &mut C,
    transition: TransitionId,
    routes: &[Vec<&[f64]>],
) -> Option<Polyline> {
    routes.iter().find_map(|route| {
        let on_leaf = route[1..]
            .iter()
            .all(|q| ctx.on_leaf(transition, route[0], q));
        if on_leaf {
            route_piece(ctx, transition, route)
        } else {
            None
        }
    })
}

/// The straight legs between consecutive `points` projected onto the leaf of `transition`
/// through the first (ending at each point exactly), when every leg reaches its end and the
/// whole is collision-free.
fn route_piece<C: PlanningContext>(
    ctx: &mut C,
    transition: TransitionId,
    points: &[&[f64]],
) -> Option<Polyline> {
    let nq = ctx.nq();
    let (mut out, mut leg) = (Polyline::new(nq), Polyline::new(nq));
    let valid = project_route(ctx, transition, points, &mut out, &mut leg)
        && matches!(
            ctx.validate_polyline(transition, &out),
            PolylineValidity::Valid
        );
    valid.then_some(out)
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
