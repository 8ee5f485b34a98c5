//! [`Graph`]: the constraint graph the factory builds, in compact form.
//!
//! States and transitions are small `Copy` records of ids; their names live in one
//! [`NameArena`], their constraint lists and sub-transition lists in shared pools addressed by
//! [`PoolRange`]. Transition semantics (weights, containing states, short flags, path
//! constraints) are HPP's, see `build_graph` (`build.rs`).

use agimus_runtime::artifact::{StepKind, TransitionKind, WaypointKind};

use super::{
    ConstraintId, ConstraintTable, GraspEnumeration, GripperId, HandleId, NameArena, NameId,
    ObjectId, StateId, TransitionId, NO_HANDLE,
};

/// A range of a pool (`start..start + len`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct PoolRange {
    /// First index.
    pub start: u32,
    /// Number of items.
    pub len: u32,
}

impl PoolRange {
    /// As a `usize` range.
    #[inline]
    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..(self.start + self.len) as usize
    }
}

/// A grasp state's data shared by everything built from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GraspState {
    /// Its state.
    pub state: StateId,
    /// Abbreviated name (`"0-1:1-0"`, `"f"`).
    pub abbr: NameId,
    /// Constraints defining it (grasps, placements of objects not held, balance).
    pub manifold: PoolRange,
    /// Its foliation: grasp complements and placement complements.
    pub foliation: PoolRange,
}

/// What a state is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateKind {
    /// Defined by a grasp vector.
    Grasp,
    /// A waypoint of a grasp transition.
    Waypoint {
        /// The forward waypoint transition it was created for.
        transition: TransitionId,
        /// Which waypoint.
        kind: WaypointKind,
    },
}

/// A state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct State {
    /// Name.
    pub name: NameId,
    /// Index of the kept grasp vector whose grasps hold in this state (for a pregrasp
    /// waypoint, the vector without the new grasp; for intersec/preplace, with it).
    pub grasps: u32,
    /// Its constraints (in [`Graph::constraint_pool`]).
    pub constraints: PoolRange,
    /// Grasp or waypoint state.
    pub kind: StateKind,
}

/// A transition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    /// Name.
    pub name: NameId,
    /// What it does.
    pub kind: TransitionKind,
    /// Source.
    pub from: StateId,
    /// Target.
    pub to: StateId,
    /// Containing state (a grasp state).
    pub containing: StateId,
    /// Weight: 1 grasp/release, 10 level-set, 0 loop, -1 sub-transition.
    pub weight: i8,
    /// Short flag.
    pub short: bool,
    /// The manipulation step it performs (`None` for waypoint transitions, which are
    /// executed through their sub-transitions).
    pub step: Option<StepKind>,
    /// The grasp that changes, for grasp/release transitions and their sub-transitions.
    pub grasp: Option<(GripperId, HandleId)>,
    /// Sub-transitions in order (in [`Graph::transition_pool`]), for waypoint transitions.
    pub waypoints: PoolRange,
    /// Path constraints of the transition itself.
    pub path_constraints: PoolRange,
    /// Level-set foliation `(condition, parameter)` of a level-set sub-transition.
    pub level_set: Option<(PoolRange, PoolRange)>,
}

/// The constraint graph of a task.
#[derive(Clone, Debug)]
pub struct Graph {
    /// Names of states and transitions.
    pub names: NameArena,
    /// The numerical constraints.
    pub constraints: ConstraintTable,
    /// The enumeration the graph was built from.
    pub grasps: GraspEnumeration,
    /// One entry per kept grasp vector, same index.
    pub grasp_states: Vec<GraspState>,
    /// States: grasp states first (enumeration order), then waypoint states.
    pub states: Vec<State>,
    /// Transitions, in creation order.
    pub transitions: Vec<Transition>,
    /// Pool of constraint lists.
    pub constraint_pool: Vec<ConstraintId>,
    /// Pool of sub-transition lists.
    pub transition_pool: Vec<TransitionId>,
    /// Object of each handle.
    pub handle_object: Vec<ObjectId>,
}

impl Graph {
    /// Name of a state.
    pub fn state_name(&self, id: StateId) -> &str {
        self.names.get(self.states[id.index()].name)
    }

    /// Name of a transition.
    pub fn transition_name(&self, id: TransitionId) -> &str {
        self.names.get(self.transitions[id.index()].name)
    }

    /// A state.
    pub fn state(&self, id: StateId) -> &State {
        &self.states[id.index()]
    }

    /// A transition.
    pub fn transition(&self, id: TransitionId) -> &Transition {
        &self.transitions[id.index()]
    }

    /// The constraints of a pool range.
    pub fn constraint_list(&self, range: PoolRange) -> &[ConstraintId] {
        &self.constraint_pool[range.range()]
    }

    /// The sub-transitions of a waypoint transition.
    pub fn sub_transitions(&self, id: TransitionId) -> &[TransitionId] {
        &self.transition_pool[self.transitions[id.index()].waypoints.range()]
    }

    /// The grasp vector holding in a state (per gripper, a handle index or [`NO_HANDLE`]).
    pub fn state_grasps(&self, id: StateId) -> &[u16] {
        self.grasps.vector(self.states[id.index()].grasps as usize)
    }

    /// Number of grasp states.
    pub fn grasp_state_count(&self) -> usize {
        self.grasp_states.len()
    }

    /// Number of waypoint states.
    pub fn waypoint_state_count(&self) -> usize {
        self.states.len() - self.grasp_states.len()
    }

    /// Linear search of a state by name (for tests and diagnostics).
    pub fn find_state(&self, name: &str) -> Option<StateId> {
        (0..self.states.len())
            .map(|i| StateId(i as u32))
            .find(|&s| self.state_name(s) == name)
    }

    /// Linear search of a transition by name (for tests and diagnostics).
    pub fn find_transition(&self, name: &str) -> Option<TransitionId> {
        (0..self.transitions.len())
            .map(|i| TransitionId(i as u32))
            .find(|&t| self.transition_name(t) == name)
    }

    /// Whether gripper `g` holds something in kept vector `v`.
    pub fn holds(&self, v: usize, g: GripperId) -> bool {
        self.grasps.vector(v)[g.index()] != NO_HANDLE
    }
}
