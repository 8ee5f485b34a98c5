//! [`manipulation_rrt`]: the Manipulation-RRT of the constraint graph (HPP's
//! `ManipulationPlanner`, paper §IV).
//!
//! Contract: everything random comes from the caller's seeded [`ChaCha8Rng`] and the order
//! of every loop is fixed, so one seed gives one roadmap. The search runs on one context or
//! on several (one thread each); the roadmap, and so the path,
//! is the same on any number of them.
//!
//! # Method
//!
//! With a share of the iteration and time budgets for it ([`PlannerSettings::walk_share`]: a goal
//! that frees the objects; as many extensions as that share of
//! [`PlannerSettings::max_iterations`]), the start's tree first walks a shortest state sequence,
//! depth first: from each node it reaches, extensions through a step of the sequence toward random
//! configurations, backing up a state when [`SEQUENCE_ATTEMPTS`] of them fail; at the goal's state,
//! a goal configuration on the node's own leaf. Then Manipulation-RRT goes on from the roadmap the
//! walk left.
//!
//! One iteration draws `q_rand` within the sampling bounds and one generator seed for each
//! connected component. The components' extensions towards `q_rand` are then worked out
//! against the roadmap as the iteration found it, on as many contexts as there are
//! (`super::extension`: nearest node, transition drawn by weight, target projected, path
//! projected onto the leaf and validated). Their nodes are added in the order of the
//! components' roots. A new node is connected to the node whose leaf it aimed at (a
//! level-set extension), and to the nearest nodes of each other component in a state a
//! transition joins to its own, through the transitions between their states (weight-0
//! loops included) when it lies on their leaf. The search stops when the initial
//! configuration and a goal configuration are in one component, or when a budget is spent.

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::graph::TransitionId;

use super::diagnostics::Event;
use super::extension::{extend_through, grow_all, valid_prefix, Frontier, Grown, Job, Worker};
use super::roadmap::{Edge, Roadmap};
use crate::planner::{
    ConfigurationSpace, Diagnostics, Goal, LeafProjector, ManipulationPath, PathPiece, PlanGraph,
    PlannerSettings, PlanningProblem, Polyline, SearchStage, SegmentValidator, StopReason,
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

/// Runs the Manipulation-RRT with the extensions of each iteration spread over `contexts`
/// (one thread each; the first also does everything else). The contexts must be built
/// alike: the result is that on the first alone. On failure, returns the diagnostics (with
/// their stop reason).
///
/// # Panics
/// When `contexts` is empty.
pub fn manipulation_rrt<C: PlanningContext + Send>(
    contexts: &mut [C],
    graph: &PlanGraph,
    problem: &PlanningProblem,
    settings: &PlannerSettings,
    rng: &mut ChaCha8Rng,
) -> Result<SearchResult, Box<Diagnostics>> {
    assert!(!contexts.is_empty(), "a search needs a context");
    let start = Instant::now();
    let mut search = Search {
        workers: contexts.iter_mut().map(Worker::new).collect(),
        graph,
        settings,
        roadmap: Roadmap::default(),
        goals: Vec::new(),
        scratch: Polyline::new(problem.q_init.len()),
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
    if goal_met_at_start(search.ctx(), problem) {
        let diagnostics = search.diagnostics(StopReason::Solved, 0, start);
        return Ok(SearchResult {
            path: ManipulationPath { pieces: Vec::new() },
            diagnostics,
        });
    }
    search.add_goals(&problem.goal, rng, start);
    let mut iterations = 0;
    let mut solved_by = SearchStage::ManipulationRrt;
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
        let walk = settings.walk_share(&problem.goal);
        if walk > 0.0 && search.solved(init).is_none() {
            // A count bounds the walk, so that where it stops is a function of the seed;
            // the deadline only guards the time budget.
            let extensions = (walk * settings.max_iterations as f64).ceil() as usize;
            let deadline = start + settings.time_budget.mul_f64(walk);
            search.walk_sequence(init, problem, rng, extensions, deadline);
            if search.solved(init).is_some() {
                solved_by = SearchStage::SequenceWalk;
            }
        }
        let nq = problem.q_init.len();
        let mut q_rand = vec![0.0; nq];
        let mut jobs = Vec::new();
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
            search.ctx().random_configuration(rng, &mut q_rand);
            jobs.clear();
            for root in search.roadmap.component_roots() {
                jobs.push(Job {
                    root,
                    seed: rng.random(),
                });
            }
            for grown in search.grow(&q_rand, &jobs).into_iter().flatten() {
                search.add_grown(grown, &problem.goal);
                if search.solved(init).is_some() {
                    reason = StopReason::Solved;
                    break 'search;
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
    let mut diagnostics = search.diagnostics(reason, iterations, start);
    if path.is_some() {
        diagnostics.solved_by = Some(solved_by);
    }
    match path {
        Some(path) => Ok(SearchResult { path, diagnostics }),
        None => Err(Box::new(diagnostics)),
    }
}

/// Extensions tried from each node of the walk along a state sequence before it backs up.
const SEQUENCE_ATTEMPTS: usize = 40;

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

struct Search<'a, 'c, C> {
    /// One per context; the first also samples, connects and records for the search.
    workers: Vec<Worker<'c, C>>,
    graph: &'a PlanGraph,
    settings: &'a PlannerSettings,
    roadmap: Roadmap,
    goals: Vec<usize>,
    scratch: Polyline,
    /// Fewest transitions from each state to the goal's state (computed only for a guided
    /// search).
    to_goal: Vec<Option<u32>>,
    /// Fewest transitions from the initial state to each state (likewise).
    from_init: Vec<Option<u32>>,
}

impl<'c, C: PlanningContext + Send> Search<'_, 'c, C> {
    /// The context that samples and connects.
    fn ctx(&mut self) -> &mut C {
        self.workers[0].ctx
    }

    fn record(&mut self, t: TransitionId, event: Event) {
        self.workers[0].recorder.event(self.graph, t, event);
    }

    /// The workers, and what their extensions read: the roadmap as it is.
    fn split(&mut self) -> (&mut [Worker<'c, C>], Frontier<'_>) {
        let frontier = Frontier {
            graph: self.graph,
            settings: self.settings,
            roadmap: &self.roadmap,
            goals: &self.goals,
            to_goal: &self.to_goal,
            from_init: &self.from_init,
        };
        (&mut self.workers, frontier)
    }

    /// Works out the extensions of `jobs` towards `q_rand` against the roadmap as it is.
    fn grow(&mut self, q_rand: &[f64], jobs: &[Job]) -> Vec<Option<Grown>> {
        let (workers, frontier) = self.split();
        grow_all(workers, &frontier, q_rand, jobs)
    }

    /// Adds the node and edge of `grown` to the roadmap and connects the node as every new
    /// node is ([`Search::connect_to_other_components`], [`Search::goal_on_its_leaf`]);
    /// returns the node.
    fn add_grown(&mut self, grown: Grown, goal: &Goal) -> usize {
        let new = self.roadmap.add_node(grown.q, grown.state);
        self.roadmap.add_edge(Edge {
            from: grown.near,
            to: new,
            pieces: grown.pieces,
        });
        self.connect_to_other_components(new, grown.leaf_node);
        self.goal_on_its_leaf(new, goal);
        new
    }

    /// Samples the goal configurations; the sampling counts against the time budget and
    /// stops on a stop request.
    fn add_goals(&mut self, goal: &Goal, rng: &mut ChaCha8Rng, start: Instant) {
        match goal {
            Goal::Configuration { q, state } => {
                if self.ctx().validate_configuration(*state, q).is_ok() {
                    let n = self.roadmap.add_node(q.clone(), *state);
                    self.goals.push(n);
                }
            }
            Goal::Partial {
                state,
                values,
                guesses,
                tolerance,
                ..
            } => {
                let nq = self.ctx().nq();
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
                    self.ctx().random_configuration(rng, &mut q);
                    for &(i, v) in guesses.iter().chain(values) {
                        q[i] = v;
                    }
                    let locked: &[usize] = if relaxed { &[] } else { &exact };
                    if !self.ctx().project_state(*state, locked, &mut q) {
                        continue;
                    }
                    if relaxed && values.iter().any(|&(i, v)| (q[i] - v).abs() > *tolerance) {
                        continue;
                    }
                    if self.ctx().validate_configuration(*state, &q).is_err() {
                        continue;
                    }
                    let n = self.roadmap.add_node(q.clone(), *state);
                    self.goals.push(n);
                }
            }
        }
    }

    /// Walks the start's tree along a shortest state sequence to the goal's state, depth
    /// first: up to [`SEQUENCE_ATTEMPTS`] extensions from each node it reaches through a
    /// step of the sequence (toward a random configuration, as M-RRT's), backing up a state
    /// when they all fail. Its nodes and edges go into the roadmap and are connected as
    /// M-RRT's are; at the goal's state, the goal is joined ([`Search::goal_on_its_leaf`]).
    /// Each node is projected from the one before, so the leaves chain as the sequence
    /// needs. Stops when solved, after `extensions` extensions, when `deadline` passes or on
    /// a stop request.
    fn walk_sequence(
        &mut self,
        init: usize,
        problem: &PlanningProblem,
        rng: &mut ChaCha8Rng,
        mut extensions: usize,
        deadline: Instant,
    ) {
        let graph = self.graph;
        let goal_state = problem.goal.state();
        let Some(states) =
            graph.shortest_state_sequence(problem.init_state, goal_state, &problem.must_visit)
        else {
            return;
        };
        if states.len() < 2 {
            return;
        }
        // The state steps from each state of the sequence to the next.
        let steps: Vec<Vec<TransitionId>> = (states.windows(2))
            .map(|w| graph.state_steps(w[0], w[1]).collect())
            .collect();
        let mut q_rand = vec![0.0; problem.q_init.len()];
        // (node, attempts left from it) per state of the sequence reached, the goal's aside.
        let mut stack: Vec<(usize, usize)> = vec![(init, SEQUENCE_ATTEMPTS)];
        while let Some(&(node, left)) = stack.last() {
            if extensions == 0 || Instant::now() >= deadline || self.settings.stop.is_raised() {
                return;
            }
            if left == 0 {
                stack.pop();
                continue;
            }
            let depth = stack.len() - 1;
            stack[depth].1 -= 1;
            extensions -= 1;
            let steps = &steps[depth];
            if steps.is_empty() {
                return;
            }
            let t = steps[rng.random_range(0..steps.len())];
            self.ctx().random_configuration(rng, &mut q_rand);
            let mut own = ChaCha8Rng::seed_from_u64(rng.random());
            let (workers, frontier) = self.split();
            let grown = extend_through(&mut workers[0], &frontier, node, t, &q_rand, &mut own);
            let Some(grown) = grown.filter(|g| g.state == states[depth + 1]) else {
                continue;
            };
            let new = self.add_grown(grown, &problem.goal);
            if self.solved(init).is_some() {
                return;
            }
            if depth + 2 < states.len() {
                stack.push((new, SEQUENCE_ATTEMPTS));
            }
        }
    }

    /// For a partial goal that frees the objects, node `n` in the goal's state makes a goal
    /// configuration of its own leaf: its configuration with the goal's given values, kept when it
    /// lies in the goal's state and on the leaf of one of the state's loops through `n`, is
    /// collision-free, and the loop joins the two. Objects whose pose the goal leaves free then
    /// stay where `n` has them (an assembly put down anywhere, the arms back to their given
    /// posture); goal configurations sampled beforehand almost never share their leaf.
    fn goal_on_its_leaf(&mut self, n: usize, goal: &Goal) {
        let Goal::Partial {
            state,
            values,
            frees_objects: true,
            ..
        } = goal
        else {
            return;
        };
        let c = self.roadmap.component(n);
        if self.roadmap.nodes[n].state != *state
            || (self.goals.iter()).any(|&g| self.roadmap.component(g) == c)
        {
            return;
        }
        let mut q = self.roadmap.nodes[n].q.clone();
        for &(i, v) in values {
            q[i] = v;
        }
        let graph = self.graph;
        let ctx = &mut *self.workers[0].ctx;
        let q_n = &self.roadmap.nodes[n].q;
        if ctx.distance(&q, q_n) <= GOAL_MET_DISTANCE {
            self.goals.push(n);
            return;
        }
        let mut loops = graph.connecting_transitions(*state, *state);
        if !ctx.satisfies_state(*state, &q)
            || !loops.any(|t| ctx.on_leaf(t, q_n, &q))
            || ctx.validate_configuration(*state, &q).is_err()
        {
            return;
        }
        let g = self.roadmap.add_node(q, *state);
        if self.try_connect_nodes(n, g) {
            self.goals.push(g);
        } else {
            self.roadmap.pop_node();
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
                        self.workers[0]
                            .ctx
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
            if !self.ctx().on_leaf(t, &qa, &qb) {
                continue;
            }
            let mut path = std::mem::replace(&mut self.scratch, Polyline::new(qa.len()));
            let complete = self.ctx().project_path(t, &qa, &qa, &qb, &mut path);
            let reached = complete
                && path
                    .last()
                    .is_some_and(|q| self.workers[0].ctx.distance(q, &qb) < 1e-4);
            if !reached {
                self.record(t, Event::PathProjectionFailure);
                self.scratch = path;
                continue;
            }
            let n = path.len();
            path.truncate(n - 1);
            path.push(&qb);
            let w = &mut self.workers[0];
            if !valid_prefix(w.ctx, &mut w.recorder, self.graph, t, t, &mut path) {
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
        let mut workers = self.workers.into_iter();
        let mut recorder = workers.next().expect("one worker").recorder;
        for w in workers {
            recorder.absorb(w.recorder);
        }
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
            transitions: recorder.finish(),
            not_built: Vec::new(),
            solved_by: None,
        }
    }
}
