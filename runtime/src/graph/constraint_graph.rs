//! [`ConstraintGraph`]: states, transitions and controllers of an artifact, by typed id.

use std::collections::HashMap;

use super::{ConstraintId, ControllerId, GraphError, GripperId, HandleId, StateId, TransitionId};
use crate::artifact::{Artifact, ControllerDef, TransitionKind, WaypointKind};

/// A state, with its constraints resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Name.
    pub name: String,
    /// Constraints defining it.
    pub constraints: Vec<ConstraintId>,
    /// Whether it is a waypoint state.
    pub is_waypoint: bool,
    /// For a waypoint state, which waypoint of its transition.
    pub waypoint: Option<WaypointKind>,
    /// For each gripper (by [`GripperId`] index), the handle whose grasp holds.
    pub grasps: Vec<Option<HandleId>>,
    /// Transitions leaving it, in artifact order.
    pub outgoing: Vec<TransitionId>,
}

/// A transition, with its references resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: TransitionKind,
    /// Source state.
    pub from: StateId,
    /// Target state.
    pub to: StateId,
    /// Selection weight (see [`crate::artifact::TransitionDef::weight`]).
    pub weight: i32,
    /// Containing state.
    pub containing_state: StateId,
    /// Short flag.
    pub short: bool,
    /// Sub-transitions of a waypoint transition, in order.
    pub waypoints: Vec<TransitionId>,
    /// Constraints of the transition itself.
    pub path_constraints: Vec<ConstraintId>,
    /// Level-set foliation `(condition, parameter)`, for level-set sub-transitions.
    pub level_set: Option<(Vec<ConstraintId>, Vec<ConstraintId>)>,
    /// Its controller (`None` for waypoint transitions).
    pub controller: Option<ControllerId>,
    /// The grasp it adds or removes (grasp and release transitions and their steps).
    pub grasp: Option<(GripperId, HandleId)>,
}

/// The constraint graph of an artifact, indexed for the planner and the supervisor.
#[derive(Clone, Debug)]
pub struct ConstraintGraph {
    states: Vec<State>,
    transitions: Vec<Transition>,
    controllers: Vec<ControllerDef>,
    constraint_names: Vec<String>,
    state_by_name: HashMap<String, StateId>,
    transition_by_name: HashMap<String, TransitionId>,
    controller_by_name: HashMap<String, ControllerId>,
    constraint_by_name: HashMap<String, ConstraintId>,
    grippers: Vec<String>,
    handles: Vec<String>,
    /// The object of each handle, by [`HandleId`] index.
    handle_objects: Vec<String>,
    gripper_by_name: HashMap<String, GripperId>,
    handle_by_name: HashMap<String, HandleId>,
    state_by_grasps: HashMap<Vec<Option<HandleId>>, StateId>,
}

fn index_names<'a, Id: Copy>(
    what: &'static str,
    names: impl Iterator<Item = &'a String>,
    make: impl Fn(usize) -> Id,
) -> Result<HashMap<String, Id>, GraphError> {
    let mut map = HashMap::new();
    for (i, name) in names.enumerate() {
        if map.insert(name.clone(), make(i)).is_some() {
            return Err(GraphError::DuplicateName {
                what,
                name: name.clone(),
            });
        }
    }
    Ok(map)
}

fn resolve<Id: Copy>(
    map: &HashMap<String, Id>,
    what: &'static str,
    referrer: impl Fn() -> String,
    name: &str,
) -> Result<Id, GraphError> {
    map.get(name)
        .copied()
        .ok_or_else(|| GraphError::UnknownReference {
            referrer: referrer(),
            what,
            name: name.to_owned(),
        })
}

impl ConstraintGraph {
    /// Builds the graph, resolving and checking every name of the artifact.
    pub fn from_artifact(artifact: &Artifact) -> Result<Self, GraphError> {
        let constraint_by_name = index_names(
            "constraint",
            artifact.constraints.iter().map(|c| &c.name),
            ConstraintId::new,
        )?;
        let state_by_name = index_names(
            "state",
            artifact.states.iter().map(|s| &s.name),
            StateId::new,
        )?;
        let transition_by_name = index_names(
            "transition",
            artifact.transitions.iter().map(|t| &t.name),
            TransitionId::new,
        )?;
        let controller_by_name = index_names(
            "controller",
            artifact.controllers.iter().map(|c| &c.name),
            ControllerId::new,
        )?;
        let constraints_of = |names: &[String], referrer: &dyn Fn() -> String| {
            names
                .iter()
                .map(|n| resolve(&constraint_by_name, "constraint", referrer, n))
                .collect::<Result<Vec<_>, _>>()
        };
        let gripper_by_name = index_names(
            "gripper",
            artifact.grippers.iter().map(|g| &g.name),
            GripperId::new,
        )?;
        let handle_by_name = index_names(
            "handle",
            artifact.handles.iter().map(|h| &h.name),
            HandleId::new,
        )?;
        let mut states = Vec::with_capacity(artifact.states.len());
        let mut state_by_grasps = HashMap::new();
        for (i, s) in artifact.states.iter().enumerate() {
            let referrer = || format!("state `{}`", s.name);
            let mut grasps = vec![None; artifact.grippers.len()];
            for (g, h) in s.grasps.iter().enumerate() {
                if let Some(h) = h {
                    let slot = grasps
                        .get_mut(g)
                        .ok_or_else(|| GraphError::UnknownReference {
                            referrer: referrer(),
                            what: "gripper",
                            name: format!("#{g}"),
                        })?;
                    *slot = Some(resolve(&handle_by_name, "handle", referrer, h)?);
                }
            }
            if !s.is_waypoint {
                state_by_grasps
                    .entry(grasps.clone())
                    .or_insert(StateId::new(i));
            }
            states.push(State {
                name: s.name.clone(),
                constraints: constraints_of(&s.constraints, &referrer)?,
                is_waypoint: s.is_waypoint,
                waypoint: s.waypoint.as_ref().map(|w| w.kind),
                grasps,
                outgoing: Vec::new(),
            });
        }
        let mut transitions = Vec::with_capacity(artifact.transitions.len());
        for (i, t) in artifact.transitions.iter().enumerate() {
            let referrer = || format!("transition `{}`", t.name);
            let from = resolve(&state_by_name, "state", referrer, &t.from)?;
            let to = resolve(&state_by_name, "state", referrer, &t.to)?;
            let containing_state = resolve(&state_by_name, "state", referrer, &t.containing_state)?;
            let waypoints = t
                .waypoints
                .iter()
                .map(|n| resolve(&transition_by_name, "transition", referrer, n))
                .collect::<Result<Vec<_>, _>>()?;
            let level_set = match &t.level_set {
                Some(ls) => Some((
                    constraints_of(&ls.condition, &referrer)?,
                    constraints_of(&ls.parameter, &referrer)?,
                )),
                None => None,
            };
            let controller = match &t.controller {
                Some(c) => Some(resolve(&controller_by_name, "controller", referrer, c)?),
                None => None,
            };
            let grasp = match (&t.gripper, &t.handle) {
                (Some(g), Some(h)) => Some((
                    resolve(&gripper_by_name, "gripper", referrer, g)?,
                    resolve(&handle_by_name, "handle", referrer, h)?,
                )),
                _ => None,
            };
            states[from.index()].outgoing.push(TransitionId::new(i));
            transitions.push(Transition {
                name: t.name.clone(),
                kind: t.kind,
                from,
                to,
                weight: t.weight,
                containing_state,
                short: t.short,
                waypoints,
                path_constraints: constraints_of(&t.path_constraints, &referrer)?,
                level_set,
                controller,
                grasp,
            });
        }
        for c in &artifact.controllers {
            let referrer = || format!("controller `{}`", c.name);
            let _transition = resolve(&transition_by_name, "transition", referrer, &c.transition)?;
        }
        Ok(ConstraintGraph {
            states,
            transitions,
            controllers: artifact.controllers.clone(),
            constraint_names: artifact
                .constraints
                .iter()
                .map(|c| c.name.clone())
                .collect(),
            state_by_name,
            transition_by_name,
            controller_by_name,
            constraint_by_name,
            grippers: artifact.grippers.iter().map(|g| g.name.clone()).collect(),
            handles: artifact.handles.iter().map(|h| h.name.clone()).collect(),
            handle_objects: artifact.handles.iter().map(|h| h.object.clone()).collect(),
            gripper_by_name,
            handle_by_name,
            state_by_grasps,
        })
    }

    /// Gripper names, by [`GripperId`] index.
    pub fn grippers(&self) -> &[String] {
        &self.grippers
    }

    /// Handle names, by [`HandleId`] index.
    pub fn handles(&self) -> &[String] {
        &self.handles
    }

    /// The name of the object that handle `h` is on.
    pub fn handle_object(&self, h: HandleId) -> &str {
        &self.handle_objects[h.index()]
    }

    /// The gripper of that name.
    pub fn gripper_by_name(&self, name: &str) -> Option<GripperId> {
        self.gripper_by_name.get(name).copied()
    }

    /// The handle of that name.
    pub fn handle_by_name(&self, name: &str) -> Option<HandleId> {
        self.handle_by_name.get(name).copied()
    }

    /// The state (not a waypoint) whose grasps are `grasps` (one entry per gripper), if
    /// the graph has it: what the estimator recognises from the measured grasps.
    pub fn state_with_grasps(&self, grasps: &[Option<HandleId>]) -> Option<StateId> {
        self.state_by_grasps.get(grasps).copied()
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
    pub fn state(&self, id: StateId) -> &State {
        &self.states[id.index()]
    }

    /// A transition.
    pub fn transition(&self, id: TransitionId) -> &Transition {
        &self.transitions[id.index()]
    }

    /// A controller.
    pub fn controller(&self, id: ControllerId) -> &ControllerDef {
        &self.controllers[id.index()]
    }

    /// The name of a constraint.
    pub fn constraint_name(&self, id: ConstraintId) -> &str {
        &self.constraint_names[id.index()]
    }

    /// All states, in artifact order.
    pub fn states(&self) -> impl Iterator<Item = (StateId, &State)> {
        self.states
            .iter()
            .enumerate()
            .map(|(i, s)| (StateId::new(i), s))
    }

    /// All transitions, in artifact order.
    pub fn transitions(&self) -> impl Iterator<Item = (TransitionId, &Transition)> {
        self.transitions
            .iter()
            .enumerate()
            .map(|(i, t)| (TransitionId::new(i), t))
    }

    /// The state of that name.
    pub fn state_by_name(&self, name: &str) -> Option<StateId> {
        self.state_by_name.get(name).copied()
    }

    /// The transition of that name.
    pub fn transition_by_name(&self, name: &str) -> Option<TransitionId> {
        self.transition_by_name.get(name).copied()
    }

    /// The controller of that name.
    pub fn controller_by_name(&self, name: &str) -> Option<ControllerId> {
        self.controller_by_name.get(name).copied()
    }

    /// The constraint of that name.
    pub fn constraint_by_name(&self, name: &str) -> Option<ConstraintId> {
        self.constraint_by_name.get(name).copied()
    }

    /// The controller executing the transition of that name (what the supervisor calls
    /// for each path segment).
    pub fn controller_of_transition(&self, name: &str) -> Option<&ControllerDef> {
        let t = self.transition_by_name(name)?;
        let c = self.transitions[t.index()].controller?;
        Some(&self.controllers[c.index()])
    }
}
