//! [`remove_detours`]: cuts the detours of a manipulation path through other graph states
//! (a grasp, a release and a re-grasp of the same handle; an object put down and picked
//! up again where it was) where one transition joins their ends directly.
//!
//! Contract: the path keeps its first and last configurations, every piece stays inside
//! one transition's leaf (right-hand sides from its first configuration) and is projected
//! and collision-checked as the search's pieces are; configurations after a cut are
//! unchanged, so the pieces that follow keep their leaves. The result is a function of the
//! path: the only draws are seeded by the junctions' indices.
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
//!
//! Two more walks, over the path the first left, relay through sequences of two or three
//! state steps: the second through a sequence that changes state fewer times than the path
//! does between the junctions, the third through one that changes state as many times,
//! putting objects down fewer times (an object put down by one hand and picked up by the
//! other is handed over in the air instead). The steps are solved from the first junction
//! (its first waypoint aimed at the later junction, at fractions of the way, then at seeded
//! draws around halfway), or their last one is solved backwards from the later junction
//! (aimed where the path last was in another state, else at the first junction) and the two
//! halves meet in the state between. A sequence that would leave an object down where a
//! projection put it is not tried: no other configuration's placement of it can match.
//! (The walks come in this order because a cut found first can remove fewer changes than
//! the ones it stands in for.)

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::graph::{StateId, TransitionId};
use crate::planner::{
    ManipulationPath, PathPiece, PlanGraph, PlanningContext, Polyline, PolylineValidity,
    SegmentValidity,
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

/// Random configurations from which the first waypoint of a relay through several state
/// steps is projected when no fraction of the way gives one.
const RELAY_DRAWS: usize = 24;

/// How far from halfway to the aim towards a random configuration a draw's target lies.
const RELAY_DRAW_STEP: f64 = 0.3;

/// Cuts the detours of `path` in place; see the module doc.
pub fn remove_detours<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    path: &mut ManipulationPath,
) -> DetourReport {
    // One transition per cut over the whole path first, then sequences that change state
    // fewer times, then those that put objects down fewer times: a cut found first can
    // remove fewer state changes than the ones it takes the place of.
    let walks = [Walk::OneTransition, Walk::FewerChanges, Walk::FewerPutDowns];
    let mut report = DetourReport::default();
    for walk in walks {
        let r = cut_pass(ctx, graph, path, walk);
        report.attempts += r.attempts;
        report.cuts += r.cuts;
        report.pieces_removed += r.pieces_removed;
        report.relays += r.relays;
    }
    report
}

/// What one walk along a path cuts with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Walk {
    /// One transition per cut: direct, or a one-step relay.
    OneTransition,
    /// Relays through sequences of state steps that change state fewer times.
    FewerChanges,
    /// Relays through sequences that change state as many times, putting objects down
    /// fewer times.
    FewerPutDowns,
}

/// One walk along `path` cutting detours as `walk` says.
fn cut_pass<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    path: &mut ManipulationPath,
    walk: Walk,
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
            let cut = match walk {
                Walk::OneTransition => cutter.direct(i, j).or_else(|| cutter.relay(i, j)),
                Walk::FewerChanges => cutter.sequence_relay(i, j, false),
                Walk::FewerPutDowns => cutter.sequence_relay(i, j, true),
            };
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

/// The state changes between two junctions (see [`Cutter::span`]).
struct Span {
    changes: usize,
    entry: usize,
    exit: usize,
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
        let span = self.span(i, j)?;
        let (entry, exit) = (span.entry, span.exit);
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
                let ends = Ends {
                    start: q(start),
                    aim: q(aim),
                    via,
                    end: q(end),
                };
                let Some(pieces) = relay(self.ctx, self.graph, &[w], ends, None) else {
                    continue;
                };
                let pieces = if backward {
                    let Some(reversed) = run_backwards(self.graph, &pieces) else {
                        continue;
                    };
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

    /// The state changes between junctions `i` and `j` in different states, and where the
    /// path last entered `j`'s state and last left `i`'s; `None` when the states are the
    /// same or one change joins them.
    fn span(&self, i: usize, j: usize) -> Option<Span> {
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
        Some(Span {
            changes,
            entry,
            exit,
        })
    }

    /// Whether junction `k` is the path's end or the last junction before the path leaves
    /// its state.
    fn leaves_its_state(&self, k: usize) -> bool {
        let next = self.junctions.iter().find(|&&n| n > k);
        next.is_none_or(|&n| self.states[n] != self.states[k])
    }

    /// A relay from junction `i` to junction `j` through a sequence of [`MAX_RELAY_STEPS`]
    /// state steps at most that changes state fewer times than the path between them, or
    /// (`put_downs`) as many times putting objects down fewer times (an object handed over
    /// instead of put down and picked up by the other hand). The steps are solved from `i`,
    /// the last state's loop joining `j`; else the last step is solved backwards from `j`,
    /// the state before it joining the two.
    fn sequence_relay(&mut self, i: usize, j: usize, put_downs: bool) -> Option<Vec<PathPiece>> {
        // Only to the last junction of a run in one state (where the path leaves it): the
        // earlier ones of the run would try the same sequences again.
        if !self.leaves_its_state(j) {
            return None;
        }
        let (from, to) = (self.states[i], self.states[j]);
        let Span { changes, entry, .. } = self.span(i, j)?;
        let via = (entry > i + 1).then(|| junction(self.path, entry - 1));
        // The objects the path puts down between the two junctions.
        let mut released = 0;
        let mut prev = from;
        for &k in self.junctions.iter().filter(|&&k| k > i && k <= j) {
            released += self.graph.objects_released(prev, self.states[k]);
            prev = self.states[k];
        }
        let q = |k: usize| junction(self.path, k);
        // Where the path last was in another state than `j`'s before reaching it (the
        // object held near where `j` has it): the aim of a step solved backwards from `j`.
        let left = (self.junctions.iter().rev())
            .copied()
            .find(|&k| k > i && k < j && self.states[k] != to)
            .unwrap_or(j);
        for steps in state_sequences(self.graph, from, to, changes.min(MAX_RELAY_STEPS)) {
            let puts_down: usize = (steps.iter())
                .map(|&w| {
                    let t = self.graph.transition(w);
                    self.graph.objects_released(t.from, t.to)
                })
                .sum();
            let wanted = if put_downs {
                steps.len() == changes && puts_down < released
            } else {
                steps.len() < changes
            };
            if !wanted {
                continue;
            }
            // A part solved by projection that leaves an object down cannot join a junction
            // that has the object elsewhere: the forward relay needs none in all the steps,
            // the meeting one none before the last step, which must not put one down when
            // run backwards either.
            let Some((last, before)) = steps.split_last() else {
                continue;
            };
            let (last_from, last_to) = {
                let t = self.graph.transition(*last);
                (t.from, t.to)
            };
            let forward = !self.graph.leaves_an_object_down(&steps);
            let meeting = !self.graph.leaves_an_object_down(before)
                && self.graph.objects_released(last_to, last_from) == 0;
            if !forward && !meeting {
                continue;
            }
            self.report.attempts += 1;
            // Draws seeded by the junctions: the result stays a function of the path.
            let mut rng = ChaCha8Rng::seed_from_u64(((i as u64) << 32) | j as u64);
            let mut pieces = None;
            if forward {
                let ends = Ends {
                    start: q(i),
                    aim: q(entry),
                    via,
                    end: q(j),
                };
                pieces = relay(self.ctx, self.graph, &steps, ends, Some(&mut rng));
            }
            if pieces.is_none() && meeting {
                let backs: Vec<TransitionId> = self.graph.state_steps(last_to, last_from).collect();
                // Aimed where the path last was in another state, else where the relay
                // starts (the object held up, not where it lies).
                let aims = if left == i { vec![left] } else { vec![left, i] };
                pieces = aims.into_iter().find_map(|aim| {
                    let ends = Ends {
                        start: q(i),
                        aim: q(aim),
                        via: None,
                        end: q(j),
                    };
                    (backs.iter())
                        .find_map(|&v| meet(self.ctx, self.graph, before, v, ends, Some(&mut rng)))
                });
            }
            if let Some(pieces) = pieces {
                self.report.relays += 1;
                return Some(pieces);
            }
        }
        None
    }
}

/// Most state steps a relay is made of.
const MAX_RELAY_STEPS: usize = 3;

/// The sequences of two to `max_steps` state steps from `from` to `to` that visit no state
/// twice, fewest steps first, in graph order.
pub(crate) fn state_sequences(
    graph: &PlanGraph,
    from: StateId,
    to: StateId,
    max_steps: usize,
) -> Vec<Vec<TransitionId>> {
    let mut found = Vec::new();
    for len in 2..=max_steps {
        let mut stack = vec![(from, Vec::new())];
        while let Some((state, steps)) = stack.pop() {
            if steps.len() == len {
                if state == to {
                    found.push(steps);
                }
                continue;
            }
            let outs: Vec<TransitionId> = graph.steps_out_of(state).collect();
            for w in outs.into_iter().rev() {
                let next = graph.transition(w).to;
                let last = steps.len() + 1 == len;
                let seen = next == from
                    || (steps.iter()).any(|&s: &TransitionId| graph.transition(s).to == next);
                if seen || (next == to) != last {
                    continue;
                }
                let mut longer = steps.clone();
                longer.push(w);
                stack.push((next, longer));
            }
        }
    }
    found
}

/// The configurations a relay runs between.
#[derive(Clone, Copy)]
struct Ends<'a> {
    /// Where it starts.
    start: &'a [f64],
    /// What its first waypoint is aimed at.
    aim: &'a [f64],
    /// A configuration the loop that ends it may pass through (the path's configuration
    /// before it entered that state: a grasp's lift).
    via: Option<&'a [f64]>,
    /// Where it ends.
    end: &'a [f64],
}

/// The pieces of a relay through the state-changing transitions `steps`, one after the
/// other (their sub-edges for waypoint transitions) from `ends.start`, then the loop of the
/// last step's target state to `ends.end` — straight, else through `ends.via`; `None` when
/// a projection does not converge or a piece collides.
fn relay<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    steps: &[TransitionId],
    ends: Ends<'_>,
    draws: Option<&mut ChaCha8Rng>,
) -> Option<Vec<PathPiece>> {
    let Ends {
        start: q_i,
        aim: q_aim,
        via: q_via,
        end: q_j,
    } = ends;
    let target_state = graph.transition(*steps.last()?).to;
    let mut pieces = solve_steps(ctx, graph, steps, q_i, q_aim, draws)?;
    let end = pieces.last()?.path.last()?.to_vec();
    if ctx.distance(&end, q_j) >= REACHED_DISTANCE {
        let mut routes: Vec<Vec<&[f64]>> = vec![vec![&end, q_j]];
        routes.extend(q_via.map(|v| vec![&end[..], v, q_j]));
        // A last sub-edge that lies in the target state and did not move carries on to `q_j`
        // itself when `q_j` is on its leaf (no piece of zero length).
        let last = pieces.last_mut()?;
        let e = last.transition;
        if last.path.length(&*ctx) < REACHED_DISTANCE
            && graph.transition(e).containing_state == target_state
        {
            if let Some(path) = join(ctx, e, &routes) {
                last.path = path;
                return Some(pieces);
            }
        }
        pieces.push(loop_piece(ctx, graph, target_state, &routes)?);
    }
    Some(pieces)
}

/// The pieces of a relay from `ends.start` to `ends.end` that meet in the middle: the state
/// step `back` solved from the end (its first waypoint aimed at `ends.aim`) and run
/// backwards, the steps `forward` solved from the start (aimed at where `back` ended), and
/// the loop of the state between them joining the two.
fn meet<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    forward: &[TransitionId],
    back: TransitionId,
    ends: Ends<'_>,
    mut draws: Option<&mut ChaCha8Rng>,
) -> Option<Vec<PathPiece>> {
    let (q_i, q_back_aim, q_j) = (ends.start, ends.aim, ends.end);
    let middle = graph.transition(back).to;
    let back_pieces = solve_steps(ctx, graph, &[back], q_j, q_back_aim, draws.as_deref_mut())?;
    let back_end = back_pieces.last()?.path.last()?.to_vec();
    let mut pieces = solve_steps(ctx, graph, forward, q_i, &back_end, draws)?;
    let end = pieces.last()?.path.last()?.to_vec();
    if ctx.distance(&end, &back_end) >= REACHED_DISTANCE {
        pieces.push(loop_piece(ctx, graph, middle, &[vec![&end, &back_end]])?);
    }
    pieces.extend(run_backwards(graph, &back_pieces)?);
    Some(pieces)
}

/// `pieces` run backwards, each with its reverse transition; `None` when one has none.
fn run_backwards(graph: &PlanGraph, pieces: &[PathPiece]) -> Option<Vec<PathPiece>> {
    pieces.iter().rev().map(|p| p.reversed(graph)).collect()
}

/// The sub-edges of `steps`, one after the other, solved from `q_start`: each waypoint
/// configuration projected onto its target through the configuration before it, each piece
/// collision-free. The first is aimed at `q_aim`, else fractions of the way nearer, else
/// (with `draws`) configurations drawn around halfway; the later ones stay near the one
/// before. With `draws`, a first waypoint whose later ones fail gives way to the next
/// candidate.
/// `None` when no candidate gives the whole chain.
fn solve_steps<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    steps: &[TransitionId],
    q_start: &[f64],
    q_aim: &[f64],
    mut draws: Option<&mut ChaCha8Rng>,
) -> Option<Vec<PathPiece>> {
    let chain: Vec<(TransitionId, Option<TransitionId>)> = (steps.iter())
        .flat_map(|&w| {
            let (chain, parent) = graph.pieces_of(w);
            chain.into_iter().map(move |e| (e, parent))
        })
        .collect();
    let (&(first, first_parent), rest) = chain.split_first()?;
    let nq = ctx.nq();
    let fractions: &[f64] = if q_aim != q_start {
        &RELAY_FRACTIONS
    } else {
        &[1.0]
    };
    let draw_count = if draws.is_some() { RELAY_DRAWS } else { 0 };
    let (mut target, mut middle, mut drawn) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
    ctx.interpolate(q_start, q_aim, 0.5, &mut middle);
    for k in 0..fractions.len() + draw_count {
        match (fractions.get(k), draws.as_deref_mut()) {
            (Some(&f), _) => ctx.interpolate(q_start, q_aim, f, &mut target),
            (None, Some(rng)) => {
                ctx.random_configuration(rng, &mut drawn);
                ctx.interpolate(&middle, &drawn, RELAY_DRAW_STEP, &mut target);
            }
            (None, None) => break,
        }
        let Some(path) = sub_edge_piece(ctx, graph, first, q_start, q_aim, &mut target) else {
            continue;
        };
        let mut pieces = Vec::with_capacity(chain.len() + 1);
        pieces.push(PathPiece {
            transition: first,
            parent: first_parent,
            path,
        });
        let mut q_prev = target.clone();
        let whole = rest.iter().all(|&(e, parent)| {
            let mut next = q_prev.clone();
            let Some(path) = sub_edge_piece(ctx, graph, e, &q_prev, q_aim, &mut next) else {
                return false;
            };
            q_prev = next;
            pieces.push(PathPiece {
                transition: e,
                parent,
                path,
            });
            true
        });
        if whole || draws.is_none() {
            return whole.then_some(pieces);
        }
    }
    None
}

/// The piece of sub-edge `e` from `q_prev` to `target` projected onto its target (in
/// place), when the projection converges and the piece is collision-free.
fn sub_edge_piece<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    e: TransitionId,
    q_prev: &[f64],
    q_aim: &[f64],
    target: &mut [f64],
) -> Option<Polyline> {
    let converged = if graph.transition(e).leaf_sources.is_empty() {
        ctx.project_target(e, q_prev, target)
    } else {
        ctx.project_target_on_leaf(e, q_prev, q_aim, target)
    };
    // The target alone first: most failures collide there, and one configuration is
    // cheaper to check than the piece.
    if converged && ctx.validate_segment(e, target, target) == SegmentValidity::Valid {
        route_piece(ctx, e, &[q_prev, target])
    } else {
        None
    }
}

/// A piece of a loop of `state` along the first of `routes` that one joins.
fn loop_piece<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    state: StateId,
    routes: &[Vec<&[f64]>],
) -> Option<PathPiece> {
    let loops: Vec<TransitionId> = graph.connecting_transitions(state, state).collect();
    let (t, path) = loops
        .into_iter()
        .find_map(|t| join(ctx, t, routes).map(|p| (t, p)))?;
    Some(PathPiece {
        transition: t,
        parent: None,
        path,
    })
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
