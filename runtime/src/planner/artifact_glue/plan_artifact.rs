//! [`plan`]: plans the problem of a compiled artifact on its model — what
//! `agimus plan ARTIFACT -o DIR --seed N` runs.
//!
//! The initial configuration is the model's neutral one overridden by the problem's named
//! joints and poses. When the problem names its initial state (`initial_state`: the
//! robot starts holding objects), that is its state: the configuration is kept when it
//! satisfies it, else projected onto its constraints (the held objects moved into their
//! grippers). Otherwise its state is the most constrained non-waypoint state it satisfies;
//! when it satisfies none (a named posture whose centre of mass is a few millimetres off
//! the middle of the feet), it is *settled*: projected onto the non-waypoint state it is
//! nearest to, within [`crate::planner::PlannerSettings::settle_distance`], and planning starts from
//! the projection ([`Settled`] says how far it moved). Goal coordinates that the problem
//! gives with the same value as its initial configuration ("the robot back to its start
//! posture") take the value of the problem's initial configuration settled onto its
//! state, so that start and goal postures stay equal, whatever the start of a re-plan.
//! The goal is a full configuration when the problem gives every coordinate, otherwise a
//! goal state (the problem's, or the initial state) with the given coordinates kept, goal
//! configurations then being sampled by projection (coordinates of bodies that are neither
//! robots nor objects start at their initial values). Conventions: rad, m, quaternions
//! (x, y, z, w).

use crate::artifact::Artifact;
use crate::graph::{ConstraintGraph, StateId};
use crate::model::{configuration_from_named, Model};

use crate::planner::{
    plan_with_contexts, ConfigurationSpace, Goal, LeafProjector, Plan, PlanFailure, PlanGraph,
    PlanReport, PlannerSettings, PlanningProblem, SystemContext,
};

/// Plans the artifact's problem; same seed, same plan (byte for byte as JSON).
pub fn plan(
    model: &Model,
    graph: &ConstraintGraph,
    artifact: &Artifact,
    settings: &PlannerSettings,
    seed: u64,
) -> Result<Plan, PlanFailure> {
    plan_artifact(model, graph, artifact, settings, seed).map(|r| r.plan)
}

/// [`plan`], returning the search and optimisation figures too.
pub fn plan_artifact(
    model: &Model,
    graph: &ConstraintGraph,
    artifact: &Artifact,
    settings: &PlannerSettings,
    seed: u64,
) -> Result<PlanReport, PlanFailure> {
    let q_init = initial_configuration(model, artifact)?;
    let mut contexts = search_contexts(model, artifact, graph, &q_init, settings)?;
    let plan_graph = PlanGraph::from_constraint_graph(graph);
    let (problem, settled) = planning_problem(&mut contexts[0], graph, artifact, &q_init)?;
    let planned = plan_with_contexts(&mut contexts, &plan_graph, &problem, settings, seed);
    let not_built = contexts[0].build_failures();
    match planned {
        Ok(mut report) => {
            report.settled = settled;
            report.diagnostics.not_built = not_built;
            Ok(report)
        }
        Err(PlanFailure::NotFound { mut diagnostics }) => {
            diagnostics.not_built = not_built;
            Err(PlanFailure::NotFound { diagnostics })
        }
        Err(e) => Err(e),
    }
}

/// The contexts a search runs on: [`PlannerSettings::search_threads`] of them (at least
/// one), built alike at `q_init`, so that the plan is the same on any number.
pub fn search_contexts<'m>(
    model: &'m Model,
    artifact: &Artifact,
    graph: &ConstraintGraph,
    q_init: &[f64],
    settings: &PlannerSettings,
) -> Result<Vec<SystemContext<'m>>, PlanFailure> {
    (0..settings.search_threads.max(1))
        .map(|_| SystemContext::new(model, artifact, graph, q_init, settings))
        .collect()
}

/// The initial configuration of the artifact's problem.
pub fn initial_configuration(model: &Model, artifact: &Artifact) -> Result<Vec<f64>, PlanFailure> {
    let mut q = vec![0.0; model.nq()];
    let init = &artifact.problem.initial;
    configuration_from_named(model, &init.joints, &init.poses, &mut q)
        .map_err(|source| PlanFailure::Problem { source })?;
    Ok(q)
}

/// The most constrained non-waypoint state `q` satisfies.
pub fn state_of(
    ctx: &mut impl LeafProjector,
    graph: &ConstraintGraph,
    q: &[f64],
) -> Option<StateId> {
    let mut best: Option<(usize, StateId)> = None;
    for (id, s) in graph.states() {
        if s.is_waypoint || !ctx.satisfies_state(id, q) {
            continue;
        }
        if best.is_none_or(|(n, _)| s.constraints.len() > n) {
            best = Some((s.constraints.len(), id));
        }
    }
    best.map(|(_, id)| id)
}

/// A start configuration projected onto the state it was nearest to.
#[derive(Clone, Debug, PartialEq)]
pub struct Settled {
    /// The state.
    pub state: StateId,
    /// The projected configuration.
    pub q: Vec<f64>,
    /// Configuration-space distance from the given configuration to `q`.
    pub distance: f64,
}

/// Projects `q`, which satisfies no state, onto the non-waypoint state nearest to it: the
/// projection that moves it least, within `max_distance` (ties go to the more constrained
/// state). `None` when no state is that near. (A projection of the whole configuration onto
/// a state's constraints, not the resting of an object's face on a support of
/// `crate::exec::rest_on_support`.)
pub fn project_onto_nearest_state(
    ctx: &mut SystemContext<'_>,
    graph: &ConstraintGraph,
    q: &[f64],
    max_distance: f64,
) -> Option<Settled> {
    let mut best: Option<(Settled, usize)> = None;
    let mut q_proj = q.to_vec();
    for (id, s) in graph.states() {
        if s.is_waypoint {
            continue;
        }
        q_proj.copy_from_slice(q);
        if !ctx.project_state(id, &[], &mut q_proj) {
            continue;
        }
        let d = ctx.distance(q, &q_proj);
        if d > max_distance {
            continue;
        }
        let n = s.constraints.len();
        let better = match &best {
            None => true,
            Some((b, bn)) => d < b.distance - 1e-12 || (d <= b.distance + 1e-12 && n > *bn),
        };
        if better {
            best = Some((
                Settled {
                    state: id,
                    q: q_proj.clone(),
                    distance: d,
                },
                n,
            ));
        }
    }
    best.map(|(s, _)| s)
}

/// The most constrained state `q` satisfies, else `q` settled onto the nearest state
/// within the settle distance.
fn state_or_nearest(
    ctx: &mut SystemContext<'_>,
    graph: &ConstraintGraph,
    q: &[f64],
) -> Result<(StateId, Option<Settled>), PlanFailure> {
    match state_of(ctx, graph, q) {
        Some(s) => Ok((s, None)),
        None => {
            let s = project_onto_nearest_state(ctx, graph, q, ctx.settle_distance())
                .ok_or(PlanFailure::NoState { what: "initial" })?;
            Ok((s.state, Some(s)))
        }
    }
}

/// The problem's own start `q` (its initial configuration) on its initial state: the state
/// the artifact names, `q` kept when it satisfies it, else projected onto it (however far:
/// the held objects go into their grippers); without a named state, the most constrained
/// state `q` satisfies, else `q` settled onto the nearest state within the settle distance.
pub fn settle_start(
    ctx: &mut SystemContext<'_>,
    graph: &ConstraintGraph,
    artifact: &Artifact,
    q: &[f64],
) -> Result<(StateId, Option<Settled>), PlanFailure> {
    let Some(name) = &artifact.problem.initial_state else {
        return state_or_nearest(ctx, graph, q);
    };
    let state = graph
        .state_by_name(name)
        .ok_or_else(|| PlanFailure::UnknownState { name: name.clone() })?;
    if ctx.satisfies_state(state, q) {
        return Ok((state, None));
    }
    let mut q_proj = q.to_vec();
    if !ctx.project_state(state, &[], &mut q_proj) {
        return Err(PlanFailure::InitialStateUnreachable {
            state: name.clone(),
        });
    }
    let distance = ctx.distance(q, &q_proj);
    Ok((
        state,
        Some(Settled {
            state,
            q: q_proj,
            distance,
        }),
    ))
}

/// The planning problem of the artifact, and the settling of its start when it needed one.
pub fn planning_problem(
    ctx: &mut SystemContext<'_>,
    graph: &ConstraintGraph,
    artifact: &Artifact,
    q_given: &[f64],
) -> Result<(PlanningProblem, Option<Settled>), PlanFailure> {
    let model = ctx.model();
    // The problem's own start: settled onto its state, it is the same across re-plans from
    // anywhere, since it depends on the problem only.
    let nominal = initial_configuration(model, artifact)?;
    // A named initial state is that of the problem's own start; a re-plan from elsewhere
    // starts in the state its configuration satisfies.
    let (init_state, settled) = if nominal.as_slice() == q_given {
        settle_start(ctx, graph, artifact, q_given)?
    } else {
        state_or_nearest(ctx, graph, q_given)?
    };
    let q_init: &[f64] = settled.as_ref().map_or(q_given, |s| &s.q);
    let goal_def = &artifact.problem.goal;
    let mut given = vec![false; model.nq()];
    let mut q_goal = q_init.to_vec();
    configuration_from_named(model, &goal_def.joints, &goal_def.poses, &mut q_goal)
        .map_err(|source| PlanFailure::Problem { source })?;
    // Every object the goal moves is held on the way: the shortest state sequence the plan
    // is compared with passes through a state holding it. (A body no gripper holds, such as
    // a humanoid's base, moves by other means.)
    let must_visit: Vec<Vec<StateId>> = moved_objects(model, artifact, q_init, &q_goal)
        .map(|body| states_holding(artifact, graph, body))
        .filter(|states| !states.is_empty())
        .collect();
    for (name, _) in &goal_def.joints {
        if let Some(j) = model.joint_id(name) {
            given[model.joint(j).idx_q] = true;
        }
    }
    for (body, _) in &goal_def.poses {
        let root = model
            .body_id(body)
            .and_then(|b| model.body(b).root_joint)
            .ok_or_else(|| PlanFailure::UnknownJoint { name: body.clone() })?;
        let j = model.joint(root);
        for g in &mut given[j.idx_q..j.idx_q + j.nq] {
            *g = true;
        }
    }
    // The settled nominal start is needed by goal values equal to the start's, and by a
    // partial goal without a named state.
    let needed = given
        .iter()
        .zip(&q_goal)
        .zip(&nominal)
        .any(|((&g, a), b)| g && a == b)
        || (artifact.problem.goal_state.is_none() && !given.iter().all(|&g| g));
    let nominal_settled = if !needed {
        None
    } else if nominal.as_slice() == q_given {
        Some((init_state, settled.as_ref().map(|s| s.q.clone())))
    } else {
        settle_start(ctx, graph, artifact, &nominal)
            .ok()
            .map(|(state, s)| (state, s.map(|s| s.q)))
    };
    // "Back to the start posture": a goal value equal to the problem's initial one takes the
    // value of that settled start.
    if let Some((_, Some(reference))) = &nominal_settled {
        for k in 0..model.nq() {
            if given[k] && q_goal[k] == nominal[k] {
                q_goal[k] = reference[k];
            }
        }
    }
    let named_state = match &artifact.problem.goal_state {
        Some(name) => Some(
            graph
                .state_by_name(name)
                .ok_or_else(|| PlanFailure::UnknownState { name: name.clone() })?,
        ),
        None => None,
    };
    let goal = if given.iter().all(|&g| g) {
        let state = match named_state {
            Some(s) => s,
            None => state_of(ctx, graph, &q_goal).ok_or(PlanFailure::NoState { what: "goal" })?,
        };
        Goal::Configuration { q: q_goal, state }
    } else {
        let values = (0..model.nq())
            .filter(|&k| given[k])
            .map(|k| (k, q_goal[k]))
            .collect();
        // Robots start their goal samples at random; objects and the environment at their
        // initial poses (an object the goal does not name most likely stays where it is;
        // a random pose of each of many objects made every projection fail).
        let movable: Vec<&str> = artifact.grippers.iter().map(|g| g.robot.as_str()).collect();
        let mut guesses = Vec::new();
        for b in model.bodies() {
            if movable.contains(&b.name.as_str()) {
                continue;
            }
            for k in b.q_range.clone() {
                if !given[k] {
                    guesses.push((k, q_init[k]));
                }
            }
        }
        // A partial goal lies in the state the problem starts in (not the state a re-plan
        // starts from: a re-plan while holding the box still ends with the box put down).
        Goal::Partial {
            state: named_state
                .or(nominal_settled.map(|(state, _)| state))
                .unwrap_or(init_state),
            values,
            guesses,
            tolerance: ctx.goal_tolerance(),
            frees_objects: (artifact.handles.iter()).all(|h| {
                !artifact
                    .problem
                    .goal
                    .poses
                    .iter()
                    .any(|(b, _)| *b == h.object)
            }),
        }
    };
    Ok((
        PlanningProblem {
            q_init: q_init.to_vec(),
            init_state,
            goal,
            must_visit,
        },
        settled,
    ))
}

/// The objects the goal places elsewhere than `q_init` has them (their root joint's
/// configuration distance over 1e-3, m and rad), in the goal's order.
fn moved_objects<'a>(
    model: &'a Model,
    artifact: &'a Artifact,
    q_init: &'a [f64],
    q_goal: &'a [f64],
) -> impl Iterator<Item = &'a str> + 'a {
    (artifact.problem.goal.poses.iter()).filter_map(move |(body, _)| {
        let root = model.body(model.body_id(body)?).root_joint?;
        let j = model.joint(root);
        let r = j.idx_q..j.idx_q + j.nq;
        let d2 = (j.kind.space()).squared_distance(&q_init[r.clone()], &q_goal[r], None);
        (d2 > 1e-6).then_some(body.as_str())
    })
}

/// The non-waypoint states in which a gripper holds `body`.
fn states_holding(artifact: &Artifact, graph: &ConstraintGraph, body: &str) -> Vec<StateId> {
    (graph.states())
        .filter(|(_, s)| !s.is_waypoint)
        .filter(|(_, s)| {
            (s.grasps.iter().flatten())
                .any(|h| (artifact.handles.get(h.index())).is_some_and(|h| h.object == body))
        })
        .map(|(id, _)| id)
        .collect()
}
