//! A mock manipulation world for the planner's tests (MTC-style mockup): a point robot
//! `r = (q0, q1)` and a point object `o = (q2, q3)` in the plane (m), walls as axis-aligned
//! rectangles, and an HPP-shaped graph: `free`, a waypoint state `pregrasp` (robot 0.1 m
//! before the object along -x), `intersec` (robot on the object, object still fixed) and `held` (robot on the object); a waypoint grasp
//! transition `g > o | f` (`_01`, `_12`, `_23`), its reverse `g < o | 0` (`_32`, `_21`,
//! `_10`), and the
//! loops `Loop | f` (object fixed) and `Loop | 0`. Constraints are linear, so projections
//! are exact and residuals are Euclidean distances (m).

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::graph::{StateId, TransitionId};

use super::{
    CollisionPair, ConfigurationSpace, LeafProjector, PlanGraph, PlanGraphBuilder, Polyline,
    SegmentValidator, SegmentValidity,
};

/// Offset of the robot from the object at pregrasp (m).
pub(crate) const PREGRASP_OFFSET: [f64; 2] = [-0.1, 0.0];
/// Step of path projection and of collision sampling (m).
const STEP: f64 = 0.02;
const CHECK_STEP: f64 = 0.002;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Relation {
    None,
    Pregrasp,
    Held,
}

/// The mock world.
pub(crate) struct MockWorld {
    pub(crate) walls: Vec<[f64; 4]>,
    state_relation: Vec<Relation>,
    transition_fixes_object: Vec<bool>,
    transition_containing: Vec<StateId>,
    transition_to: Vec<StateId>,
    velocity: [f64; 4],
    pub(crate) segment_checks: usize,
}

/// Ids of the mock graph.
pub(crate) struct MockGraph {
    pub(crate) graph: PlanGraph,
    pub(crate) free: StateId,
    pub(crate) held: StateId,
}

/// Builds the mock graph.
pub(crate) fn mock_graph() -> MockGraph {
    let mut b = PlanGraphBuilder::new();
    let free = b.add_state("free", false, 1);
    let pre = b.add_state("g > o | f_pregrasp", true, 2);
    let held = b.add_state("g grasps o", false, 1);
    b.set_held_objects(held, vec![0]);
    let c = |n: &str| Some(n.to_owned());
    let _loop_f = b.add_transition("Loop | f", free, free, 0, free, vec![], c("Loop | f"));
    let _loop_h = b.add_transition("Loop | 0", held, held, 0, held, vec![], c("Loop | 0"));
    let int = b.add_state("g > o | f_intersec", true, 2);
    b.set_held_objects(int, vec![0]);
    let g01 = b.add_transition(
        "g > o | f_01",
        free,
        pre,
        -1,
        free,
        vec![],
        c("g > o | f_01"),
    );
    let g12 = b.add_transition(
        "g > o | f_12",
        pre,
        int,
        -1,
        free,
        vec![],
        c("g > o | f_12"),
    );
    let g23 = b.add_transition(
        "g > o | f_23",
        int,
        held,
        -1,
        held,
        vec![],
        c("g > o | f_23"),
    );
    let _g = b.add_transition("g > o | f", free, held, 1, free, vec![g01, g12, g23], None);
    let r32 = b.add_transition(
        "g < o | 0_32",
        held,
        int,
        -1,
        held,
        vec![],
        c("g < o | 0_32"),
    );
    let r21 = b.add_transition(
        "g < o | 0_21",
        int,
        pre,
        -1,
        free,
        vec![],
        c("g < o | 0_21"),
    );
    let r10 = b.add_transition(
        "g < o | 0_10",
        pre,
        free,
        -1,
        free,
        vec![],
        c("g < o | 0_10"),
    );
    let _r = b.add_transition("g < o | 0", held, free, 1, free, vec![r32, r21, r10], None);
    MockGraph {
        graph: b.build(),
        free,
        held,
    }
}

fn held_state(graph: &PlanGraph) -> StateId {
    state_named(graph, "g grasps o")
}

/// The state of that name in a hand-built graph (a scan: [`PlanGraph`] is indexed by id).
pub(crate) fn state_named(graph: &PlanGraph, name: &str) -> StateId {
    graph
        .states()
        .find(|(_, s)| s.name == name)
        .map(|(id, _)| id)
        .unwrap_or_else(|| panic!("no state `{name}` in the mock graph"))
}

/// The transition of that name in a hand-built graph (a scan).
pub(crate) fn transition_named(graph: &PlanGraph, name: &str) -> TransitionId {
    graph
        .transitions()
        .find(|(_, t)| t.name == name)
        .map(|(id, _)| id)
        .unwrap_or_else(|| panic!("no transition `{name}` in the mock graph"))
}

impl MockWorld {
    pub(crate) fn new(graph: &PlanGraph, walls: Vec<[f64; 4]>) -> Self {
        let state_relation = graph
            .states()
            .map(|(_, s)| match s.name.as_str() {
                "g grasps o" => Relation::Held,
                n if n.ends_with("_intersec") => Relation::Held,
                n if n.ends_with("_pregrasp") => Relation::Pregrasp,
                _ => Relation::None,
            })
            .collect();
        let transition_fixes_object = graph
            .transitions()
            .map(|(_, t)| t.containing_state != held_state(graph))
            .collect();
        MockWorld {
            walls,
            state_relation,
            transition_fixes_object,
            transition_containing: graph
                .transitions()
                .map(|(_, t)| t.containing_state)
                .collect(),
            transition_to: graph.transitions().map(|(_, t)| t.to).collect(),
            velocity: [1.0; 4],
            segment_checks: 0,
        }
    }

    fn project(relation: Relation, fixed_object: Option<[f64; 2]>, q: &mut [f64]) {
        let off = match relation {
            Relation::None => None,
            Relation::Pregrasp => Some(PREGRASP_OFFSET),
            Relation::Held => Some([0.0, 0.0]),
        };
        if let Some(o) = fixed_object {
            q[2] = o[0];
            q[3] = o[1];
        }
        if let Some(off) = off {
            for k in 0..2 {
                if fixed_object.is_some() {
                    q[k] = q[2 + k] + off[k];
                } else {
                    let m = 0.5 * (q[k] + q[2 + k]);
                    q[k] = m + 0.5 * off[k];
                    q[2 + k] = m - 0.5 * off[k];
                }
            }
        }
    }

    fn relation_residual(relation: Relation, q: &[f64]) -> f64 {
        let off = match relation {
            Relation::None => return 0.0,
            Relation::Pregrasp => PREGRASP_OFFSET,
            Relation::Held => [0.0, 0.0],
        };
        (q[0] - q[2] - off[0]).hypot(q[1] - q[3] - off[1])
    }

    fn colliding(&self, q: &[f64]) -> Option<CollisionPair> {
        for (i, w) in self.walls.iter().enumerate() {
            for (name, p) in [
                ("robot/point", [q[0], q[1]]),
                ("object/point", [q[2], q[3]]),
            ] {
                if p[0] > w[0] && p[0] < w[1] && p[1] > w[2] && p[1] < w[3] {
                    return Some(CollisionPair::new(name, format!("env/wall{i}")));
                }
            }
        }
        None
    }

    fn fixed(&self, transition: TransitionId, q_from: &[f64]) -> Option<[f64; 2]> {
        self.transition_fixes_object[transition.index()].then(|| [q_from[2], q_from[3]])
    }
}

impl ConfigurationSpace for MockWorld {
    fn nq(&self) -> usize {
        4
    }
    fn nv(&self) -> usize {
        4
    }
    fn random_configuration(&self, rng: &mut ChaCha8Rng, out: &mut [f64]) {
        for c in out.iter_mut() {
            *c = rng.random_range(-1.0..1.0);
        }
    }
    fn distance(&self, q0: &[f64], q1: &[f64]) -> f64 {
        q0.iter()
            .zip(q1)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    }
    fn interpolate(&self, q0: &[f64], q1: &[f64], t: f64, out: &mut [f64]) {
        for k in 0..q0.len() {
            out[k] = q0[k] + t * (q1[k] - q0[k]);
        }
    }
    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        for k in 0..q0.len() {
            out[k] = q1[k] - q0[k];
        }
    }
    fn velocity_limits(&self) -> &[f64] {
        &self.velocity
    }
}

impl LeafProjector for MockWorld {
    fn project_target(&mut self, transition: TransitionId, q_from: &[f64], q: &mut [f64]) -> bool {
        let to = self.transition_to[transition.index()];
        let fixed = self.fixed(transition, q_from);
        Self::project(self.state_relation[to.index()], fixed, q);
        true
    }

    fn project_state(&mut self, state: StateId, locked: &[usize], q: &mut [f64]) -> bool {
        let fixed = (locked.contains(&2) && locked.contains(&3)).then(|| [q[2], q[3]]);
        Self::project(self.state_relation[state.index()], fixed, q);
        true
    }

    fn satisfies_state(&mut self, state: StateId, q: &[f64]) -> bool {
        Self::relation_residual(self.state_relation[state.index()], q) < 1e-9
    }

    fn on_leaf(&mut self, transition: TransitionId, q_from: &[f64], q: &[f64]) -> bool {
        self.leaf_residual(transition, q_from, q) < 1e-9
    }

    fn project_path(
        &mut self,
        transition: TransitionId,
        q_from: &[f64],
        q0: &[f64],
        q1: &[f64],
        out: &mut Polyline,
    ) -> bool {
        out.clear();
        let containing =
            self.state_relation[self.transition_containing[transition.index()].index()];
        let fixed = self.fixed(transition, q_from);
        let n = (self.distance(q0, q1) / STEP).ceil().max(1.0) as usize;
        let mut q = vec![0.0; 4];
        out.push(q0);
        for i in 1..=n {
            self.interpolate(q0, q1, i as f64 / n as f64, &mut q);
            Self::project(containing, fixed, &mut q);
            out.push(&q);
        }
        true
    }

    fn leaf_residual(&mut self, transition: TransitionId, q_from: &[f64], q: &[f64]) -> f64 {
        let containing =
            self.state_relation[self.transition_containing[transition.index()].index()];
        let mut r = Self::relation_residual(containing, q);
        if let Some(o) = self.fixed(transition, q_from) {
            r = r.max((q[2] - o[0]).hypot(q[3] - o[1]));
        }
        r
    }
}

impl SegmentValidator for MockWorld {
    fn validate_segment(&mut self, _: TransitionId, q0: &[f64], q1: &[f64]) -> SegmentValidity {
        self.segment_checks += 1;
        let n = (self.distance(q0, q1) / CHECK_STEP).ceil().max(1.0) as usize;
        let mut q = [0.0; 4];
        for i in 0..=n {
            let t = i as f64 / n as f64;
            self.interpolate(q0, q1, t, &mut q);
            if let Some(pair) = self.colliding(&q) {
                return SegmentValidity::Invalid {
                    valid_until: ((i as f64 - 1.0) / n as f64).max(0.0),
                    pair: Some(pair),
                };
            }
        }
        SegmentValidity::Valid
    }

    fn validate_configuration(
        &mut self,
        _: StateId,
        q: &[f64],
    ) -> Result<(), Option<CollisionPair>> {
        match self.colliding(q) {
            Some(p) => Err(Some(p)),
            None => Ok(()),
        }
    }
}
