//! One Manipulation-RRT extension, worked out against the roadmap as its iteration found
//! it, and the iteration's extensions spread over the contexts the search was given.
//!
//! Contract: [`grow`] (and [`extend_through`], which the state-sequence walk calls with its
//! own node and transition) reads the roadmap ([`Frontier`]) and changes nothing but its own
//! context's scratch state and its worker's [`DiagnosticsRecorder`]; what it found comes back
//! as a [`Grown`] for the search to add. Each extension draws from its own generator, seeded
//! by a number the search drew for it in order, so that what an iteration proposes is a
//! function of the seed whichever worker (thread) works out which extension. The contexts
//! must answer alike (their caches change speed, never answers); a search on one context
//! and on several gives the same roadmap.
//!
//! # Method
//!
//! From the node of the component nearest to `q_rand` (linear scan with the
//! configuration-space distance): draw one of the transitions leaving its state with
//! probability proportional to its weight (weights `<= 0` are never drawn), or, with
//! [`PlannerSettings::state_guidance`], one that brings the tree a state closer to the other
//! end of the problem; project `q_rand` onto the transition's target set through `q_near`
//! (for a waypoint transition, each waypoint configuration in turn through the previous
//! one); project the straight path onto each (sub-)edge's leaf, validate it for collisions
//! and keep the valid prefix when it ends in the transition's target state. A level-set
//! sub-edge projects onto its target with its foliation's parameters taken from a roadmap
//! node (one of another component when there is one), so the new node lies on that node's
//! leaf.

use std::sync::atomic::{AtomicUsize, Ordering};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::graph::{StateId, TransitionId};

use super::diagnostics::{DiagnosticsRecorder, Event};
use super::roadmap::Roadmap;
use crate::planner::{
    PathPiece, PlanGraph, PlannerSettings, PlanningContext, Polyline, PolylineValidity,
};

/// Where [`project_toward`] retries a projection that did not converge: fractions of the way
/// from the configuration extended from to the sample.
const RETRY_FRACTIONS: [f64; 2] = [0.5, 0.2];

/// A context and what it keeps across the extensions it works out.
pub(super) struct Worker<'c, C> {
    pub(super) ctx: &'c mut C,
    pub(super) recorder: DiagnosticsRecorder,
    /// Node indices (reused buffer of [`leaf_source`]).
    candidates: Vec<usize>,
}

impl<'c, C> Worker<'c, C> {
    pub(super) fn new(ctx: &'c mut C) -> Worker<'c, C> {
        Worker {
            ctx,
            recorder: DiagnosticsRecorder::default(),
            candidates: Vec::new(),
        }
    }
}

/// What the extensions of one iteration read: the roadmap as the iteration found it.
pub(super) struct Frontier<'a> {
    pub(super) graph: &'a PlanGraph,
    pub(super) settings: &'a PlannerSettings,
    pub(super) roadmap: &'a Roadmap,
    pub(super) goals: &'a [usize],
    /// Fewest transitions from each state to the goal's state (computed only for a guided
    /// search).
    pub(super) to_goal: &'a [Option<u32>],
    /// Fewest transitions from the initial state to each state (likewise).
    pub(super) from_init: &'a [Option<u32>],
}

/// One extension to work out: of the component rooted at `root`, with a generator seeded by
/// `seed`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Job {
    pub(super) root: usize,
    pub(super) seed: u64,
}

/// A node an extension found, not yet in the roadmap.
pub(super) struct Grown {
    /// The node extended from.
    pub(super) near: usize,
    pub(super) q: Vec<f64>,
    pub(super) state: StateId,
    pub(super) pieces: Vec<PathPiece>,
    /// For an extension through a level-set sub-edge, the node whose leaf it aimed at.
    pub(super) leaf_node: Option<usize>,
}

/// What an extension through one (sub-)edge gave.
enum PieceOutcome {
    /// The whole piece, ending at the target.
    Complete(Polyline),
    /// A valid prefix only.
    Prefix(Polyline),
    /// Nothing usable.
    Failed,
}

/// Works out `jobs` towards `q_rand` on `workers`, one thread per worker (at most one per
/// job); the results in the order of `jobs`.
pub(super) fn grow_all<C: PlanningContext + Send>(
    workers: &mut [Worker<'_, C>],
    frontier: &Frontier<'_>,
    q_rand: &[f64],
    jobs: &[Job],
) -> Vec<Option<Grown>> {
    let next = AtomicUsize::new(0);
    let work = |w: &mut Worker<'_, C>| {
        let mut done = Vec::new();
        loop {
            let j = next.fetch_add(1, Ordering::Relaxed);
            let Some(&job) = jobs.get(j) else {
                return done;
            };
            done.push((j, grow(w, frontier, q_rand, job)));
        }
    };
    let threads = workers.len().min(jobs.len());
    let mut finished: Vec<(usize, Option<Grown>)> = match workers[..threads].split_first_mut() {
        None => Vec::new(),
        Some((first, [])) => work(first),
        Some((first, rest)) => std::thread::scope(|s| {
            let handles: Vec<_> = rest.iter_mut().map(|w| s.spawn(|| work(w))).collect();
            let mut all = work(first);
            for h in handles {
                all.extend(h.join().expect("an extension thread panicked"));
            }
            all
        }),
    };
    finished.sort_by_key(|&(j, _)| j);
    finished.into_iter().map(|(_, g)| g).collect()
}

/// Works out one extension of `job`'s component towards `q_rand`.
pub(super) fn grow<C: PlanningContext>(
    w: &mut Worker<'_, C>,
    f: &Frontier<'_>,
    q_rand: &[f64],
    job: Job,
) -> Option<Grown> {
    let mut rng = ChaCha8Rng::seed_from_u64(job.seed);
    let near = nearest_in_component(w.ctx, f.roadmap, job.root, q_rand)?;
    let t = draw_transition(f, near, &mut rng)?;
    extend_through(w, f, near, t, q_rand, &mut rng)
}

/// Works out the extension of node `near` through transition `t` towards `q_rand`.
pub(super) fn extend_through<C: PlanningContext>(
    w: &mut Worker<'_, C>,
    f: &Frontier<'_>,
    near: usize,
    t: TransitionId,
    q_rand: &[f64],
    rng: &mut ChaCha8Rng,
) -> Option<Grown> {
    w.recorder.event(f.graph, t, Event::ExtensionAttempt);
    let tr = f.graph.transition(t);
    let (chain, parent) = f.graph.pieces_of(t);
    let mut q_prev = f.roadmap.nodes[near].q.clone();
    let mut pieces = Vec::with_capacity(chain.len());
    let last = chain.len() - 1;
    let mut end_state = tr.to;
    let mut leaf_node = None;
    for (i, &e) in chain.iter().enumerate() {
        let mut q_target = if i == 0 || i == last {
            q_rand.to_vec()
        } else {
            q_prev.clone()
        };
        let leaf = leaf_source(w, f, e, near, rng);
        if let Some(n) = leaf {
            leaf_node = Some(n);
        }
        let leaf_q = leaf.map(|n| f.roadmap.nodes[n].q.as_slice());
        if !project_toward(w.ctx, e, &q_prev, leaf_q, &mut q_target) {
            w.recorder.event(f.graph, t, Event::ProjectionFailure);
            return None;
        }
        let sub = f.graph.transition(e);
        let truncatable = i == last && sub.containing_state == sub.to;
        let (path, complete) = match piece(w, f.graph, t, e, &q_prev, &q_target, truncatable) {
            PieceOutcome::Complete(path) => (path, true),
            PieceOutcome::Prefix(path) => (path, false),
            PieceOutcome::Failed => return None,
        };
        q_prev.copy_from_slice(path.last().expect("non-empty"));
        if !complete {
            end_state = sub.containing_state;
        }
        pieces.push(PathPiece {
            transition: e,
            parent,
            path,
        });
    }
    let near_q = &f.roadmap.nodes[near].q;
    if w.ctx.distance(near_q, &q_prev) < f.settings.min_extension {
        w.recorder.event(f.graph, t, Event::CollisionFailure);
        return None;
    }
    w.recorder.event(f.graph, t, Event::Success);
    Some(Grown {
        near,
        q: q_prev,
        state: end_state,
        pieces,
        leaf_node,
    })
}

/// The node of the component rooted at `root` nearest to `q`.
fn nearest_in_component<C: PlanningContext>(
    ctx: &C,
    roadmap: &Roadmap,
    root: usize,
    q: &[f64],
) -> Option<usize> {
    let mut best = None;
    let mut best_d = f64::INFINITY;
    for (i, n) in roadmap.nodes.iter().enumerate() {
        if roadmap.component(i) != root {
            continue;
        }
        let d = ctx.distance(&n.q, q);
        if d < best_d {
            best_d = d;
            best = Some(i);
        }
    }
    best
}

/// The transition to extend node `near` by. With probability
/// [`PlannerSettings::state_guidance`], one that brings the node's tree a state closer to
/// the other end of the problem (the goal's state for the initial configuration's tree, the
/// initial state for a goal's), when there is one; otherwise M-RRT's draw by weight.
fn draw_transition(f: &Frontier<'_>, near: usize, rng: &mut ChaCha8Rng) -> Option<TransitionId> {
    let state = f.roadmap.nodes[near].state;
    let guidance = f.settings.state_guidance;
    if guidance > 0.0 && rng.random::<f64>() < guidance {
        let c = f.roadmap.component(near);
        let distances = if c == f.roadmap.component(0) {
            Some(f.to_goal)
        } else if f.goals.iter().any(|&g| f.roadmap.component(g) == c) {
            Some(f.from_init)
        } else {
            None
        };
        if let Some(t) = distances.and_then(|d| f.graph.draw_closer_transition(state, d, rng)) {
            return Some(t);
        }
    }
    f.graph.draw_transition(state, rng)
}

/// For a level-set sub-edge, the roadmap node whose leaf the extension from node `near`
/// aims at: drawn uniformly among the nodes in one of the sub-edge's leaf-source states,
/// those of other components than `near`'s when there are any (a leaf of another tree is
/// what lets two trees meet). `None` for any other sub-edge, or when no node qualifies.
/// Draws one number from `rng` when it returns a node.
fn leaf_source<C>(
    w: &mut Worker<'_, C>,
    f: &Frontier<'_>,
    e: TransitionId,
    near: usize,
    rng: &mut ChaCha8Rng,
) -> Option<usize> {
    let sources = &f.graph.transition(e).leaf_sources;
    if sources.is_empty() {
        return None;
    }
    let own = f.roadmap.component(near);
    w.candidates.clear();
    let mut others = false;
    for (i, n) in f.roadmap.nodes.iter().enumerate() {
        if !sources.contains(&n.state) {
            continue;
        }
        let other = f.roadmap.component(i) != own;
        if other && !others {
            others = true;
            w.candidates.clear();
        }
        if other == others {
            w.candidates.push(i);
        }
    }
    if w.candidates.is_empty() {
        return None;
    }
    let k = rng.random_range(0..w.candidates.len());
    Some(w.candidates[k])
}

/// Projects `q` onto the target of sub-edge `e` through `q_from`; when the projection of
/// `q` itself does not converge, retries from points nearer `q_from` (which lies on most of
/// the constraints already): fractions [`RETRY_FRACTIONS`] of the way from `q_from` to `q`.
/// A humanoid's balance with a grasp rarely converges from a uniform sample; from a step
/// toward it, it does. For a level-set sub-edge, `leaf_q` is the configuration whose leaf
/// the target must lie on.
fn project_toward<C: PlanningContext>(
    ctx: &mut C,
    e: TransitionId,
    q_from: &[f64],
    leaf_q: Option<&[f64]>,
    q: &mut [f64],
) -> bool {
    let goal = q.to_vec();
    let project = |ctx: &mut C, q: &mut [f64]| match leaf_q {
        Some(q_leaf) => ctx.project_target_on_leaf(e, q_from, q_leaf, q),
        None => ctx.project_target(e, q_from, q),
    };
    if project(ctx, q) {
        return true;
    }
    for &f in &RETRY_FRACTIONS {
        ctx.interpolate(q_from, &goal, f, q);
        if project(ctx, q) {
            return true;
        }
    }
    false
}

/// Projects and validates the piece `q0 → q1` of sub-edge `e` (counted on `t`).
fn piece<C: PlanningContext>(
    w: &mut Worker<'_, C>,
    graph: &PlanGraph,
    t: TransitionId,
    e: TransitionId,
    q0: &[f64],
    q1: &[f64],
    truncatable: bool,
) -> PieceOutcome {
    let mut path = Polyline::new(q0.len());
    let complete = w.ctx.project_path(e, q0, q0, q1, &mut path);
    if !complete {
        w.recorder.event(graph, t, Event::PathProjectionFailure);
        if !truncatable || path.len() < 2 {
            return PieceOutcome::Failed;
        }
    }
    let valid = valid_prefix(w.ctx, &mut w.recorder, graph, t, e, &mut path);
    if !valid && (!truncatable || path.len() < 2) {
        return PieceOutcome::Failed;
    }
    if complete && valid {
        PieceOutcome::Complete(path)
    } else {
        PieceOutcome::Prefix(path)
    }
}

/// Truncates `path` (of sub-edge `e`) to its collision-free prefix (whole vertices);
/// returns whether the whole path was valid. Collisions are recorded on `t`.
pub(super) fn valid_prefix<C: PlanningContext>(
    ctx: &mut C,
    recorder: &mut DiagnosticsRecorder,
    graph: &PlanGraph,
    t: TransitionId,
    e: TransitionId,
    path: &mut Polyline,
) -> bool {
    match ctx.validate_polyline(e, path) {
        PolylineValidity::Valid => true,
        PolylineValidity::Invalid { valid_points, pair } => {
            recorder.collision(graph, t, pair.as_ref());
            path.truncate(valid_points);
            false
        }
    }
}
