//! [`diff`]: the differences between an expected and an actual [`GraphDescription`].
//!
//! States and transitions are matched by name. A matched state differs when its constraint
//! sets differ; a matched transition when one of its fields differs (level-set constraints
//! only when both sides carry them: HPP's export does not). The report lists what is
//! missing (`-`), extra (`+`) and changed (`~`), in name order.

use std::collections::BTreeMap;
use std::fmt;

use super::{GraphDescription, StateDescription, TransitionDescription};

/// What differs between two graph descriptions.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GraphDiff {
    /// States of the expected graph that the actual one lacks.
    pub missing_states: Vec<String>,
    /// States of the actual graph that the expected one lacks.
    pub extra_states: Vec<String>,
    /// Transitions of the expected graph that the actual one lacks.
    pub missing_transitions: Vec<String>,
    /// Transitions of the actual graph that the expected one lacks.
    pub extra_transitions: Vec<String>,
    /// Matched items that differ: (`state` or `transition`, name, what differs).
    pub changed: Vec<(&'static str, String, Vec<String>)>,
    /// (expected, actual) state and transition counts.
    pub counts: ((usize, usize), (usize, usize)),
}

impl GraphDiff {
    /// Whether the two graphs are the same.
    pub fn is_empty(&self) -> bool {
        self.missing_states.is_empty()
            && self.extra_states.is_empty()
            && self.missing_transitions.is_empty()
            && self.extra_transitions.is_empty()
            && self.changed.is_empty()
    }
}

fn set_change(what: &str, expected: &[String], actual: &[String]) -> Option<String> {
    let missing: Vec<&String> = expected.iter().filter(|c| !actual.contains(c)).collect();
    let extra: Vec<&String> = actual.iter().filter(|c| !expected.contains(c)).collect();
    if missing.is_empty() && extra.is_empty() {
        return None;
    }
    let mut parts = Vec::new();
    for m in missing {
        parts.push(format!("-`{m}`"));
    }
    for e in extra {
        parts.push(format!("+`{e}`"));
    }
    Some(format!("{what} {}", parts.join(" ")))
}

fn state_changes(e: &StateDescription, a: &StateDescription) -> Vec<String> {
    set_change(
        "constraints",
        &e.numerical_constraints,
        &a.numerical_constraints,
    )
    .into_iter()
    .collect()
}

fn transition_changes(e: &TransitionDescription, a: &TransitionDescription) -> Vec<String> {
    let mut out = Vec::new();
    let mut field = |name: &str, ev: String, av: String| {
        if ev != av {
            out.push(format!("{name} {ev} -> {av}"));
        }
    };
    field("from", format!("`{}`", e.from), format!("`{}`", a.from));
    field("to", format!("`{}`", e.to), format!("`{}`", a.to));
    field("weight", e.weight.to_string(), a.weight.to_string());
    field(
        "waypoints",
        e.n_waypoints.to_string(),
        a.n_waypoints.to_string(),
    );
    field(
        "containing state",
        format!("`{}`", e.containing_state),
        format!("`{}`", a.containing_state),
    );
    field("short", e.short.to_string(), a.short.to_string());
    if e.waypoint_sub_transitions != a.waypoint_sub_transitions {
        out.push(format!(
            "sub-transitions [{}] -> [{}]",
            e.waypoint_sub_transitions.join(", "),
            a.waypoint_sub_transitions.join(", ")
        ));
    }
    out.extend(set_change(
        "path constraints",
        &e.path_constraints,
        &a.path_constraints,
    ));
    if let (Some(el), Some(al)) = (&e.level_set, &a.level_set) {
        out.extend(set_change(
            "level-set condition",
            &el.condition,
            &al.condition,
        ));
        out.extend(set_change(
            "level-set parameter",
            &el.parameter,
            &al.parameter,
        ));
    }
    out
}

/// Matches `expected` and `actual` items by name: the names missing from `actual`, the
/// names extra in it, and the changes of matched items.
#[allow(clippy::type_complexity)]
fn match_by_name<T>(
    kind: &'static str,
    expected: &[T],
    actual: &[T],
    name: impl Fn(&T) -> &str,
    changes: impl Fn(&T, &T) -> Vec<String>,
) -> (
    Vec<String>,
    Vec<String>,
    Vec<(&'static str, String, Vec<String>)>,
) {
    let e: BTreeMap<&str, &T> = expected.iter().map(|x| (name(x), x)).collect();
    let a: BTreeMap<&str, &T> = actual.iter().map(|x| (name(x), x)).collect();
    let mut missing = Vec::new();
    let mut changed = Vec::new();
    for (n, ex) in &e {
        match a.get(n) {
            None => missing.push((*n).to_owned()),
            Some(ax) => {
                let c = changes(ex, ax);
                if !c.is_empty() {
                    changed.push((kind, (*n).to_owned(), c));
                }
            }
        }
    }
    let extra = a
        .keys()
        .filter(|n| !e.contains_key(*n))
        .map(|n| (*n).to_owned())
        .collect();
    (missing, extra, changed)
}

/// Compares `actual` against `expected`.
pub fn diff(expected: &GraphDescription, actual: &GraphDescription) -> GraphDiff {
    let (missing_states, extra_states, mut changed) = match_by_name(
        "state",
        &expected.states,
        &actual.states,
        |s: &StateDescription| s.name.as_str(),
        state_changes,
    );
    let (missing_transitions, extra_transitions, changed_transitions) = match_by_name(
        "transition",
        &expected.transitions,
        &actual.transitions,
        |t: &TransitionDescription| t.name.as_str(),
        transition_changes,
    );
    changed.extend(changed_transitions);
    GraphDiff {
        missing_states,
        extra_states,
        missing_transitions,
        extra_transitions,
        changed,
        counts: (
            (expected.states.len(), actual.states.len()),
            (expected.transitions.len(), actual.transitions.len()),
        ),
    }
}

impl fmt::Display for GraphDiff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let ((es, as_), (et, at)) = self.counts;
        if self.is_empty() {
            return writeln!(f, "same graph: {es} states, {et} transitions");
        }
        writeln!(
            f,
            "graphs differ: expected {es} states and {et} transitions, found {as_} and {at}"
        )?;
        for s in &self.missing_states {
            writeln!(f, "- state `{s}`")?;
        }
        for s in &self.extra_states {
            writeln!(f, "+ state `{s}`")?;
        }
        for t in &self.missing_transitions {
            writeln!(f, "- transition `{t}`")?;
        }
        for t in &self.extra_transitions {
            writeln!(f, "+ transition `{t}`")?;
        }
        for (kind, name, changes) in &self.changed {
            writeln!(f, "~ {kind} `{name}`: {}", changes.join("; "))?;
        }
        Ok(())
    }
}
