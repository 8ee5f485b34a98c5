//! [`PruningReport`]: the evidence of `agimus compile --prune auto`, recorded in the
//! artifact beside the graph it pruned.
//!
//! For every grasp state (one or more grasps) the pass tried to find a collision-free
//! configuration satisfying the state's constraints, by seeded random projections. States for
//! which none was found are removed (with every state that holds their grasps and more, which
//! has fewer configurations still). Pairs are named `<body>/<link>/<geometry index>`.

use serde::{Deserialize, Serialize};

/// What the automatic pruning tried and concluded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PruningReport {
    /// Seed of the random projections.
    pub seed: u64,
    /// Largest number of projections tried per state.
    pub tries_per_state: usize,
    /// Every grasp state of the unpruned graph, in its order.
    pub states: Vec<StateFeasibility>,
    /// Names of the removed states.
    pub pruned: Vec<String>,
}

/// The verdict on one grasp state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Feasibility {
    /// A collision-free configuration was found (the state is kept).
    Feasible,
    /// None was found within the tries (the state is removed).
    Infeasible,
    /// Not tried: it holds the grasps of a state found infeasible (removed too).
    ImpliedInfeasible,
}

/// The tries on one grasp state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StateFeasibility {
    /// The state's name.
    pub state: String,
    /// Its verdict.
    pub verdict: Feasibility,
    /// Projections tried (up to the first success).
    pub tries: usize,
    /// Projections that did not converge.
    pub projection_failures: usize,
    /// Projected configurations in collision.
    pub collisions: usize,
    /// The colliding pairs seen most, with their counts (at most five, most frequent first).
    pub colliding_pairs: Vec<(String, usize)>,
    /// For an implied verdict, the infeasible state whose grasps it holds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub implied_by: Option<String>,
}
