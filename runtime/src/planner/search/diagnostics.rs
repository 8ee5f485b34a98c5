//! [`Diagnostics`]: why the planner could (not) plan — per transition counts of what was
//! tried and what failed, and the states the roadmap reached.
//!
//! Counts are per top-level transition chosen by the planner (a waypoint transition counts
//! the failures of its sub-edges). The most frequent colliding pairs are kept per
//! transition. Elapsed times are wall-clock milliseconds (the only non-reproducible field).

use std::collections::BTreeMap;
use std::fmt;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::graph::TransitionId;
use crate::planner::{CollisionPair, PlanGraph};

/// How many colliding pairs are kept per transition.
pub const COLLIDING_PAIRS_KEPT: usize = 5;

/// Why the search stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum StopReason {
    /// A path from the initial configuration to a goal was found.
    Solved,
    /// The iteration budget was spent.
    IterationBudget,
    /// The time budget was spent.
    TimeBudget,
    /// No goal configuration could be sampled.
    NoGoalConfiguration,
    /// The search was asked to stop ([`crate::planner::PlannerSettings::stop`]).
    Stopped,
}

/// What found the path of a solved search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SearchStage {
    /// Manipulation-RRT (from the roadmap the walk left, when there was a walk).
    #[default]
    ManipulationRrt,
    /// The walk of the start's tree along a shortest state sequence
    /// ([`crate::planner::PlannerSettings::sequence_walk`]).
    SequenceWalk,
}

/// A colliding pair and how often it stopped a path.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PairCount {
    /// First geometry.
    pub first: String,
    /// Second geometry.
    pub second: String,
    /// Number of paths it stopped.
    pub count: usize,
}

/// Counts for one transition.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TransitionDiagnostics {
    /// Transition name.
    pub transition: String,
    /// Times it was chosen to extend the roadmap.
    pub extension_attempts: usize,
    /// Target configurations that did not project onto its leaf.
    pub projection_failures: usize,
    /// Paths whose projection onto the leaf failed or jumped (discontinuity).
    pub path_projection_failures: usize,
    /// Paths (or target configurations) stopped by a collision too early.
    pub collision_failures: usize,
    /// Extensions that added a node.
    pub successes: usize,
    /// Direct connections tried through it.
    pub connection_attempts: usize,
    /// Direct connections that joined two components.
    pub connection_successes: usize,
    /// Most frequent colliding pairs, most frequent first.
    pub colliding_pairs: Vec<PairCount>,
}

/// The planner's report.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Why it stopped (`None` while running).
    pub stop_reason: Option<StopReason>,
    /// Iterations done.
    pub iterations: usize,
    /// Wall-clock time of the search (ms).
    pub elapsed_ms: f64,
    /// Roadmap nodes.
    pub nodes: usize,
    /// Connected components left.
    pub components: usize,
    /// Goal configurations sampled.
    pub goal_configurations: usize,
    /// Names of the states the roadmap has nodes in, in graph order.
    pub states_reached: Vec<String>,
    /// Per transition counts, in graph order (transitions never tried are omitted).
    pub transitions: Vec<TransitionDiagnostics>,
    /// What the planning context could not build when an edge needed it (a projector, a
    /// pair set), with the reason; the edges that needed it failed. Empty for a
    /// well-formed artifact.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub not_built: Vec<String>,
    /// What found the path (`None` when the search failed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solved_by: Option<SearchStage>,
}

/// Accumulates [`Diagnostics`] during a search.
#[derive(Clone, Debug, Default)]
pub(crate) struct DiagnosticsRecorder {
    per_transition: BTreeMap<usize, (TransitionDiagnostics, BTreeMap<CollisionPair, usize>)>,
}

/// What to count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Event {
    ExtensionAttempt,
    ProjectionFailure,
    PathProjectionFailure,
    CollisionFailure,
    Success,
    ConnectionAttempt,
    ConnectionSuccess,
}

impl DiagnosticsRecorder {
    fn record(&mut self, transition: usize, name: &str, event: Event) {
        let entry = self.per_transition.entry(transition).or_insert_with(|| {
            (
                TransitionDiagnostics {
                    transition: name.to_owned(),
                    ..Default::default()
                },
                BTreeMap::new(),
            )
        });
        let d = &mut entry.0;
        match event {
            Event::ExtensionAttempt => d.extension_attempts += 1,
            Event::ProjectionFailure => d.projection_failures += 1,
            Event::PathProjectionFailure => d.path_projection_failures += 1,
            Event::CollisionFailure => d.collision_failures += 1,
            Event::Success => d.successes += 1,
            Event::ConnectionAttempt => d.connection_attempts += 1,
            Event::ConnectionSuccess => d.connection_successes += 1,
        }
    }

    fn record_pair(&mut self, transition: usize, name: &str, pair: &CollisionPair) {
        self.record(transition, name, Event::CollisionFailure);
        let pairs = &mut self
            .per_transition
            .get_mut(&transition)
            .expect("just recorded")
            .1;
        *pairs.entry(pair.clone()).or_insert(0) += 1;
    }

    /// Records `event` on transition `t` of `graph`.
    pub(crate) fn event(&mut self, graph: &PlanGraph, t: TransitionId, event: Event) {
        self.record(t.index(), &graph.transition(t).name, event);
    }

    /// Records a path of transition `t` stopped by a collision (of `pair`, when known).
    pub(crate) fn collision(
        &mut self,
        graph: &PlanGraph,
        t: TransitionId,
        pair: Option<&CollisionPair>,
    ) {
        let name = &graph.transition(t).name;
        match pair {
            Some(p) => self.record_pair(t.index(), name, p),
            None => self.record(t.index(), name, Event::CollisionFailure),
        }
    }

    /// Adds the counts of `other` to these (counts are sums: the order of the merges does
    /// not matter).
    pub(crate) fn absorb(&mut self, other: DiagnosticsRecorder) {
        for (t, (d, pairs)) in other.per_transition {
            let entry = self.per_transition.entry(t).or_insert_with(|| {
                (
                    TransitionDiagnostics {
                        transition: d.transition.clone(),
                        ..Default::default()
                    },
                    BTreeMap::new(),
                )
            });
            let e = &mut entry.0;
            e.extension_attempts += d.extension_attempts;
            e.projection_failures += d.projection_failures;
            e.path_projection_failures += d.path_projection_failures;
            e.collision_failures += d.collision_failures;
            e.successes += d.successes;
            e.connection_attempts += d.connection_attempts;
            e.connection_successes += d.connection_successes;
            for (p, n) in pairs {
                *entry.1.entry(p).or_insert(0) += n;
            }
        }
    }

    pub(crate) fn finish(self) -> Vec<TransitionDiagnostics> {
        self.per_transition
            .into_values()
            .map(|(mut d, pairs)| {
                let mut v: Vec<_> = pairs.into_iter().collect();
                v.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
                d.colliding_pairs = v
                    .into_iter()
                    .take(COLLIDING_PAIRS_KEPT)
                    .map(|(p, count)| PairCount {
                        first: p.first,
                        second: p.second,
                        count,
                    })
                    .collect();
                d
            })
            .collect()
    }
}

impl Diagnostics {
    /// The counts of the transition of that name.
    pub fn transition(&self, name: &str) -> Option<&TransitionDiagnostics> {
        self.transitions.iter().find(|t| t.transition == name)
    }

    /// Transitions tried that never succeeded (neither extended nor connected), in order.
    pub fn failing_transitions(&self) -> impl Iterator<Item = &TransitionDiagnostics> {
        self.transitions.iter().filter(|t| {
            t.successes == 0
                && t.connection_successes == 0
                && (t.extension_attempts > 0 || t.connection_attempts > 0)
        })
    }

    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("diagnostics serialise")
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StopReason::Solved => "solved",
            StopReason::IterationBudget => "iteration budget spent",
            StopReason::TimeBudget => "time budget spent",
            StopReason::NoGoalConfiguration => "no goal configuration could be sampled",
            StopReason::Stopped => "stopped on request (a signal)",
        })
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let reason = self
            .stop_reason
            .map_or_else(|| "running".to_owned(), |r| r.to_string());
        writeln!(
            f,
            "planner: {reason} after {} iterations ({:.1} ms); {} nodes, {} components, {} goal configurations",
            self.iterations, self.elapsed_ms, self.nodes, self.components, self.goal_configurations
        )?;
        writeln!(f, "states reached: {}", self.states_reached.join(", "))?;
        for what in &self.not_built {
            writeln!(f, "not built: {what}")?;
        }
        let width = self
            .transitions
            .iter()
            .map(|t| t.transition.len())
            .max()
            .unwrap_or(10)
            .max(10);
        writeln!(
            f,
            "{:<width$}  {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
            "transition", "extend", "proj", "path", "collide", "ok", "connect", "joined"
        )?;
        for t in &self.transitions {
            writeln!(
                f,
                "{:<width$}  {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
                t.transition,
                t.extension_attempts,
                t.projection_failures,
                t.path_projection_failures,
                t.collision_failures,
                t.successes,
                t.connection_attempts,
                t.connection_successes
            )?;
            for p in &t.colliding_pairs {
                writeln!(
                    f,
                    "{:<width$}    collides: {} / {} ({}x)",
                    "", p.first, p.second, p.count
                )?;
            }
        }
        Ok(())
    }
}
