//! [`ManipulationPath`]: a path through the constraint graph, as pieces of one transition
//! each.
//!
//! Conventions: consecutive pieces share their end and start configurations; each piece's
//! leaf is the one through its first configuration (right-hand sides of its transition's
//! path constraints computed there).

use crate::graph::TransitionId;

use crate::planner::{ConfigurationSpace, PlanGraph, Polyline};

/// One piece of a manipulation path, inside one transition (a sub-edge for waypoint
/// transitions).
#[derive(Clone, Debug, PartialEq)]
pub struct PathPiece {
    /// The transition (sub-edge) whose constraints hold along the piece.
    pub transition: TransitionId,
    /// The waypoint transition it belongs to, for a sub-edge.
    pub parent: Option<TransitionId>,
    /// Its configurations.
    pub path: Polyline,
}

impl PathPiece {
    /// The piece run backwards, labelled with the reverse transition (and the reverse of its
    /// waypoint transition); `None` when the graph has no reverse for one of them.
    pub fn reversed(&self, graph: &PlanGraph) -> Option<PathPiece> {
        let transition = graph.transition(self.transition).reverse?;
        let parent = match self.parent {
            Some(parent) => Some(graph.transition(parent).reverse?),
            None => None,
        };
        Some(PathPiece {
            transition,
            parent,
            path: self.path.reversed(),
        })
    }
}

/// A path from the initial configuration to a goal configuration.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ManipulationPath {
    /// The pieces, in order.
    pub pieces: Vec<PathPiece>,
}

impl ManipulationPath {
    /// Total length (configuration-space distance).
    pub fn length(&self, space: &impl ConfigurationSpace) -> f64 {
        self.pieces.iter().map(|p| p.path.length(space)).sum()
    }

    /// Merges consecutive pieces of the same transition (and parent) into one.
    pub fn merge_runs(&mut self) {
        let mut merged: Vec<PathPiece> = Vec::with_capacity(self.pieces.len());
        for p in self.pieces.drain(..) {
            match merged.last_mut() {
                Some(last) if last.transition == p.transition && last.parent == p.parent => {
                    last.path.append(&p.path);
                }
                _ => merged.push(p),
            }
        }
        self.pieces = merged;
    }
}
