//! Explanations: why a grasp combination is absent from the graph, what goes in and out of
//! a state, which stack of tasks executes a transition. Each is data (for JSON) with a
//! text rendering (`Display`).

use std::fmt;

use agimus_runtime::artifact::{ControllerDef, TransitionKind};
use serde::Serialize;

use crate::emit::{state_name_of, Compiled};
use crate::factory::{enumerate_grasps, FactoryError, RuleSet, TransitionId, Verdict, NO_HANDLE};
use crate::ir::TaskIr;

/// Why a grasp vector is (not) a state.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum AbsenceReason {
    /// It is a state after all.
    Present,
    /// Two grippers hold the same handle.
    HandleHeldTwice {
        /// The handle.
        handle: String,
        /// The grippers holding it.
        grippers: Vec<String>,
    },
    /// A gripper holds a handle outside its `possible_grasps`.
    NotInPossibleGrasps {
        /// Gripper.
        gripper: String,
        /// Handle.
        handle: String,
    },
    /// A rule refused it (the first applicable rule).
    RefusedByRule {
        /// Index of the rule in the task file.
        rule: usize,
        /// The rule's (gripper pattern, handle pattern) pairs.
        grasps: Vec<(String, String)>,
    },
    /// Rules exist and none applies to it.
    NoRuleApplies,
    /// Allowed, but every way of reaching it from `free` one grasp at a time goes through
    /// a vector that is itself absent; `predecessors` lists the vectors with one grasp less
    /// and why each is absent (an empty `Unreachable` = unreachable in turn).
    Unreachable {
        /// The vectors one grasp away, each with its own reason.
        predecessors: Vec<(String, AbsenceReason)>,
    },
}

/// The explanation of one grasp combination.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Absence {
    /// The state name the combination would have.
    pub state: String,
    /// Why it is absent (or [`AbsenceReason::Present`]).
    pub reason: AbsenceReason,
}

fn judged(task: &TaskIr, rules: &RuleSet, vector: &[u16]) -> AbsenceReason {
    match rules.judge(vector) {
        Verdict::NotPossible { gripper, handle } => AbsenceReason::NotInPossibleGrasps {
            gripper: task.grippers[gripper as usize].name.clone(),
            handle: task.handles[handle as usize].name.clone(),
        },
        Verdict::Rule { rule, allow: false } => AbsenceReason::RefusedByRule {
            rule,
            grasps: task
                .rules
                .as_ref()
                .map(|r| r[rule].grasps.clone())
                .unwrap_or_default(),
        },
        Verdict::NoRuleApplies => AbsenceReason::NoRuleApplies,
        _ => AbsenceReason::Present,
    }
}

/// Explains why the grasp vector `vector` (per gripper in task order, a handle index or
/// [`NO_HANDLE`]) is or is not a state of the task's graph.
pub fn explain_absent(task: &TaskIr, vector: &[u16]) -> Result<Absence, FactoryError> {
    let state = state_name_of(task, vector);
    for (i, &h) in vector.iter().enumerate() {
        if h == NO_HANDLE {
            continue;
        }
        let holders: Vec<String> = vector
            .iter()
            .enumerate()
            .filter(|(_, &x)| x == h)
            .map(|(g, _)| task.grippers[g].name.clone())
            .collect();
        if holders.len() > 1 && vector.iter().position(|&x| x == h) == Some(i) {
            return Ok(Absence {
                state,
                reason: AbsenceReason::HandleHeldTwice {
                    handle: task.handles[h as usize].name.clone(),
                    grippers: holders,
                },
            });
        }
    }
    let rules = RuleSet::new(task)?;
    let reason = judged(task, &rules, vector);
    if reason != AbsenceReason::Present {
        return Ok(Absence { state, reason });
    }
    let enumeration = enumerate_grasps(task.grippers.len(), task.handles.len(), &rules)?;
    let kept = |v: &[u16]| (0..enumeration.len()).any(|i| enumeration.vector(i) == v);
    if kept(vector) {
        return Ok(Absence {
            state,
            reason: AbsenceReason::Present,
        });
    }
    let mut predecessors = Vec::new();
    let mut p = vector.to_vec();
    for g in 0..vector.len() {
        if vector[g] == NO_HANDLE {
            continue;
        }
        p[g] = NO_HANDLE;
        let reason = match judged(task, &rules, &p) {
            AbsenceReason::Present => AbsenceReason::Unreachable {
                predecessors: Vec::new(),
            },
            r => r,
        };
        predecessors.push((state_name_of(task, &p), reason));
        p[g] = vector[g];
    }
    Ok(Absence {
        state,
        reason: AbsenceReason::Unreachable { predecessors },
    })
}

/// A name the task does not know, with the closest known ones.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct UnknownName {
    /// `"gripper"`, `"handle"`, `"state"` or `"transition"`.
    pub kind: &'static str,
    /// The name as given.
    pub name: String,
    /// The closest known names, best first (at most three).
    pub suggestions: Vec<String>,
}

impl UnknownName {
    /// `name` of `kind`, unknown among `known`.
    pub fn new<'a>(
        kind: &'static str,
        name: &str,
        known: impl IntoIterator<Item = &'a str>,
    ) -> Self {
        UnknownName {
            kind,
            name: name.to_owned(),
            suggestions: crate::spec::closest_names(name, known),
        }
    }
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "no {} named `{}`", self.kind, self.name)?;
        if !self.suggestions.is_empty() {
            let list: Vec<String> = self.suggestions.iter().map(|c| format!("`{c}`")).collect();
            write!(f, "; did you mean {}?", list.join(", "))?;
        }
        Ok(())
    }
}

impl std::error::Error for UnknownName {}

/// Parses `(gripper, handle)` pairs into a grasp vector; `None` names the unknown name.
pub fn grasp_vector(task: &TaskIr, pairs: &[(&str, &str)]) -> Result<Vec<u16>, UnknownName> {
    let mut v = vec![NO_HANDLE; task.grippers.len()];
    for (g, h) in pairs {
        let gi = task
            .grippers
            .iter()
            .position(|x| x.name == *g)
            .ok_or_else(|| {
                UnknownName::new("gripper", g, task.grippers.iter().map(|x| x.name.as_str()))
            })?;
        if h.is_empty() {
            continue; // holds nothing
        }
        let hi = task
            .handles
            .iter()
            .position(|x| x.name == *h)
            .ok_or_else(|| {
                UnknownName::new("handle", h, task.handles.iter().map(|x| x.name.as_str()))
            })?;
        v[gi] = hi as u16;
    }
    Ok(v)
}

fn write_reason(f: &mut fmt::Formatter<'_>, reason: &AbsenceReason, indent: usize) -> fmt::Result {
    let pad = "  ".repeat(indent);
    match reason {
        AbsenceReason::Present => writeln!(f, "{pad}it is a state of the graph"),
        AbsenceReason::HandleHeldTwice { handle, grippers } => writeln!(
            f,
            "{pad}handle `{handle}` would be held by {} grippers ({}); a handle is held by at most one",
            grippers.len(),
            grippers.join(", ")
        ),
        AbsenceReason::NotInPossibleGrasps { gripper, handle } => writeln!(
            f,
            "{pad}`{handle}` is not in the possible_grasps of `{gripper}`"
        ),
        AbsenceReason::RefusedByRule { rule, grasps } => {
            let pairs: Vec<String> = grasps.iter().map(|(g, h)| format!("{g}: \"{h}\"")).collect();
            writeln!(f, "{pad}refused by rule {rule} {{{}}} (the first rule that applies)", pairs.join(", "))
        }
        AbsenceReason::NoRuleApplies => writeln!(
            f,
            "{pad}no rule applies to it (with rules, a combination no rule matches is refused)"
        ),
        AbsenceReason::Unreachable { predecessors } if predecessors.is_empty() => {
            writeln!(f, "{pad}allowed, but unreachable in turn")
        }
        AbsenceReason::Unreachable { predecessors } => {
            writeln!(f, "{pad}allowed by the rules, but unreachable from `free`: every state one grasp before it is absent:")?;
            for (name, r) in predecessors {
                writeln!(f, "{pad}- `{name}`:")?;
                write_reason(f, r, indent + 2)?;
            }
            Ok(())
        }
    }
}

impl fmt::Display for Absence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "`{}`:", self.state)?;
        write_reason(f, &self.reason, 1)
    }
}

/// The transitions in and out of a state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateReport {
    /// Name.
    pub name: String,
    /// Waypoint state?
    pub is_waypoint: bool,
    /// Its constraints.
    pub constraints: Vec<String>,
    /// Transitions entering it (loops included).
    pub incoming: Vec<String>,
    /// Transitions leaving it.
    pub outgoing: Vec<String>,
    /// The transitions leaving it that the planner picks to extend from it (weight > 0),
    /// with their weight and the probability of each pick (HPP's semantics: weight over
    /// the sum of the weights). Loops (weight 0) only connect; sub-transitions are taken
    /// through their waypoint transition.
    pub choices: Vec<Choice>,
}

/// A transition the planner may pick out of a state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Choice {
    /// Name.
    pub transition: String,
    /// Weight (the task's `transition_weights`, or the factory's default).
    pub weight: i64,
    /// Probability of being picked when extending from the state.
    pub probability: f64,
}

/// Reports a state of a compiled graph; `None` if no state has that name.
pub fn explain_state(compiled: &Compiled, name: &str) -> Option<StateReport> {
    let g = &compiled.graph;
    let id = g.find_state(name)?;
    let s = g.state(id);
    let mut incoming = Vec::new();
    let mut outgoing = Vec::new();
    let mut choices = Vec::new();
    for i in 0..g.transitions.len() {
        let tid = TransitionId(i as u32);
        let t = g.transition(tid);
        if t.to == id {
            incoming.push(g.transition_name(tid).to_owned());
        }
        if t.from == id {
            outgoing.push(g.transition_name(tid).to_owned());
            if t.weight > 0 {
                choices.push(Choice {
                    transition: g.transition_name(tid).to_owned(),
                    weight: i64::from(t.weight),
                    probability: 0.0,
                });
            }
        }
    }
    let total: i64 = choices.iter().map(|c| c.weight).sum();
    for c in &mut choices {
        c.probability = c.weight as f64 / total as f64;
    }
    Some(StateReport {
        name: name.to_owned(),
        is_waypoint: matches!(s.kind, crate::factory::StateKind::Waypoint { .. }),
        constraints: g
            .constraint_list(s.constraints)
            .iter()
            .map(|&c| g.constraints.name(c).to_owned())
            .collect(),
        incoming,
        outgoing,
        choices,
    })
}

impl fmt::Display for StateReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} `{}`",
            if self.is_waypoint {
                "waypoint state"
            } else {
                "state"
            },
            self.name
        )?;
        writeln!(f, "  constraints: {}", self.constraints.join(", "))?;
        writeln!(f, "  in ({}):", self.incoming.len())?;
        for t in &self.incoming {
            writeln!(f, "    {t}")?;
        }
        writeln!(f, "  out ({}):", self.outgoing.len())?;
        for t in &self.outgoing {
            writeln!(f, "    {t}")?;
        }
        writeln!(
            f,
            "  picked to extend from here ({}; the others only connect or are sub-transitions):",
            self.choices.len()
        )?;
        for c in &self.choices {
            writeln!(
                f,
                "    {:5.1} %  weight {:3}  {}",
                100.0 * c.probability,
                c.weight,
                c.transition
            )?;
        }
        Ok(())
    }
}

/// A transition and the stack of tasks executing it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TransitionReport {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: TransitionKind,
    /// Source state.
    pub from: String,
    /// Target state.
    pub to: String,
    /// Containing state.
    pub containing_state: String,
    /// Path constraints.
    pub path_constraints: Vec<String>,
    /// Sub-transitions (for a waypoint transition).
    pub waypoints: Vec<String>,
    /// Its controller.
    pub controller: Option<ControllerDef>,
}

/// Reports a transition of a compiled graph; `None` if no transition has that name.
pub fn explain_transition(compiled: &Compiled, name: &str) -> Option<TransitionReport> {
    let g = &compiled.graph;
    let id = g.find_transition(name)?;
    let t = g.transition(id);
    Some(TransitionReport {
        name: name.to_owned(),
        kind: t.kind,
        from: g.state_name(t.from).to_owned(),
        to: g.state_name(t.to).to_owned(),
        containing_state: g.state_name(t.containing).to_owned(),
        path_constraints: g
            .constraint_list(t.path_constraints)
            .iter()
            .map(|&c| g.constraints.name(c).to_owned())
            .collect(),
        waypoints: g
            .sub_transitions(id)
            .iter()
            .map(|&s| g.transition_name(s).to_owned())
            .collect(),
        controller: crate::emit::controller_def_of(compiled, id),
    })
}

impl fmt::Display for TransitionReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "transition `{}`", self.name)?;
        writeln!(f, "  {} -> {}", self.from, self.to)?;
        writeln!(f, "  in state: {}", self.containing_state)?;
        if !self.path_constraints.is_empty() {
            writeln!(
                f,
                "  path constraints: {}",
                self.path_constraints.join(", ")
            )?;
        }
        if !self.waypoints.is_empty() {
            writeln!(f, "  executed as: {}", self.waypoints.join(" ; "))?;
        }
        if let Some(c) = &self.controller {
            writeln!(f, "  controller ({:?}), highest priority first:", c.step)?;
            for (i, level) in c.levels.iter().enumerate() {
                let names: Vec<&str> = level.iter().map(|t| t.name.as_str()).collect();
                writeln!(f, "    {}. {}", i + 1, names.join(", "))?;
            }
        }
        Ok(())
    }
}
