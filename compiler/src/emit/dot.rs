//! [`to_dot`]: the graph in Graphviz DOT, as the paper's Fig. 3 draws it: grasp states as
//! ellipses, waypoint states as hexagons, one edge per executable transition (loops and
//! sub-transitions; level-set sub-transitions, which duplicate `_01` / `_43`, are left out),
//! labelled with the transition name. Node ids are `s<index>` in state order.

use std::fmt::Write;

use agimus_runtime::artifact::TransitionKind;

use super::Compiled;
use crate::factory::{StateId, StateKind, TransitionId};

/// Escapes a string for a DOT double-quoted string.
pub(crate) fn dot_escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

/// The graph as DOT text (deterministic).
pub fn to_dot(compiled: &Compiled) -> String {
    let g = &compiled.graph;
    let mut out = String::new();
    let _ = writeln!(out, "digraph \"{}\" {{", dot_escape(&compiled.task.name));
    out.push_str("  rankdir=TB;\n  node [fontname=\"Helvetica\", fontsize=10];\n  edge [fontname=\"Helvetica\", fontsize=8];\n");
    for i in 0..g.states.len() {
        let id = StateId(i as u32);
        let shape = match g.state(id).kind {
            StateKind::Grasp => "ellipse",
            StateKind::Waypoint { .. } => "hexagon",
        };
        let _ = writeln!(
            out,
            "  s{i} [label=\"{}\", shape={shape}];",
            dot_escape(g.state_name(id))
        );
    }
    for i in 0..g.transitions.len() {
        let id = TransitionId(i as u32);
        let t = g.transition(id);
        if !matches!(t.kind, TransitionKind::Loop | TransitionKind::Step) {
            continue;
        }
        let _ = writeln!(
            out,
            "  s{} -> s{} [label=\"{}\"];",
            t.from.0,
            t.to.0,
            dot_escape(g.transition_name(id))
        );
    }
    out.push_str("}\n");
    out
}
