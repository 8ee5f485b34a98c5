//! [`describe`]: a compiled graph as a [`GraphDescription`].

use serde::{Deserialize, Serialize};

use crate::factory::{Graph, PoolRange, StateKind, TransitionId};

/// Format tag of the descriptions this crate writes.
pub const FORMAT: &str = "agimus-graph/1";

/// Counts of a graph (as in HPP's export).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct GraphCounts {
    /// All states.
    pub states: usize,
    /// Grasp states (not waypoints).
    #[serde(default)]
    pub grasp_states: usize,
    /// Waypoint states.
    #[serde(default)]
    pub waypoint_states: usize,
    /// All transitions, sub-transitions included.
    pub transitions: usize,
    /// Transitions with waypoints.
    #[serde(default)]
    pub waypoint_transitions: usize,
    /// Loop transitions.
    #[serde(default)]
    pub loop_transitions: usize,
}

/// A state.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StateDescription {
    /// Name (`"free"`, `"ur5/gripper grasps box/handle"`, `"... | f_pregrasp"`).
    pub name: String,
    /// Names of its numerical constraints, sorted.
    pub numerical_constraints: Vec<String>,
}

/// The level-set constraints of a level-set sub-transition.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct LevelSetDescription {
    /// Condition constraints, sorted.
    pub condition: Vec<String>,
    /// Parameter constraints, sorted.
    pub parameter: Vec<String>,
}

/// A transition.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TransitionDescription {
    /// Name.
    pub name: String,
    /// Start state.
    pub from: String,
    /// End state.
    pub to: String,
    /// Weight (-1: a sub-transition, never chosen alone; 0: a loop).
    pub weight: i64,
    /// Whether it goes through waypoint states.
    pub is_waypoint_edge: bool,
    /// Number of waypoint states.
    pub n_waypoints: usize,
    /// The state whose constraints hold along it.
    pub containing_state: String,
    /// HPP's `short` flag.
    pub short: bool,
    /// Its own path constraints (the containing state's apply on top), sorted.
    pub path_constraints: Vec<String>,
    /// Its sub-transitions in order, for a waypoint transition.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub waypoint_sub_transitions: Vec<String>,
    /// Level-set constraints, for a level-set sub-transition (HPP's export does not carry
    /// them; they are compared only when both sides have them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level_set: Option<LevelSetDescription>,
}

/// A graph, canonically ordered.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GraphDescription {
    /// [`FORMAT`] for this crate's documents; absent in HPP's export.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    /// Task name (HPP's export: its `case`).
    #[serde(default, alias = "case", skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Counts.
    pub counts: GraphCounts,
    /// States, sorted by name.
    pub states: Vec<StateDescription>,
    /// Transitions, sorted by name.
    pub transitions: Vec<TransitionDescription>,
}

impl GraphDescription {
    /// Sorts states, transitions and constraint lists.
    pub(super) fn canonicalise(&mut self) {
        self.states.sort_by(|a, b| a.name.cmp(&b.name));
        for s in &mut self.states {
            s.numerical_constraints.sort();
        }
        self.transitions.sort_by(|a, b| a.name.cmp(&b.name));
        for t in &mut self.transitions {
            t.path_constraints.sort();
            if let Some(ls) = &mut t.level_set {
                ls.condition.sort();
                ls.parameter.sort();
            }
        }
    }

    /// The document as pretty JSON (two-space indent, a newline at the end).
    pub fn to_json(&self) -> String {
        // A description holds only strings, numbers and booleans: serialising cannot fail.
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }
}

/// The description of `graph`, named `name`.
pub fn describe(name: &str, graph: &Graph) -> GraphDescription {
    let names = |range: PoolRange| -> Vec<String> {
        graph
            .constraint_list(range)
            .iter()
            .map(|&c| graph.constraints.name(c).to_owned())
            .collect()
    };
    let states: Vec<StateDescription> = graph
        .states
        .iter()
        .map(|s| StateDescription {
            name: graph.names.get(s.name).to_owned(),
            numerical_constraints: names(s.constraints),
        })
        .collect();
    let mut transitions = Vec::with_capacity(graph.transitions.len());
    let mut waypoint_transitions = 0;
    let mut loop_transitions = 0;
    for i in 0..graph.transitions.len() {
        let id = TransitionId(i as u32);
        let t = graph.transition(id);
        let subs: Vec<String> = graph
            .sub_transitions(id)
            .iter()
            .map(|&s| graph.transition_name(s).to_owned())
            .collect();
        if !subs.is_empty() {
            waypoint_transitions += 1;
        }
        if t.from == t.to && t.weight == 0 {
            loop_transitions += 1;
        }
        transitions.push(TransitionDescription {
            name: graph.transition_name(id).to_owned(),
            from: graph.state_name(t.from).to_owned(),
            to: graph.state_name(t.to).to_owned(),
            weight: i64::from(t.weight),
            is_waypoint_edge: !subs.is_empty(),
            n_waypoints: subs.len().saturating_sub(1),
            containing_state: graph.state_name(t.containing).to_owned(),
            short: t.short,
            path_constraints: names(t.path_constraints),
            waypoint_sub_transitions: subs,
            level_set: t.level_set.map(|(c, p)| LevelSetDescription {
                condition: names(c),
                parameter: names(p),
            }),
        });
    }
    let waypoint_states = graph
        .states
        .iter()
        .filter(|s| matches!(s.kind, StateKind::Waypoint { .. }))
        .count();
    let mut d = GraphDescription {
        format: Some(FORMAT.to_owned()),
        name: Some(name.to_owned()),
        counts: GraphCounts {
            states: states.len(),
            grasp_states: states.len() - waypoint_states,
            waypoint_states,
            transitions: transitions.len(),
            waypoint_transitions,
            loop_transitions,
        },
        states,
        transitions,
    };
    d.canonicalise();
    d
}
