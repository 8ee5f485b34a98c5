//! A small layered layout of the constraint graph (no Graphviz), shared by the compiler's
//! `graph.svg` and the run report: the states placed in layers, the edges between them.
//!
//! Layers: a grasp state with k grasps gets rank 4k; the waypoint states of a transition
//! from a k-grasp state get ranks 4k+1 (pregrasp), 4k+2 (intersec), 4k+3 (preplace), a lone
//! pregrasp 4k+2 ([`state_rank`]); unused ranks are dropped (a longest-path layering by
//! grasp count). Order within a layer: state order, then barycentric sweeps (down, up; 8
//! rounds), each node moving to the mean position of its neighbours in the previous layer,
//! stable ties. Coordinates in SVG user units (px), y growing downwards. Deterministic.

use crate::artifact::{Artifact, StateDef, TransitionKind, WaypointKind};

/// A state to place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutState<'a> {
    /// Name (the node's label, split at ` | ` and ` : `).
    pub name: &'a str,
    /// Rank ([`state_rank`]).
    pub rank: usize,
    /// Waypoint state (drawn as a hexagon, wider).
    pub waypoint: bool,
}

/// A transition between placed states (indices into the states).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutTransition<'a> {
    /// Source state.
    pub from: usize,
    /// Target state.
    pub to: usize,
    /// What it does (only loops and steps are drawn).
    pub kind: TransitionKind,
    /// Name (the edge label is the part before ` | `).
    pub name: &'a str,
}

/// A placed node.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeBox {
    /// The state (index in the input).
    pub state: usize,
    /// Centre x.
    pub x: f64,
    /// Centre y.
    pub y: f64,
    /// Width.
    pub width: f64,
    /// Height.
    pub height: f64,
    /// Label lines.
    pub lines: Vec<String>,
    /// Waypoint state (drawn as a hexagon).
    pub waypoint: bool,
    /// Layer index.
    pub layer: usize,
}

/// A drawn edge between two nodes (both directions of a sub-transition pair merged).
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeLine {
    /// Index of the source node in [`Layout::nodes`].
    pub from: usize,
    /// Index of the target node.
    pub to: usize,
    /// Polyline points.
    pub points: Vec<(f64, f64)>,
    /// Label.
    pub label: String,
}

/// A laid-out graph.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Nodes, in state order.
    pub nodes: Vec<NodeBox>,
    /// Edges between distinct nodes.
    pub edges: Vec<EdgeLine>,
    /// Nodes with a loop transition.
    pub loops: Vec<usize>,
    /// Total width.
    pub width: f64,
    /// Total height.
    pub height: f64,
}

const CHAR_W: f64 = 6.2;
const LINE_H: f64 = 13.0;
const H_GAP: f64 = 24.0;
const V_GAP: f64 = 70.0;
const MARGIN: f64 = 20.0;

fn label_lines(name: &str) -> Vec<String> {
    let mut lines = Vec::new();
    for part in name.split(" | ") {
        for (i, piece) in part.split(" : ").enumerate() {
            if i > 0 {
                lines.push(format!(": {piece}"));
            } else {
                lines.push(piece.to_owned());
            }
        }
    }
    lines
}

/// The rank of a state with `grasps` grasps, or of a waypoint state of `kind` on a
/// transition whose source state has `grasps` grasps (`lone`: the transition has two
/// sub-transitions, one waypoint).
pub fn state_rank(grasps: usize, waypoint: Option<(WaypointKind, bool)>) -> usize {
    4 * grasps
        + match waypoint {
            None => 0,
            Some((WaypointKind::Pregrasp, true)) => 2,
            Some((WaypointKind::Pregrasp, false)) => 1,
            Some((WaypointKind::Intersec, _)) => 2,
            Some((WaypointKind::Preplace, _)) => 3,
        }
}

/// The layout of an artifact's graph, each state labelled by `label` (the compiler's
/// drawing when the label is the state's name).
pub fn artifact_layout(artifact: &Artifact, label: impl Fn(&StateDef) -> String) -> Layout {
    let labels: Vec<String> = artifact.states.iter().map(&label).collect();
    let index = |name: &str| artifact.states.iter().position(|s| s.name == name);
    let grasps = |name: &str| {
        index(name)
            .map(|i| artifact.states[i].grasps.iter().flatten().count())
            .unwrap_or(0)
    };
    let states: Vec<LayoutState<'_>> = artifact
        .states
        .iter()
        .zip(&labels)
        .map(|(s, label)| {
            let rank = match &s.waypoint {
                None => state_rank(s.grasps.iter().flatten().count(), None),
                Some(w) => {
                    let t = artifact.transitions.iter().find(|t| t.name == w.transition);
                    let from = t.map(|t| grasps(&t.from)).unwrap_or(0);
                    let lone = t.map(|t| t.waypoints.len() == 2).unwrap_or(false);
                    state_rank(from, Some((w.kind, lone)))
                }
            };
            LayoutState {
                name: label,
                rank,
                waypoint: s.is_waypoint,
            }
        })
        .collect();
    let transitions: Vec<LayoutTransition<'_>> = artifact
        .transitions
        .iter()
        .filter_map(|t| {
            Some(LayoutTransition {
                from: index(&t.from)?,
                to: index(&t.to)?,
                kind: t.kind,
                name: &t.name,
            })
        })
        .collect();
    layered_layout(&states, &transitions)
}

/// Lays the graph out: `states` in state order, `transitions` in transition order (only
/// loops and steps are drawn; both directions of a step pair become one edge).
pub fn layered_layout(states: &[LayoutState<'_>], transitions: &[LayoutTransition<'_>]) -> Layout {
    let n = states.len();
    let raw: Vec<usize> = states.iter().map(|s| s.rank).collect();
    let mut used: Vec<usize> = raw.clone();
    used.sort_unstable();
    used.dedup();
    let layer_of: Vec<usize> = raw
        .iter()
        .map(|r| used.binary_search(r).unwrap_or(0))
        .collect();
    let layers = used.len();
    // Undirected neighbour lists and merged edges.
    let mut pairs: Vec<(usize, usize, String)> = Vec::new();
    let mut loops = Vec::new();
    for t in transitions {
        match t.kind {
            TransitionKind::Loop => loops.push(t.from),
            TransitionKind::Step => {
                let (a, b) = (t.from, t.to);
                let key = if a < b { (a, b) } else { (b, a) };
                if !pairs.iter().rev().take(16).any(|p| (p.0, p.1) == key) {
                    let name = t.name;
                    let label = name.split(" | ").next().unwrap_or(name).to_owned();
                    pairs.push((key.0, key.1, label));
                }
            }
            _ => {}
        }
    }
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
    for &(a, b, _) in &pairs {
        neighbours[a].push(b);
        neighbours[b].push(a);
    }
    let mut order: Vec<Vec<usize>> = vec![Vec::new(); layers];
    for (s, &l) in layer_of.iter().enumerate() {
        order[l].push(s);
    }
    let mut pos = vec![0f64; n];
    let set_pos = |order: &Vec<Vec<usize>>, pos: &mut Vec<f64>| {
        for layer in order {
            for (i, &s) in layer.iter().enumerate() {
                pos[s] = i as f64;
            }
        }
    };
    set_pos(&order, &mut pos);
    for _ in 0..8 {
        for down in [true, false] {
            let range: Vec<usize> = if down {
                (1..layers).collect()
            } else {
                (0..layers.saturating_sub(1)).rev().collect()
            };
            for l in range {
                let reference = if down { l - 1 } else { l + 1 };
                let mut keyed: Vec<(f64, usize)> = order[l]
                    .iter()
                    .map(|&s| {
                        let (sum, count) = neighbours[s]
                            .iter()
                            .filter(|&&t| layer_of[t] == reference)
                            .fold((0.0, 0usize), |(a, c), &t| (a + pos[t], c + 1));
                        let key = if count == 0 {
                            pos[s]
                        } else {
                            sum / count as f64
                        };
                        (key, s)
                    })
                    .collect();
                keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
                order[l] = keyed.into_iter().map(|(_, s)| s).collect();
                for (i, &s) in order[l].iter().enumerate() {
                    pos[s] = i as f64;
                }
            }
        }
    }
    // Sizes and coordinates.
    let mut nodes: Vec<Option<NodeBox>> = vec![None; n];
    let mut layer_width = vec![0f64; layers];
    let mut layer_height = vec![0f64; layers];
    for (l, layer) in order.iter().enumerate() {
        for &s in layer {
            let lines = label_lines(states[s].name);
            let chars = lines.iter().map(|l| l.chars().count()).max().unwrap_or(1);
            let waypoint = states[s].waypoint;
            let width = chars as f64 * CHAR_W + if waypoint { 36.0 } else { 28.0 };
            let height = lines.len() as f64 * LINE_H + 16.0;
            layer_width[l] += width + H_GAP;
            layer_height[l] = layer_height[l].max(height);
            nodes[s] = Some(NodeBox {
                state: s,
                x: 0.0,
                y: 0.0,
                width,
                height,
                lines,
                waypoint,
                layer: l,
            });
        }
    }
    let total_width = layer_width.iter().cloned().fold(0.0, f64::max) + 2.0 * MARGIN;
    let mut y = MARGIN;
    for (l, layer) in order.iter().enumerate() {
        let mut x = (total_width - layer_width[l]) / 2.0 + H_GAP / 2.0;
        let cy = y + layer_height[l] / 2.0;
        for &s in layer {
            if let Some(node) = nodes[s].as_mut() {
                node.x = x + node.width / 2.0;
                node.y = cy;
                x += node.width + H_GAP;
            }
        }
        y += layer_height[l] + V_GAP;
    }
    let nodes: Vec<NodeBox> = nodes.into_iter().flatten().collect();
    let edges = pairs
        .into_iter()
        .map(|(a, b, label)| {
            let (na, nb) = (&nodes[a], &nodes[b]);
            let (top, bottom) = if na.y <= nb.y { (na, nb) } else { (nb, na) };
            let p0 = (top.x, top.y + top.height / 2.0);
            let p1 = (bottom.x, bottom.y - bottom.height / 2.0);
            EdgeLine {
                from: a,
                to: b,
                points: vec![p0, p1],
                label,
            }
        })
        .collect();
    Layout {
        nodes,
        edges,
        loops,
        width: total_width,
        height: y - V_GAP + MARGIN,
    }
}
