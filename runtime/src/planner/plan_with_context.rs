//! [`plan_with_context`]: search, shortcut, time parameterisation and plan output over any
//! [`PlanningContext`] (the real system or a mock one).
//!
//! One seed drives everything random ([`ChaCha8Rng::seed_from_u64`]): the search first, then
//! the shortcut, so that one seed gives one plan, byte for byte.

use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{
    manipulation_rrt, random_shortcut, remove_detours, time_parameterize, DetourReport,
    Diagnostics, ManipulationPath, Plan, PlanFailure, PlanGraph, PlanSample, PlanSegment,
    PlanStatistics, PlannerSettings, PlanningContext, PlanningProblem, ShortcutReport,
    TimingLimits, PLAN_FORMAT_VERSION,
};

/// A plan with the figures of how it was made.
#[derive(Clone, Debug)]
pub struct PlanReport {
    /// The plan.
    pub plan: Plan,
    /// The search's report.
    pub diagnostics: Diagnostics,
    /// The detours cut before the shortcut.
    pub detours: DetourReport,
    /// What the shortcut did.
    pub shortcut: ShortcutReport,
    /// The path before optimisation.
    pub raw_path: ManipulationPath,
    /// The optimised path (pieces merged per transition).
    pub path: ManipulationPath,
    /// Wall-clock time of the search.
    pub search_time: Duration,
    /// Wall-clock time of the detour cutting and the shortcut.
    pub shortcut_time: Duration,
    /// Wall-clock time of the time parameterisation.
    pub timing_time: Duration,
    /// How the start was settled onto its state, when it satisfied none
    /// (set by [`super::plan_artifact()`]).
    pub settled: Option<super::Settled>,
}

/// Plans `problem` on `graph` with `ctx`.
pub fn plan_with_context<C: PlanningContext + Send>(
    ctx: &mut C,
    graph: &PlanGraph,
    problem: &PlanningProblem,
    settings: &PlannerSettings,
    seed: u64,
) -> Result<PlanReport, PlanFailure> {
    plan_with_contexts(std::slice::from_mut(ctx), graph, problem, settings, seed)
}

/// [`plan_with_context`] with the search's extensions spread over `contexts`, one thread
/// each ([`manipulation_rrt`]); the first context also does everything else. Contexts
/// built alike give the plan of the first alone, byte for byte.
///
/// # Panics
/// When `contexts` is empty.
pub fn plan_with_contexts<C: PlanningContext + Send>(
    contexts: &mut [C],
    graph: &PlanGraph,
    problem: &PlanningProblem,
    settings: &PlannerSettings,
    seed: u64,
) -> Result<PlanReport, PlanFailure> {
    let ctx = &mut contexts[0];
    let nq = ctx.nq();
    if problem.q_init.len() != nq {
        return Err(PlanFailure::ConfigurationLength {
            what: "initial",
            expected: nq,
            found: problem.q_init.len(),
        });
    }
    if let super::Goal::Configuration { q, .. } = &problem.goal {
        if q.len() != nq {
            return Err(PlanFailure::ConfigurationLength {
                what: "goal",
                expected: nq,
                found: q.len(),
            });
        }
    }
    let goal_configuration = match &problem.goal {
        super::Goal::Configuration { q, state } => Some(("goal", *state, q)),
        super::Goal::Partial { .. } => None,
    };
    let initial = ("initial", problem.init_state, &problem.q_init);
    for (what, state, q) in std::iter::once(initial).chain(goal_configuration) {
        if let Err(pair) = ctx.validate_configuration(state, q) {
            return Err(PlanFailure::InCollision {
                what,
                pair: pair.map(|p| (p.first, p.second)),
            });
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let t0 = Instant::now();
    let found = manipulation_rrt(contexts, graph, problem, settings, &mut rng)
        .map_err(|diagnostics| PlanFailure::NotFound { diagnostics })?;
    let search_time = t0.elapsed();
    let ctx = &mut contexts[0];
    let raw_path = found.path.clone();
    let mut path = found.path;
    let t1 = Instant::now();
    let detours = remove_detours(ctx, graph, &mut path);
    let shortcut = random_shortcut(ctx, graph, &mut path, settings, &mut rng);
    let shortcut_time = t1.elapsed();
    let t2 = Instant::now();
    let statistics = PlanStatistics {
        iterations: found.diagnostics.iterations,
        roadmap_nodes: found.diagnostics.nodes,
        length_before_shortcut: shortcut.length_before,
        length_after_shortcut: shortcut.length_after,
        shortcuts_accepted: shortcut.accepted,
        detours_cut: detours.cuts,
        state_guidance: settings.state_guidance,
        sequence_walk: settings.walk_share(&problem.goal),
        solved_by: found.diagnostics.solved_by.unwrap_or_default(),
        state_sequence: state_sequence(graph, &path),
        shortest_state_sequence: (graph.shortest_state_sequence(
            problem.init_state,
            problem.goal.state(),
            &problem.must_visit,
        ))
        .unwrap_or_default()
        .into_iter()
        .map(|s| graph.state(s).name.clone())
        .collect(),
    };
    let plan = timed_plan(ctx, graph, &path, settings, seed, statistics);
    let timing_time = t2.elapsed();
    Ok(PlanReport {
        plan,
        diagnostics: found.diagnostics,
        detours,
        shortcut,
        raw_path,
        path,
        search_time,
        shortcut_time,
        timing_time,
        settled: None,
    })
}

/// Times each piece of `path` rest-to-rest and writes the plan with `statistics`.
pub fn timed_plan<C: PlanningContext>(
    ctx: &C,
    graph: &PlanGraph,
    path: &ManipulationPath,
    settings: &PlannerSettings,
    seed: u64,
    statistics: PlanStatistics,
) -> Plan {
    let nv = ctx.nv();
    let velocity: Vec<f64> = ctx
        .velocity_limits()
        .iter()
        .map(|&v| {
            let v = if v.is_finite() && v > 0.0 {
                v
            } else {
                settings.default_velocity_limit
            };
            v * settings.velocity_scale
        })
        .collect();
    let acceleration = vec![settings.acceleration_limit; nv];
    let limits = TimingLimits {
        velocity: &velocity,
        acceleration: &acceleration,
        grid_step: settings.timing_grid_step,
    };
    let mut segments = Vec::with_capacity(path.pieces.len());
    let mut t_start = 0.0;
    for piece in &path.pieces {
        let timed = time_parameterize(ctx, &piece.path, limits);
        let tr = graph.transition(piece.transition);
        let samples: Vec<PlanSample> = timed
            .points
            .points()
            .enumerate()
            .map(|(i, q)| PlanSample {
                t: t_start + timed.times[i],
                q: q.to_vec(),
                v: timed.velocities[i * nv..(i + 1) * nv].to_vec(),
            })
            .collect();
        let duration = timed.times.last().copied().unwrap_or(0.0);
        segments.push(PlanSegment {
            transition: tr.name.clone(),
            waypoint_transition: piece.parent.map(|p| graph.transition(p).name.clone()),
            controller: tr.controller.clone(),
            from_state: graph.state(tr.from).name.clone(),
            to_state: graph.state(tr.to).name.clone(),
            start_time_s: t_start,
            end_time_s: t_start + duration,
            length: piece.path.length(ctx),
            samples,
        });
        t_start += duration;
    }
    Plan {
        format_version: PLAN_FORMAT_VERSION,
        seed,
        nq: ctx.nq(),
        nv,
        q_names: Vec::new(),
        duration_s: t_start,
        statistics,
        segments,
    }
}

/// The non-waypoint states `path` passes through, a state once per stay.
fn state_sequence(graph: &PlanGraph, path: &ManipulationPath) -> Vec<String> {
    let mut sequence: Vec<String> = Vec::new();
    let states = (path.pieces.first())
        .map(|p| graph.transition(p.transition).from)
        .into_iter()
        .chain(
            path.pieces
                .iter()
                .map(|p| graph.transition(p.transition).to),
        );
    for s in states {
        let state = graph.state(s);
        if !state.is_waypoint && sequence.last() != Some(&state.name) {
            sequence.push(state.name.clone());
        }
    }
    sequence
}
