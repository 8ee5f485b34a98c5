//! [`Roadmap`]: nodes (configurations with their state), edges (paths through one
//! transition), connected components (union-find) and path extraction.
//!
//! Edges are stored in the direction they were planned; a path may traverse an edge
//! backwards, then each piece is reversed and labelled with the reverse transition (see
//! [`crate::planner::PlanGraph`]). Node 0 is the initial configuration.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::graph::StateId;

use crate::planner::{ManipulationPath, PathPiece, PlanGraph};

/// A roadmap node.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Node {
    pub(crate) q: Vec<f64>,
    pub(crate) state: StateId,
}

/// A roadmap edge: the pieces of one top-level transition, from node `from` to node `to`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Edge {
    pub(crate) from: usize,
    pub(crate) to: usize,
    pub(crate) pieces: Vec<PathPiece>,
}

/// Nodes, edges and connected components.
#[derive(Clone, Debug, Default)]
pub(crate) struct Roadmap {
    pub(crate) nodes: Vec<Node>,
    edges: Vec<Edge>,
    adjacency: Vec<Vec<usize>>,
    parent: Vec<usize>,
}

impl Roadmap {
    pub(crate) fn add_node(&mut self, q: Vec<f64>, state: StateId) -> usize {
        self.nodes.push(Node { q, state });
        self.adjacency.push(Vec::new());
        self.parent.push(self.nodes.len() - 1);
        self.nodes.len() - 1
    }

    /// Removes the last node, which no edge may join.
    pub(crate) fn pop_node(&mut self) {
        let last = self.nodes.len() - 1;
        assert!(self.adjacency[last].is_empty(), "node {last} has edges");
        self.nodes.pop();
        self.adjacency.pop();
        self.parent.pop();
    }

    pub(crate) fn add_edge(&mut self, edge: Edge) {
        let (a, b) = (edge.from, edge.to);
        self.edges.push(edge);
        let e = self.edges.len() - 1;
        self.adjacency[a].push(e);
        self.adjacency[b].push(e);
        let (ra, rb) = (self.component(a), self.component(b));
        if ra != rb {
            // The smaller root stays root: component ids are deterministic.
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.parent[hi] = lo;
        }
    }

    /// The root (smallest node index) of the component of `n`.
    pub(crate) fn component(&self, mut n: usize) -> usize {
        while self.parent[n] != n {
            n = self.parent[n];
        }
        n
    }

    /// Component roots, in increasing order.
    pub(crate) fn component_roots(&self) -> Vec<usize> {
        (0..self.nodes.len())
            .filter(|&n| self.parent[n] == n)
            .collect()
    }

    /// The path from node `start` to node `goal` (same component) that changes graph state
    /// the fewest times, then has the fewest edges (ties: the lower edge index), reversing
    /// edges as needed; `None` when no such path exists (an edge on every way cannot be
    /// reversed).
    pub(crate) fn extract_path(
        &self,
        graph: &PlanGraph,
        start: usize,
        goal: usize,
    ) -> Option<ManipulationPath> {
        // Dijkstra on the cost (state changes, edges), compared lexicographically.
        let mut came_from: Vec<Option<(usize, bool)>> = vec![None; self.nodes.len()];
        let mut cost: Vec<Option<(usize, usize)>> = vec![None; self.nodes.len()];
        let mut seen = vec![false; self.nodes.len()];
        let mut queue = BinaryHeap::from([Reverse(((0, 0), start))]);
        cost[start] = Some((0, 0));
        while let Some(Reverse(((changes, edges), n))) = queue.pop() {
            if seen[n] {
                continue;
            }
            seen[n] = true;
            if n == goal {
                break;
            }
            for &e in &self.adjacency[n] {
                let edge = &self.edges[e];
                let (next, forward) = if edge.from == n {
                    (edge.to, true)
                } else {
                    (edge.from, false)
                };
                if seen[next] || (!forward && !reversible(graph, edge)) {
                    continue;
                }
                let change = usize::from(self.nodes[n].state != self.nodes[next].state);
                let c = (changes + change, edges + 1);
                if cost[next].is_none_or(|old| c < old) {
                    cost[next] = Some(c);
                    came_from[next] = Some((e, forward));
                    queue.push(Reverse((c, next)));
                }
            }
        }
        if !seen[goal] {
            return None;
        }
        let mut steps = Vec::new();
        let mut n = goal;
        while n != start {
            let (e, forward) = came_from[n]?;
            steps.push((e, forward));
            n = if forward {
                self.edges[e].from
            } else {
                self.edges[e].to
            };
        }
        steps.reverse();
        let mut path = ManipulationPath::default();
        for (e, forward) in steps {
            let edge = &self.edges[e];
            if forward {
                path.pieces.extend(edge.pieces.iter().cloned());
            } else {
                for p in edge.pieces.iter().rev() {
                    path.pieces.push(p.reversed(graph)?);
                }
            }
        }
        Some(path)
    }
}

fn reversible(graph: &PlanGraph, edge: &Edge) -> bool {
    edge.pieces
        .iter()
        .all(|p| graph.transition(p.transition).reverse.is_some())
}
