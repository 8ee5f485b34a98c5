//! [`PlanGraph`]: the constraint graph as the planner walks it.
//!
//! It is an index of [`crate::graph::ConstraintGraph`] with the same ids, built once per
//! problem: for each state and transition only what the search needs (names, weights,
//! waypoint chains, controller names, the objects held in each state) plus relations the
//! runtime graph does not store: the *reverse* of each transition (the release of a grasp,
//! the mirrored sub-edge of a waypoint chain, a loop itself), used to label paths found
//! from the goal side, and the *parent* waypoint transition of each sub-edge. It holds no
//! constraint, so the search can also be run, and tested, on graphs built by hand
//! ([`PlanGraphBuilder`]).
//!
//! It is indexed by id only: names are labels for the plan's segments, and looking a state
//! or transition up by name is the runtime graph's business
//! ([`ConstraintGraph::state_by_name`], a hash lookup), done once when the problem is set up.

use rand::Rng;

use crate::graph::{ConstraintGraph, StateId, TransitionId};

/// A state, as the planner sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanState {
    /// Name.
    pub name: String,
    /// Whether it is a waypoint state.
    pub is_waypoint: bool,
    /// Number of constraints defining it (used to pick the most specific state of a
    /// configuration).
    pub constraint_count: usize,
    /// The objects some gripper holds in it (indices of the graph's objects, ascending).
    pub held_objects: Vec<usize>,
    /// Transitions leaving it.
    pub outgoing: Vec<TransitionId>,
}

/// A transition, as the planner sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanTransition {
    /// Name.
    pub name: String,
    /// Source state.
    pub from: StateId,
    /// Target state.
    pub to: StateId,
    /// Selection weight: `> 0` may be chosen to extend the roadmap; `0` only connects; `< 0`
    /// (sub-edges) never chosen on its own.
    pub weight: i32,
    /// The state whose constraints hold along it.
    pub containing_state: StateId,
    /// Sub-edges, for a waypoint transition.
    pub waypoints: Vec<TransitionId>,
    /// Controller name (`None` for waypoint transitions).
    pub controller: Option<String>,
    /// The transition that undoes it (computed by [`PlanGraphBuilder::build`]).
    pub reverse: Option<TransitionId>,
    /// For a sub-edge, its waypoint transition.
    pub parent: Option<TransitionId>,
    /// For a level-set sub-edge (crossed foliation), the states whose configurations may
    /// give the leaf it reaches: those whose constraints include every condition constraint
    /// of its foliation. Empty for any other transition.
    pub leaf_sources: Vec<StateId>,
}

impl PlanTransition {
    /// Whether it is a step of a state sequence: a top-level transition the search may
    /// draw (weight `> 0`) that changes state.
    fn is_state_step(&self) -> bool {
        self.weight > 0 && self.parent.is_none() && self.from != self.to
    }
}

/// Most groups of states [`PlanGraph::shortest_state_sequence`] requires a visit to (its
/// search grows with 2 to this power).
const MAX_STATE_GROUPS: usize = 10;

/// The graph the planner searches.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanGraph {
    states: Vec<PlanState>,
    transitions: Vec<PlanTransition>,
}

/// Builds a [`PlanGraph`] by hand (tests, mock problems) or from a runtime graph.
#[derive(Clone, Debug, Default)]
pub struct PlanGraphBuilder {
    states: Vec<PlanState>,
    transitions: Vec<PlanTransition>,
}

impl PlanGraphBuilder {
    /// An empty builder.
    pub fn new() -> Self {
        PlanGraphBuilder::default()
    }

    /// Adds a state.
    pub fn add_state(
        &mut self,
        name: impl Into<String>,
        is_waypoint: bool,
        constraint_count: usize,
    ) -> StateId {
        self.states.push(PlanState {
            name: name.into(),
            is_waypoint,
            constraint_count,
            held_objects: Vec::new(),
            outgoing: Vec::new(),
        });
        StateId::new(self.states.len() - 1)
    }

    /// Adds a transition; `waypoints` must already have been added.
    #[allow(clippy::too_many_arguments)]
    pub fn add_transition(
        &mut self,
        name: impl Into<String>,
        from: StateId,
        to: StateId,
        weight: i32,
        containing_state: StateId,
        waypoints: Vec<TransitionId>,
        controller: Option<String>,
    ) -> TransitionId {
        self.transitions.push(PlanTransition {
            name: name.into(),
            from,
            to,
            weight,
            containing_state,
            waypoints,
            controller,
            reverse: None,
            parent: None,
            leaf_sources: Vec::new(),
        });
        TransitionId::new(self.transitions.len() - 1)
    }

    /// Sets the objects held in `state` (none unless set).
    pub fn set_held_objects(&mut self, state: StateId, mut objects: Vec<usize>) {
        objects.sort_unstable();
        objects.dedup();
        self.states[state.index()].held_objects = objects;
    }

    /// Makes `transition` a level-set sub-edge whose target leaf is taken from a
    /// configuration of one of `states` ([`PlanTransition::leaf_sources`]).
    pub fn set_leaf_sources(&mut self, transition: TransitionId, states: Vec<StateId>) {
        self.transitions[transition.index()].leaf_sources = states;
    }

    /// Finishes the graph: outgoing lists, parents of sub-edges and reverses.
    pub fn build(mut self) -> PlanGraph {
        for s in &mut self.states {
            s.outgoing.clear();
        }
        for i in 0..self.transitions.len() {
            let from = self.transitions[i].from.index();
            self.states[from].outgoing.push(TransitionId::new(i));
            for w in self.transitions[i].waypoints.clone() {
                self.transitions[w.index()].parent = Some(TransitionId::new(i));
            }
        }
        let top_reverse: Vec<Option<TransitionId>> = (0..self.transitions.len())
            .map(|i| self.top_level_reverse(i))
            .collect();
        for (i, r) in top_reverse.iter().enumerate() {
            if self.transitions[i].parent.is_none() {
                self.transitions[i].reverse = *r;
            }
        }
        for i in 0..self.transitions.len() {
            let Some(p) = self.transitions[i].parent else {
                continue;
            };
            let parent = &self.transitions[p.index()];
            let Some(rp) = parent.reverse else { continue };
            let k = parent
                .waypoints
                .iter()
                .position(|w| w.index() == i)
                .expect("parent lists its sub-edge");
            let rev_chain = &self.transitions[rp.index()].waypoints;
            if rev_chain.len() == parent.waypoints.len() {
                let r = rev_chain[rev_chain.len() - 1 - k];
                let (t, rt) = (&self.transitions[i], &self.transitions[r.index()]);
                if rt.from == t.to && rt.to == t.from {
                    self.transitions[i].reverse = Some(r);
                }
            }
        }
        PlanGraph {
            states: self.states,
            transitions: self.transitions,
        }
    }

    fn top_level_reverse(&self, i: usize) -> Option<TransitionId> {
        let t = &self.transitions[i];
        if t.parent.is_some() {
            return None;
        }
        if t.from == t.to && t.waypoints.is_empty() {
            return Some(TransitionId::new(i));
        }
        let is_ls = t.name.ends_with("_ls");
        self.transitions
            .iter()
            .position(|r| {
                r.parent.is_none()
                    && r.from == t.to
                    && r.to == t.from
                    && r.waypoints.len() == t.waypoints.len()
                    && r.name.ends_with("_ls") == is_ls
            })
            .map(TransitionId::new)
    }
}

impl PlanGraph {
    /// The planner's view of a runtime constraint graph (same ids).
    pub fn from_constraint_graph(graph: &ConstraintGraph) -> PlanGraph {
        let mut b = PlanGraphBuilder::new();
        let mut objects: Vec<&str> = Vec::new();
        for (_, s) in graph.states() {
            let id = b.add_state(s.name.clone(), s.is_waypoint, s.constraints.len());
            let held = (s.grasps.iter().flatten())
                .map(|&h| {
                    let object = graph.handle_object(h);
                    objects
                        .iter()
                        .position(|&o| o == object)
                        .unwrap_or_else(|| {
                            objects.push(object);
                            objects.len() - 1
                        })
                })
                .collect();
            b.set_held_objects(id, held);
        }
        for (_, t) in graph.transitions() {
            let _ = b.add_transition(
                t.name.clone(),
                t.from,
                t.to,
                t.weight,
                t.containing_state,
                t.waypoints.clone(),
                t.controller.map(|c| graph.controller(c).name.clone()),
            );
        }
        for (id, t) in graph.transitions() {
            let Some((condition, _)) = &t.level_set else {
                continue;
            };
            let sources = graph
                .states()
                .filter(|(_, s)| {
                    !s.is_waypoint && condition.iter().all(|c| s.constraints.contains(c))
                })
                .map(|(s, _)| s)
                .collect();
            b.set_leaf_sources(id, sources);
        }
        b.build()
    }

    /// Number of states.
    pub fn state_count(&self) -> usize {
        self.states.len()
    }

    /// Number of transitions.
    pub fn transition_count(&self) -> usize {
        self.transitions.len()
    }

    /// A state.
    pub fn state(&self, id: StateId) -> &PlanState {
        &self.states[id.index()]
    }

    /// A transition.
    pub fn transition(&self, id: TransitionId) -> &PlanTransition {
        &self.transitions[id.index()]
    }

    /// The transitions a path through `id` is made of — its sub-edges for a waypoint
    /// transition, else itself — and the waypoint transition they belong to.
    pub fn pieces_of(&self, id: TransitionId) -> (Vec<TransitionId>, Option<TransitionId>) {
        let waypoints = &self.transition(id).waypoints;
        if waypoints.is_empty() {
            (vec![id], None)
        } else {
            (waypoints.clone(), Some(id))
        }
    }

    /// All states with their ids.
    pub fn states(&self) -> impl Iterator<Item = (StateId, &PlanState)> {
        self.states
            .iter()
            .enumerate()
            .map(|(i, s)| (StateId::new(i), s))
    }

    /// All transitions with their ids.
    pub fn transitions(&self) -> impl Iterator<Item = (TransitionId, &PlanTransition)> {
        self.transitions
            .iter()
            .enumerate()
            .map(|(i, t)| (TransitionId::new(i), t))
    }

    /// A transition out of `state` drawn as M-RRT picks the one to extend by (HPP's
    /// semantics): with probability its weight over the sum of the nonnegative weights of
    /// the state's outgoing transitions. Weight 0 (and the sub-transitions' -1) is never
    /// drawn; `None` when every weight is 0. Draws one number from `rng`.
    pub fn draw_transition(&self, state: StateId, rng: &mut impl Rng) -> Option<TransitionId> {
        self.draw_by_weight(state, |_| true, rng)
    }

    /// One of the transitions out of `state` that `keep` keeps, with probability its
    /// weight (negative counts as 0) over the sum of theirs; `None` when that sum is 0.
    /// Draws one number from `rng` when it is not.
    fn draw_by_weight(
        &self,
        state: StateId,
        keep: impl Fn(&PlanTransition) -> bool,
        rng: &mut impl Rng,
    ) -> Option<TransitionId> {
        let weight = |t: TransitionId| {
            let tr = self.transition(t);
            if keep(tr) {
                i64::from(tr.weight.max(0))
            } else {
                0
            }
        };
        let out = &self.state(state).outgoing;
        let total: i64 = out.iter().map(|&t| weight(t)).sum();
        if total <= 0 {
            return None;
        }
        let mut r = rng.random_range(0..total);
        for &t in out {
            let w = weight(t);
            if r < w {
                return Some(t);
            }
            r -= w;
        }
        None
    }

    /// For each state, the fewest top-level transitions (weight `> 0`, loops aside) that
    /// lead from it to `target` (`toward = true`) or from `target` to it (`toward =
    /// false`); `None` where there is no such sequence. A waypoint transition counts once.
    pub fn state_distances(&self, target: StateId, toward: bool) -> Vec<Option<u32>> {
        let mut dist = vec![None; self.states.len()];
        dist[target.index()] = Some(0);
        let mut queue = std::collections::VecDeque::from([target]);
        while let Some(s) = queue.pop_front() {
            let d = dist[s.index()].unwrap_or(0) + 1;
            for t in self.transitions.iter().filter(|t| t.is_state_step()) {
                let (here, next) = if toward {
                    (t.to, t.from)
                } else {
                    (t.from, t.to)
                };
                if here == s && dist[next.index()].is_none() {
                    dist[next.index()] = Some(d);
                    queue.push_back(next);
                }
            }
        }
        dist
    }

    /// A shortest sequence of states from `from` to `to` through top-level transitions of
    /// weight `> 0` (both ends included; a waypoint transition counts once; ties: the first
    /// transition in graph order) that passes through a state of each group of
    /// `must_visit` (its first ten groups), or `None` when there is none.
    pub fn shortest_state_sequence(
        &self,
        from: StateId,
        to: StateId,
        must_visit: &[Vec<StateId>],
    ) -> Option<Vec<StateId>> {
        let groups = &must_visit[..must_visit.len().min(MAX_STATE_GROUPS)];
        let masks = 1usize << groups.len();
        let bits: Vec<usize> = (0..self.states.len())
            .map(|s| {
                (groups.iter().enumerate())
                    .filter(|(_, g)| g.iter().any(|x| x.index() == s))
                    .fold(0, |m, (k, _)| m | (1 << k))
            })
            .collect();
        // Breadth first over (state, groups visited so far).
        let node = |s: usize, m: usize| s * masks + m;
        let mut previous: Vec<Option<usize>> = vec![None; self.states.len() * masks];
        let mut seen = vec![false; self.states.len() * masks];
        let start = node(from.index(), bits[from.index()]);
        seen[start] = true;
        let mut queue = std::collections::VecDeque::from([start]);
        while let Some(x) = queue.pop_front() {
            let (s, m) = (x / masks, x % masks);
            if s == to.index() && m == masks - 1 {
                let mut sequence = vec![StateId::new(s)];
                let mut at = x;
                while let Some(p) = previous[at] {
                    sequence.push(StateId::new(p / masks));
                    at = p;
                }
                sequence.reverse();
                return Some(sequence);
            }
            for &t in &self.states[s].outgoing {
                let t = &self.transitions[t.index()];
                if !t.is_state_step() {
                    continue;
                }
                let y = node(t.to.index(), m | bits[t.to.index()]);
                if !seen[y] {
                    seen[y] = true;
                    previous[y] = Some(x);
                    queue.push_back(y);
                }
            }
        }
        None
    }

    /// A transition out of `state` that leads one step closer by `distances` (see
    /// [`PlanGraph::state_distances`]), drawn with probability proportional to its weight
    /// among those; `None` when none does (the state is the target, or unconnected). Draws
    /// one number from `rng` when there is a choice.
    pub fn draw_closer_transition(
        &self,
        state: StateId,
        distances: &[Option<u32>],
        rng: &mut impl Rng,
    ) -> Option<TransitionId> {
        let here = distances[state.index()]?;
        let closer = |t: &PlanTransition| {
            t.is_state_step() && distances[t.to.index()].is_some_and(|d| d < here)
        };
        self.draw_by_weight(state, closer, rng)
    }

    /// The state-sequence steps from `from` to `to` (top-level transitions the search may
    /// draw, waypoint ones included), in graph order.
    pub fn state_steps(
        &self,
        from: StateId,
        to: StateId,
    ) -> impl Iterator<Item = TransitionId> + '_ {
        self.outgoing_where(from, move |tr| tr.to == to && tr.is_state_step())
    }

    /// How many objects held in `from` are held by no gripper in `to` (put down).
    pub fn objects_released(&self, from: StateId, to: StateId) -> usize {
        let after = &self.state(to).held_objects;
        (self.state(from).held_objects.iter())
            .filter(|o| !after.contains(o))
            .count()
    }

    /// Whether the state steps `steps`, one after the other, leave an object down that some
    /// gripper held on the way (in the first step's source state included): where a
    /// projection put it, which no other configuration's placement of it can match.
    pub fn leaves_an_object_down(&self, steps: &[TransitionId]) -> bool {
        let Some(&last) = steps.last() else {
            return false;
        };
        let end = &self.state(self.transition(last).to).held_objects;
        let first = steps.first().map(|&w| self.transition(w).from);
        (first.into_iter())
            .chain(steps.iter().map(|&w| self.transition(w).to))
            .any(|s| self.state(s).held_objects.iter().any(|o| !end.contains(o)))
    }

    /// The state-sequence steps out of `from` (see [`PlanGraph::state_steps`]), in graph
    /// order.
    pub fn steps_out_of(&self, from: StateId) -> impl Iterator<Item = TransitionId> + '_ {
        self.outgoing_where(from, PlanTransition::is_state_step)
    }

    /// The transitions that go directly from `from` to `to` without waypoints and may
    /// connect two configurations (weight `>= 0`), in graph order.
    pub fn connecting_transitions(
        &self,
        from: StateId,
        to: StateId,
    ) -> impl Iterator<Item = TransitionId> + '_ {
        self.outgoing_where(from, move |tr| {
            tr.to == to && tr.weight >= 0 && tr.waypoints.is_empty()
        })
    }

    /// The transitions out of `from` that satisfy `keep`, in graph order.
    fn outgoing_where(
        &self,
        from: StateId,
        keep: impl Fn(&PlanTransition) -> bool + 'static,
    ) -> impl Iterator<Item = TransitionId> + '_ {
        self.states[from.index()]
            .outgoing
            .iter()
            .copied()
            .filter(move |&t| keep(&self.transitions[t.index()]))
    }
}
