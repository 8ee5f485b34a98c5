//! [`prune_auto`]: automatic pruning of infeasible grasp states (`agimus compile --prune
//! auto`).
//!
//! The paper's operator removed by hand the Talos box states that are always in collision
//! (both hands on one face) and noted that this "might be done automatically quite easily".
//! This pass does it: the task is compiled, its artifact loaded by the runtime, and for every
//! grasp state, fewest grasps first, seeded random configurations are projected onto the
//! state's constraints (Newton-Raphson, the planner's projector) and checked for collisions
//! with the state's collision pairs (held objects do not collide with their gripper, placed
//! objects may touch their support). A state with no collision-free projection within the
//! tries is infeasible; a state holding every grasp of an infeasible one is too, without being
//! tried (its configurations are a subset). The task is then compiled again without them, and
//! the evidence (tries, projection failures, collisions, the pairs seen most) is recorded in
//! the artifact ([`PruningReport`]).
//!
//! Sampling: try k of a state starts from the problem's initial configuration moved a
//! fraction (¼, ½, 1, cycling) of the way to a uniform random configuration, so that
//! constrained systems (a humanoid in balance) start near a posture the projection can reach;
//! environment bodies stay at their initial pose. Deterministic: the random stream of a state
//! depends on the seed and the state's index only.

use std::collections::BTreeMap;

use agimus_runtime::artifact::{ArtifactError, Feasibility, PruningReport, StateFeasibility};
use agimus_runtime::graph::{ConstraintGraph, GraphError, StateId};
use agimus_runtime::model::PackageResolver;
use agimus_runtime::planner::{
    initial_configuration, ConfigurationSpace, LeafProjector, PlanFailure, PlannerSettings,
    SegmentValidator, SystemContext,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::emit::compile_task;
use crate::emit::{to_artifact, EmitError};
use crate::ir::TaskIr;
use crate::ir::Validated;
use crate::{CompileError, CompileOptions, Compiled};

/// (gripper, handle) names of the grasps of a state.
type GraspSet = Vec<(String, String)>;

/// Effort and seed of [`prune_auto`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PruneSettings {
    /// Seed of the random projections.
    pub seed: u64,
    /// Projections tried per state before it is declared infeasible.
    pub tries_per_state: usize,
}

impl Default for PruneSettings {
    fn default() -> Self {
        PruneSettings {
            seed: 0,
            tries_per_state: 200,
        }
    }
}

/// Why automatic pruning could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PruneError {
    /// The task does not compile.
    #[error(transparent)]
    Compile(#[from] CompileError),
    /// The artifact cannot be built.
    #[error(transparent)]
    Emit(#[from] EmitError),
    /// The runtime cannot build the model of the artifact.
    #[error("cannot build the model to test the states: {0}")]
    Model(#[source] ArtifactError),
    /// The runtime cannot load the artifact's graph.
    #[error("cannot load the graph to test the states: {0}")]
    Graph(#[source] GraphError),
    /// The planner cannot set up projections and collision checks.
    #[error("cannot set up the feasibility tests: {0}")]
    Setup(#[source] PlanFailure),
    /// A grasp state of the artifact is not in the graph loaded from it.
    #[error("state `{0}` of the artifact is not in its loaded graph")]
    MissingState(String),
}

/// Compiles `task` without the grasp states found infeasible; see the module doc.
pub fn prune_auto(
    task: &Validated<TaskIr>,
    options: &CompileOptions,
    settings: &PruneSettings,
) -> Result<Compiled, PruneError> {
    let task = task.get();
    let unpruned = compile_task(task, options)?;
    let artifact = to_artifact(&unpruned)?;
    let model = agimus_runtime::artifact::build_model(&artifact, &PackageResolver::from_env())
        .map_err(PruneError::Model)?;
    let graph = ConstraintGraph::from_artifact(&artifact).map_err(PruneError::Graph)?;
    let q_init = initial_configuration(&model, &artifact).map_err(PruneError::Setup)?;
    let mut ctx = SystemContext::new(
        &model,
        &artifact,
        &graph,
        &q_init,
        &PlannerSettings::default(),
    )
    .map_err(PruneError::Setup)?;

    // Grasp states (with their grasps, from the artifact), fewest grasps first.
    let mut order: Vec<(usize, StateId, GraspSet)> = Vec::new();
    for def in artifact.states.iter().filter(|s| !s.is_waypoint) {
        let id = graph
            .state_by_name(&def.name)
            .ok_or_else(|| PruneError::MissingState(def.name.clone()))?;
        let set: Vec<(String, String)> = artifact
            .grippers
            .iter()
            .zip(&def.grasps)
            .filter_map(|(g, h)| h.as_ref().map(|h| (g.name.clone(), h.clone())))
            .collect();
        if !set.is_empty() {
            order.push((set.len(), id, set));
        }
    }
    order.sort_by_key(|(n, id, _)| (*n, id.index()));

    let mut verdicts: BTreeMap<usize, StateFeasibility> = BTreeMap::new();
    let mut infeasible: Vec<(String, GraspSet)> = Vec::new();
    for (_, id, set) in order {
        let name = graph.state(id).name.clone();
        let implied = infeasible
            .iter()
            .find(|(_, sub)| sub.iter().all(|p| set.contains(p)));
        let record = match implied {
            Some((by, _)) => StateFeasibility {
                state: name,
                verdict: Feasibility::ImpliedInfeasible,
                tries: 0,
                projection_failures: 0,
                collisions: 0,
                colliding_pairs: Vec::new(),
                implied_by: Some(by.clone()),
            },
            None => {
                let r = try_state(&mut ctx, id, &name, &q_init, settings);
                if r.verdict == Feasibility::Infeasible {
                    infeasible.push((r.state.clone(), set));
                }
                r
            }
        };
        let _ = verdicts.insert(id.index(), record);
    }

    let pruned_sets: Vec<GraspSet> = infeasible.into_iter().map(|(_, set)| set).collect();
    let mut options = options.clone();
    options.pruned.extend(pruned_sets);
    let mut compiled = compile_task(task, &options)?;
    let states: Vec<StateFeasibility> = verdicts.into_values().collect();
    let pruned = states
        .iter()
        .filter(|s| s.verdict != Feasibility::Feasible)
        .map(|s| s.state.clone())
        .collect();
    compiled.pruning = Some(PruningReport {
        seed: settings.seed,
        tries_per_state: settings.tries_per_state,
        states,
        pruned,
    });
    Ok(compiled)
}

/// Tries to find a collision-free configuration of `state`.
fn try_state(
    ctx: &mut SystemContext<'_>,
    state: StateId,
    name: &str,
    q_init: &[f64],
    settings: &PruneSettings,
) -> StateFeasibility {
    const FRACTIONS: [f64; 3] = [0.25, 0.5, 1.0];
    let mut rng = ChaCha8Rng::seed_from_u64(
        settings
            .seed
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(state.index() as u64),
    );
    let mut random = vec![0.0; q_init.len()];
    let mut q = vec![0.0; q_init.len()];
    let mut pairs: BTreeMap<String, usize> = BTreeMap::new();
    let (mut projection_failures, mut collisions, mut tries) = (0, 0, 0);
    let mut feasible = false;
    for k in 0..settings.tries_per_state {
        tries += 1;
        ctx.random_configuration(&mut rng, &mut random);
        ctx.interpolate(q_init, &random, FRACTIONS[k % FRACTIONS.len()], &mut q);
        if !ctx.project_state(state, &[], &mut q) {
            projection_failures += 1;
            continue;
        }
        match ctx.validate_configuration(state, &q) {
            Ok(()) => {
                feasible = true;
                break;
            }
            Err(pair) => {
                collisions += 1;
                let key = pair.map_or_else(
                    || "(unnamed)".to_owned(),
                    |p| format!("{} / {}", p.first, p.second),
                );
                *pairs.entry(key).or_insert(0) += 1;
            }
        }
    }
    let mut colliding_pairs: Vec<(String, usize)> = pairs.into_iter().collect();
    colliding_pairs.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    colliding_pairs.truncate(5);
    StateFeasibility {
        state: name.to_owned(),
        verdict: if feasible {
            Feasibility::Feasible
        } else {
            Feasibility::Infeasible
        },
        tries,
        projection_failures,
        collisions,
        colliding_pairs,
        implied_by: None,
    }
}
