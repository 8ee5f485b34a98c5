//! [`manipulation_rrt`]: the Manipulation-RRT of the constraint graph (HPP's
//! `ManipulationPlanner`, paper §IV).
//!
//! # Method
//!
//! One iteration draws `q_rand` within the sampling bounds, then for each connected
//! component: takes its node nearest to `q_rand` (linear scan with the configuration-space
//! distance), draws one of the transitions leaving that node's state with probability
//! proportional to its weight (weights `<= 0` are never drawn), projects `q_rand` onto the
//! transition's target set through `q_near` (for a waypoint transition, each waypoint
//! configuration in turn through the previous one), projects the straight path onto each
//! (sub-)edge's leaf, validates it for collisions and keeps the valid prefix when it ends
//! in the transition's target state. A level-set sub-edge (crossed foliation) projects onto
//! its target with its foliation's parameters taken from a roadmap node (one of another
//! component when there is one, drawn uniformly among the nodes of its leaf-source states):
//! the new node then lies on that node's leaf as far as those parameters go, which is how
//! trees whose leaves form continua (a handle whose rotation is free, objects placed
//! anywhere) come to share one. A new node is then connected to that node, and to the
//! nearest nodes of each other component in a state a transition joins to its own, through
//! the transitions between their states (weight-0 loops included) when it lies on their
//! leaf. The search stops when the initial configuration
//! and a goal configuration are in one component, or when a budget is spent.
//!
//! Everything random comes from the caller's seeded [`ChaCha8Rng`]; the order of every loop
//! is fixed, so one seed gives one roadmap.

use std::time::Instant;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::graph::TransitionId;

use super::diagnostics::{DiagnosticsRecorder, Event};
use super::roadmap::{Edge, Roadmap};
use crate::planner::{
    ConfigurationSpace, Diagnostics, Goal, LeafProjector, ManipulationPath, PathPiece, PlanGraph,
    PlannerSettings, PlanningProblem, Polyline, PolylineValidity, SegmentValidator, StopReason,
};

/// Everything the planner needs of the system: configuration space, constraints and
/// collision checking.
pub trait PlanningContext: ConfigurationSpace + LeafProjector + SegmentValidator {}

impl<T: ConfigurationSpace + LeafProjector + SegmentValidator> PlanningContext for T {}

/// The result of a successful search.
#[derive(Clone, Debug)]
pub struct SearchResult {
    /// The path found (not yet optimised).
    pub path: ManipulationPath,
    /// The report of the search.
    pub diagnostics: Diagnostics,
}

/// Runs the Manipulation-RRT. On failure, returns the diagnostics (with their stop reason).
pub fn manipulation_rrt<C: PlanningContext>(
    ctx: &mut C,
    graph: &PlanGraph,
    problem: &PlanningProblem,
    settings: &PlannerSettings,
    rng: &mut ChaCha8Rng,
) -> Result<SearchResult, Box<Diagnostics>> {
    let start = Instant::now();
    let mut search = Search {
        ctx,
        graph,
        settings,
        roadmap: Roadmap::default(),
        recorder: DiagnosticsRecorder::default(),
        goals: Vec::new(),
        scratch: Polyline::new(problem.q_init.len()),
        candidates: Vec::new(),
        to_goal: Vec::new(),
        from_init: Vec::new(),
    };
    if settings.state_guidance > 0.0 {
        search.to_goal = graph.state_distances(problem.goal.state(), true);
        search.from_init = graph.state_distances(problem.init_state, false);
    }
    let init = search
        .roadmap
        .add_node(problem.q_init.clone(), problem.init_state);
    // A goal the start already meets (`goal: {}`, or the start's own values) needs no
    // motion: the path is empty.
    if goal_met_at_start(search.ctx, problem) {
        let diagnostics = search.diagnostics(StopReason::Solved, 0, start);
        return Ok(SearchResult {
            path: ManipulationPath { pieces: Vec::new() },
            diagnostics,
        });
    }
    search.add_goals(&problem.goal, rng, start);
    let mut iterations = 0;
    let mut reason = if search.goals.is_empty() {
        if settings.stop.is_raised() {
            StopReason::Stopped
        } else if start.elapsed() >= settings.time_budget {
            StopReason::TimeBudget
        } else {
            StopReason::NoGoalConfiguration
        }
    } else {
        StopReason::IterationBudget
    };
    if !search.goals.is_empty() {
        for g in search.goals.clone() {
            let _ = search.try_connect_nodes(init, g);
        }
        let nq = problem.q_init.len();
        let mut q_rand = vec![0.0; nq];
        'search: loop {
            if search.solved(init).is_some() {
                reason = StopReason::Solved;
                break;
            }
            if iterations >= settings.max_iterations {
                reason = StopReason::IterationBudget;
                break;
            }
            if start.elapsed() >= settings.time_budget {
                reason = StopReason::TimeBudget;
                break;
            }
            if settings.stop.is_raised() {
                reason = StopReason::Stopped;
                break;
            }
            iterations += 1;
            search.ctx.random_configuration(rng, &mut q_rand);
            for root in search.roadmap.component_roots() {
                if search.roadmap.component(root) != root {
                    continue; // merged during this iteration
                }
                let Some(near) = search.nearest_in_component(root, &q_rand) else {
                    continue;
                };
                if let Some(new) = search.extend(near, &q_rand, rng) {
                    search.connect_to_other_components(new.node, new.leaf_node);
                    if search.solved(init).is_some() {
                        reason = StopReason::Solved;
                        break 'search;
                    }
                }
            }
        }
    }
    let path = match reason {
        StopReason::Solved => search
            .solved(init)
            .and_then(|g| search.roadmap.extract_path(graph, init, g)),
        _ => None,
    };
    let diagnostics = search.diagnostics(reason, iterations, start);
    match path {
        Some(path) => Ok(SearchResult { path, diagnostics }),
        None => Err(Box::new(diagnostics)),
    }
}

/// How close (configuration distance, or m / rad per given coordinate) the start must be to
/// a goal to meet it without moving.
const GOAL_MET_DISTANCE: f64 = 1e-9;

/// Whether the start configuration already is a goal configuration.
fn goal_met_at_start<C: PlanningContext>(ctx: &C, problem: &PlanningProblem) -> bool {
    let q = &problem.q_init;
    match &problem.goal {
        Goal::Configuration { q: goal, state } => {
            *state == problem.init_state && ctx.distance(q, goal) <= GOAL_MET_DISTANCE
        }
        Goal::Partial { state, values, .. } => {
            *state == problem.init_state
                && values
                    .iter()
                    .all(|&(i, v)| q.get(i).is_some_and(|x| (x - v).abs() <= GOAL_MET_DISTANCE))
        }
    }
}

/// Where [`Search::project_toward`] retries a projection that did not converge: fractions
/// of the way from the configuration extended from to the sample.
const RETRY_FRACTIONS: [f64; 2] = [0.5, 0.2];

struct Search<'a, C> {
    ctx: &'a mut C,
    graph: &'a PlanGraph,
    settings: &'a PlannerSettings,
    roadmap: Roadmap,
    recorder: DiagnosticsRecorder,
    goals: Vec<usize>,
    scratch: Polyline,
    /// Node indices (reused buffer of [`Search::leaf_source`]).
    candidates: Vec<usize>,
    /// Fewest transitions from each state to the goal's state (computed only for a guided
    /// search).
    to_goal: Vec<Option<u32>>,
    /// Fewest transitions from the initial state to each state (likewise).
    from_init: Vec<Option<u32>>,
}

/// A node an extension added.
struct Extension {
    node: usize,
    /// For an extension through a level-set sub-edge, the node whose leaf it aimed at.
    leaf_node: Option<usize>,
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

impl<C: PlanningContext> Search<'_, C> {
    fn record(&mut self, t: TransitionId, event: Event) {
        let name = &self.graph.transition(t).name;
        self.recorder.record(t.index(), name, event);
    }

    /// Samples the goal configurations; the sampling counts against the time budget and
    /// stops on a stop request.
    fn add_goals(&mut self, goal: &Goal, rng: &mut ChaCha8Rng, start: Instant) {
        match goal {
            Goal::Configuration { q, state } => {
                if self.ctx.validate_configuration(*state, q).is_ok() {
                    let n = self.roadmap.add_node(q.clone(), *state);
                    self.goals.push(n);
                }
            }
            Goal::Partial {
                state,
                values,
                guesses,
                tolerance,
            } => {
                let nq = self.ctx.nq();
                let exact: Vec<usize> = values.iter().map(|&(i, _)| i).collect();
                let mut q = vec![0.0; nq];
                // The given values locked; past half the attempts with nothing found and a
                // tolerance, the given values only start the projection.
                let relax_after = if *tolerance > 0.0 {
                    self.settings.goal_sample_attempts / 2
                } else {
                    usize::MAX
                };
                for attempt in 0..self.settings.goal_sample_attempts {
                    if self.goals.len() >= self.settings.goal_samples
                        || start.elapsed() >= self.settings.time_budget
                        || self.settings.stop.is_raised()
                    {
                        break;
                    }
                    let relaxed = self.goals.is_empty() && attempt >= relax_after;
                    self.ctx.random_configuration(rng, &mut q);
                    for &(i, v) in guesses.iter().chain(values) {
                        q[i] = v;
                    }
                    let locked: &[usize] = if relaxed { &[] } else { &exact };
                    if !self.ctx.project_state(*state, locked, &mut q) {
                        continue;
                    }
                    if relaxed && values.iter().any(|&(i, v)| (q[i] - v).abs() > *tolerance) {
                        continue;
                    }
                    if self.ctx.validate_configuration(*state, &q).is_err() {
                        continue;
                    }
                    let n = self.roadmap.add_node(q.clone(), *state);
                    self.goals.push(n);
                }
            }
        }
    }

    /// A goal node in the component of `init`.
    fn solved(&self, init: usize) -> Option<usize> {
        let c = self.roadmap.component(init);
        self.goals
            .iter()
            .copied()
            .find(|&g| self.roadmap.component(g) == c)
    }

    fn nearest_in_component(&self, root: usize, q: &[f64]) -> Option<usize> {
        let mut best = None;
        let mut best_d = f64::INFINITY;
        for (i, n) in self.roadmap.nodes.iter().enumerate() {
            if self.roadmap.component(i) != root {
                continue;
            }
            let d = self.ctx.distance(&n.q, q);
            if d < best_d {
                best_d = d;
                best = Some(i);
            }
        }
        best
    }

    /// The transition to extend node `near` by. With probability
    /// [`PlannerSettings::state_guidance`], one that brings the node's tree a state closer
    /// to the other end of the problem (the goal's state for the initial configuration's
    /// tree, the initial state for a goal's), when there is one; otherwise M-RRT's draw
    /// by weight.
    fn draw_transition(&self, near: usize, rng: &mut ChaCha8Rng) -> Option<TransitionId> {
        let state = self.roadmap.nodes[near].state;
        let guidance = self.settings.state_guidance;
        if guidance > 0.0 && rng.random::<f64>() < guidance {
            let c = self.roadmap.component(near);
            let distances = if c == self.roadmap.component(0) {
                Some(&self.to_goal)
            } else if self.goals.iter().any(|&g| self.roadmap.component(g) == c) {
                Some(&self.from_init)
            } else {
                None
            };
            if let Some(t) =
                distances.and_then(|d| self.graph.draw_closer_transition(state, d, rng))
            {
                return Some(t);
            }
        }
        self.graph.draw_transition(state, rng)
    }

    /// Extends the roadmap from node `near` towards `q_rand`; returns the new node.
    fn extend(&mut self, near: usize, q_rand: &[f64], rng: &mut ChaCha8Rng) -> Option<Extension> {
        let t = self.draw_transition(near, rng)?;
        self.record(t, Event::ExtensionAttempt);
        let tr = self.graph.transition(t);
        let (chain, parent) = self.graph.pieces_of(t);
        let mut q_prev = self.roadmap.nodes[near].q.clone();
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
            let leaf = self.leaf_source(e, near, rng);
            if let Some(n) = leaf {
                leaf_node = Some(n);
            }
            if !self.project_toward(e, &q_prev, leaf, &mut q_target) {
                self.record(t, Event::ProjectionFailure);
                return None;
            }
            let sub = self.graph.transition(e);
            let truncatable = i == last && sub.containing_state == sub.to;
            match self.piece(t, e, &q_prev, &q_target, truncatable) {
                PieceOutcome::Complete(path) => {
                    q_prev.copy_from_slice(path.last().expect("non-empty"));
                    pieces.push(PathPiece {
                        transition: e,
                        parent,
                        path,
                    });
                }
                PieceOutcome::Prefix(path) => {
                    q_prev.copy_from_slice(path.last().expect("non-empty"));
                    end_state = sub.containing_state;
                    pieces.push(PathPiece {
                        transition: e,
                        parent,
                        path,
                    });
                }
                PieceOutcome::Failed => return None,
            }
        }
        let near_q = &self.roadmap.nodes[near].q;
        if self.ctx.distance(near_q, &q_prev) < self.settings.min_extension {
            self.record(t, Event::CollisionFailure);
            return None;
        }
        self.record(t, Event::Success);
        let new = self.roadmap.add_node(q_prev, end_state);
        self.roadmap.add_edge(Edge {
            from: near,
            to: new,
            pieces,
        });
        Some(Extension {
            node: new,
            leaf_node,
        })
    }

    /// For a level-set sub-edge, the roadmap node whose leaf the extension from node `near`
    /// aims at: drawn uniformly among the nodes in one of the sub-edge's leaf-source states,
    /// those of other components than `near`'s when there are any (a leaf of another tree
    /// is what lets two trees meet). `None` for any other sub-edge, or when no node
    /// qualifies. Draws one number from `rng` when it returns a node.
    fn leaf_source(&mut self, e: TransitionId, near: usize, rng: &mut ChaCha8Rng) -> Option<usize> {
        let graph = self.graph;
        let sources = &graph.transition(e).leaf_sources;
        if sources.is_empty() {
            return None;
        }
        let own = self.roadmap.component(near);
        self.candidates.clear();
        let mut others = false;
        for (i, n) in self.roadmap.nodes.iter().enumerate() {
            if !sources.contains(&n.state) {
                continue;
            }
            let other = self.roadmap.component(i) != own;
            if other && !others {
                others = true;
                self.candidates.clear();
            }
            if other == others {
                self.candidates.push(i);
            }
        }
        if self.candidates.is_empty() {
            return None;
        }
        let k = rng.random_range(0..self.candidates.len());
        Some(self.candidates[k])
    }

    /// Projects `q` onto the target of sub-edge `e` through `q_from`; when the projection
    /// of `q` itself does not converge, retries from points nearer `q_from` (which lies on
    /// most of the constraints already): fractions [`RETRY_FRACTIONS`] of the way from
    /// `q_from` to `q`. A humanoid's balance with a grasp rarely converges from a uniform
    /// sample; from a step toward it, it does.
    /// For a level-set sub-edge, `leaf` is the node whose leaf the target must lie on.
    fn project_toward(
        &mut self,
        e: TransitionId,
        q_from: &[f64],
        leaf: Option<usize>,
        q: &mut [f64],
    ) -> bool {
        let goal = q.to_vec();
        let leaf_q = leaf.map(|n| self.roadmap.nodes[n].q.clone());
        let project = |ctx: &mut C, q: &mut [f64]| match &leaf_q {
            Some(q_leaf) => ctx.project_target_on_leaf(e, q_from, q_leaf, q),
            None => ctx.project_target(e, q_from, q),
        };
        if project(self.ctx, q) {
            return true;
        }
        for &f in &RETRY_FRACTIONS {
            self.ctx.interpolate(q_from, &goal, f, q);
            if project(self.ctx, q) {
                return true;
            }
        }
        false
    }

    /// Projects and validates the piece `q0 → q1` of sub-edge `e` (counted on `t`).
    fn piece(
        &mut self,
        t: TransitionId,
        e: TransitionId,
        q0: &[f64],
        q1: &[f64],
        truncatable: bool,
    ) -> PieceOutcome {
        let mut path = Polyline::new(q0.len());
        let complete = self.ctx.project_path(e, q0, q0, q1, &mut path);
        if !complete {
            self.record(t, Event::PathProjectionFailure);
            if !truncatable || path.len() < 2 {
                return PieceOutcome::Failed;
            }
        }
        let valid = self.valid_prefix(t, e, &mut path);
        if !valid && (!truncatable || path.len() < 2) {
            return PieceOutcome::Failed;
        }
        if complete && valid {
            PieceOutcome::Complete(path)
        } else {
            PieceOutcome::Prefix(path)
        }
    }

    /// Truncates `path` to its collision-free prefix (whole vertices); returns whether the
    /// whole path was valid. Collisions are recorded on `t`.
    fn valid_prefix(&mut self, t: TransitionId, e: TransitionId, path: &mut Polyline) -> bool {
        match self.ctx.validate_polyline(e, path) {
            PolylineValidity::Valid => true,
            PolylineValidity::Invalid { valid_points, pair } => {
                self.record_collision(t, pair);
                path.truncate(valid_points);
                false
            }
        }
    }

    fn record_collision(&mut self, t: TransitionId, pair: Option<crate::planner::CollisionPair>) {
        let name = &self.graph.transition(t).name;
        match pair {
            Some(p) => self.recorder.record_pair(t.index(), name, &p),
            None => self
                .recorder
                .record(t.index(), name, Event::CollisionFailure),
        }
    }

    /// Tries to connect node `new` to each other component: first to `leaf_node` (the node
    /// whose leaf a level-set extension aimed at), then to the nearest nodes of each
    /// component in a state a transition joins to `new`'s.
    fn connect_to_other_components(&mut self, new: usize, leaf_node: Option<usize>) {
        if let Some(l) = leaf_node {
            if self.roadmap.component(l) != self.roadmap.component(new) {
                let _ = self.try_connect_nodes(new, l) || self.try_connect_nodes(l, new);
            }
        }
        let s_new = self.roadmap.nodes[new].state;
        for root in self.roadmap.component_roots() {
            if self.roadmap.component(root) == self.roadmap.component(new) {
                continue;
            }
            let graph = self.graph;
            let joined = |s: crate::graph::StateId| {
                graph.connecting_transitions(s_new, s).next().is_some()
                    || graph.connecting_transitions(s, s_new).next().is_some()
            };
            let mut candidates: Vec<(f64, usize)> = (0..self.roadmap.nodes.len())
                .filter(|&m| {
                    self.roadmap.component(m) == root && joined(self.roadmap.nodes[m].state)
                })
                .map(|m| {
                    (
                        self.ctx
                            .distance(&self.roadmap.nodes[m].q, &self.roadmap.nodes[new].q),
                        m,
                    )
                })
                .collect();
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(_, m) in candidates.iter().take(self.settings.connect_neighbours) {
                if self.try_connect_nodes(new, m) || self.try_connect_nodes(m, new) {
                    break;
                }
            }
        }
    }

    /// Tries a direct path from node `a` to node `b` through a transition between their
    /// states on whose leaf (through `a`) `b` lies.
    fn try_connect_nodes(&mut self, a: usize, b: usize) -> bool {
        let (sa, sb) = (self.roadmap.nodes[a].state, self.roadmap.nodes[b].state);
        let transitions: Vec<TransitionId> = self.graph.connecting_transitions(sa, sb).collect();
        for t in transitions {
            self.record(t, Event::ConnectionAttempt);
            let qa = self.roadmap.nodes[a].q.clone();
            let qb = self.roadmap.nodes[b].q.clone();
            if !self.ctx.on_leaf(t, &qa, &qb) {
                continue;
            }
            let mut path = std::mem::replace(&mut self.scratch, Polyline::new(qa.len()));
            let complete = self.ctx.project_path(t, &qa, &qa, &qb, &mut path);
            let reached = complete
                && path
                    .last()
                    .is_some_and(|q| self.ctx.distance(q, &qb) < 1e-4);
            if !reached {
                self.record(t, Event::PathProjectionFailure);
                self.scratch = path;
                continue;
            }
            let n = path.len();
            path.truncate(n - 1);
            path.push(&qb);
            if !self.valid_prefix(t, t, &mut path) {
                self.scratch = path;
                continue;
            }
            self.record(t, Event::ConnectionSuccess);
            self.roadmap.add_edge(Edge {
                from: a,
                to: b,
                pieces: vec![PathPiece {
                    transition: t,
                    parent: None,
                    path,
                }],
            });
            return true;
        }
        false
    }

    fn diagnostics(self, reason: StopReason, iterations: usize, start: Instant) -> Diagnostics {
        let mut reached = vec![false; self.graph.state_count()];
        for n in &self.roadmap.nodes {
            reached[n.state.index()] = true;
        }
        Diagnostics {
            stop_reason: Some(reason),
            iterations,
            elapsed_ms: start.elapsed().as_secs_f64() * 1e3,
            nodes: self.roadmap.nodes.len(),
            components: self.roadmap.component_roots().len(),
            goal_configurations: self.goals.len(),
            states_reached: self
                .graph
                .states()
                .filter(|(id, _)| reached[id.index()])
                .map(|(_, s)| s.name.clone())
                .collect(),
            transitions: self.recorder.finish(),
            not_built: Vec::new(),
        }
    }
}
