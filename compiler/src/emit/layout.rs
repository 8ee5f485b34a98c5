//! The compiled graph's input to the runtime's layered layout
//! ([`agimus_runtime::graph::layout`], shared with the run report): every state with its
//! rank (grasp count, waypoint kind) and every transition, in the graph's order.

use agimus_runtime::graph::layout::{self, LayoutState, LayoutTransition};
pub use agimus_runtime::graph::layout::{EdgeLine, Layout, NodeBox};

use crate::factory::{Graph, StateId, StateKind, TransitionId, NO_HANDLE};

fn rank(graph: &Graph, s: StateId) -> usize {
    let k = |v: &[u16]| v.iter().filter(|&&h| h != NO_HANDLE).count();
    match graph.state(s).kind {
        StateKind::Grasp => layout::state_rank(k(graph.state_grasps(s)), None),
        StateKind::Waypoint { transition, kind } => {
            let from = graph.transition(transition).from;
            let lone = graph.sub_transitions(transition).len() == 2;
            layout::state_rank(k(graph.state_grasps(from)), Some((kind, lone)))
        }
    }
}

/// Lays the graph out.
pub fn layered_layout(graph: &Graph) -> Layout {
    let states: Vec<LayoutState<'_>> = (0..graph.states.len())
        .map(|i| {
            let id = StateId(i as u32);
            LayoutState {
                name: graph.state_name(id),
                rank: rank(graph, id),
                waypoint: matches!(graph.state(id).kind, StateKind::Waypoint { .. }),
            }
        })
        .collect();
    let transitions: Vec<LayoutTransition<'_>> = graph
        .transitions
        .iter()
        .enumerate()
        .map(|(i, t)| LayoutTransition {
            from: t.from.index(),
            to: t.to.index(),
            kind: t.kind,
            name: graph.transition_name(TransitionId(i as u32)),
        })
        .collect();
    layout::layered_layout(&states, &transitions)
}
