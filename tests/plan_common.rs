//! Shared fixture of the end-to-end planner tests: compile an example task, build its
//! model and graph, and check plans against their constraints and collisions.

#![allow(dead_code)]

use std::path::Path;

use agimus_compiler::emit::to_artifact;
use agimus_compiler::spec::{load, LoadOptions};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::Artifact;
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::model::{Model, PackageResolver};
use agimus_runtime::planner::{
    initial_configuration, planning_problem, ConfigurationSpace, LeafProjector, Plan,
    PlannerSettings, SegmentValidator, SegmentValidity, SystemContext,
};

/// A compiled example.
pub struct Example {
    pub artifact: Artifact,
    pub model: Model,
    pub graph: ConstraintGraph,
}

/// Compiles `examples/<name>/task.yaml`.
pub fn example(name: &str) -> Example {
    task(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples")
            .join(name)
            .join("task.yaml"),
    )
}

/// Compiles the task file at `path`.
pub fn task(path: &Path) -> Example {
    let (task, _warnings) = match load(path, &LoadOptions::default()) {
        Ok(t) => t,
        Err(errors) => panic!("{}: {errors:?}", path.display()),
    };
    let compiled = compile(&task, &CompileOptions::default()).expect("compiles");
    from_compiled(&compiled)
}

/// The artifact, model and graph of a compiled task.
pub fn from_compiled(compiled: &agimus_compiler::Compiled) -> Example {
    let artifact = to_artifact(compiled).expect("emits");
    let model =
        agimus_runtime::artifact::build_model(&artifact, &PackageResolver::new()).expect("model");
    let graph = ConstraintGraph::from_artifact(&artifact).expect("graph");
    Example {
        artifact,
        model,
        graph,
    }
}

/// Largest residual allowed at plan samples (the projection threshold, with room for the
/// interpolated timing samples).
pub const RESIDUAL_TOLERANCE: f64 = 1e-3;

/// Checks a plan: it starts at the initial configuration, is a walk in the graph
/// (consecutive segments share their states and configurations), every sample lies on its
/// transition's leaf (residual of the leaf constraints, right-hand sides from the segment's
/// start), and every pair of consecutive samples is collision-free for the transition's
/// pair set (certified continuous check between samples).
pub fn check_plan(ex: &Example, plan: &Plan, settings: &PlannerSettings) {
    let q_init = initial_configuration(&ex.model, &ex.artifact).unwrap();
    let mut ctx =
        SystemContext::new(&ex.model, &ex.artifact, &ex.graph, &q_init, settings).expect("context");
    assert!(!plan.segments.is_empty());
    let first = &plan.segments[0];
    // The plan starts at the problem's start, settled onto its state when it lay on none
    // (however far when the problem names its initial state: held objects go into their
    // grippers).
    let (problem, settled) =
        planning_problem(&mut ctx, &ex.graph, &ex.artifact, &q_init).expect("problem");
    if let Some(s) = settled
        .as_ref()
        .filter(|_| ex.artifact.problem.initial_state.is_none())
    {
        assert!(s.distance <= settings.settle_distance);
        assert!(ctx.distance(&q_init, &problem.q_init) <= settings.settle_distance);
    }
    assert!(ctx.distance(&first.samples[0].q, &problem.q_init) < 1e-9);
    let mut worst = 0.0f64;
    for (i, seg) in plan.segments.iter().enumerate() {
        let t = ex
            .graph
            .transition_by_name(&seg.transition)
            .unwrap_or_else(|| panic!("unknown transition {}", seg.transition));
        let tr = ex.graph.transition(t);
        assert_eq!(ex.graph.state(tr.from).name, seg.from_state);
        assert_eq!(ex.graph.state(tr.to).name, seg.to_state);
        assert!(tr.weight >= 0 || seg.waypoint_transition.is_some());
        assert!(
            seg.controller.is_some(),
            "{} has no controller",
            seg.transition
        );
        if i > 0 {
            let prev = &plan.segments[i - 1];
            assert_eq!(
                prev.to_state, seg.from_state,
                "walk broken before {}",
                seg.transition
            );
            let d = ctx.distance(&prev.samples.last().unwrap().q, &seg.samples[0].q);
            assert!(d < 1e-9, "gap of {d} before {}", seg.transition);
        }
        let q_from = seg.samples[0].q.clone();
        for s in &seg.samples {
            let r = ctx.leaf_residual(t, &q_from, &s.q);
            worst = worst.max(r);
            assert!(
                r < RESIDUAL_TOLERANCE,
                "{}: residual {r} at t = {}",
                seg.transition,
                s.t
            );
        }
        for w in seg.samples.windows(2) {
            assert_eq!(
                ctx.validate_segment(t, &w[0].q, &w[1].q),
                SegmentValidity::Valid,
                "{} collides between t = {} and {}",
                seg.transition,
                w[0].t,
                w[1].t
            );
        }
    }
    eprintln!("worst leaf residual {worst:e}");
}
