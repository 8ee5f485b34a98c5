//! HPP's benchmark problems (`benches/hpp-suite/`, written from hpp_benchmark's 2024/11-28
//! scripts) check and compile unmodified, and their graphs have the counts HPP's factory
//! gives for the same grippers, handles, contacts and rules; beyond the counts, the whole
//! graph equals HPP's (`<problem>/hpp-graph.json`, written by `hpp_graphs.py` with HPP
//! 9.0.2's factory): state names and constraints, transitions, waypoints, weights.

mod pypi_models;

use std::path::PathBuf;

use agimus_compiler::graph_file::{describe, diff, read_description};
use agimus_compiler::{compile, spec, CompileOptions};

fn task(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../benches/hpp-suite")
        .join(name)
        .join("task.yaml")
}

/// Problem `name` compiled into an artifact, with the runtime's model and graph of it;
/// `None` when the PyPI models are missing (a panic under `CI=true`).
fn runtime_problem(
    name: &str,
) -> Option<(
    agimus_runtime::artifact::Artifact,
    agimus_runtime::model::Model,
    agimus_runtime::graph::ConstraintGraph,
)> {
    use agimus_runtime::model::PackageResolver;

    let share = pypi_models::share()?;
    let options = pypi_models::options(&share);
    let (validated, _) = spec::load(&task(name), &options).expect("checks");
    let compiled = compile(&validated, &CompileOptions::default()).expect("compiles");
    let artifact = agimus_compiler::emit::to_artifact(&compiled).expect("emits");
    let resolver = (options.package_paths.iter()).fold(PackageResolver::new(), |r, p| {
        r.with_package_path(p.clone())
    });
    let model = agimus_runtime::artifact::build_model(&artifact, &resolver).expect("model");
    let graph = agimus_runtime::graph::ConstraintGraph::from_artifact(&artifact).expect("graph");
    Some((artifact, model, graph))
}

/// (grasp states, waypoint states, transitions) of the compiled problem, with its warnings.
fn counts(name: &str) -> Option<((usize, usize, usize), Vec<String>)> {
    let share = pypi_models::share()?;
    let (validated, warnings) = match spec::load(&task(name), &pypi_models::options(&share)) {
        Ok(ok) => ok,
        Err(diagnostics) => panic!(
            "{name} does not check:\n{}",
            spec::render_plain(&diagnostics)
        ),
    };
    let compiled = compile(&validated, &CompileOptions::default())
        .unwrap_or_else(|e| panic!("{name} does not compile: {e}"));
    let d = describe(name, &compiled.graph);
    let hpp_path = task(name).with_file_name("hpp-graph.json");
    let hpp = read_description(&std::fs::read_to_string(&hpp_path).expect("hpp-graph.json"))
        .expect("HPP's graph export");
    let difference = diff(&hpp, &d);
    assert!(
        difference.is_empty(),
        "{name} differs from HPP's graph:\n{difference}"
    );
    Some((
        (
            d.counts.grasp_states,
            d.counts.waypoint_states,
            d.counts.transitions,
        ),
        warnings.iter().map(|w| w.message.clone()).collect(),
    ))
}

#[test]
fn ur3_spheres() {
    let Some((c, warnings)) = counts("ur3-spheres") else {
        return;
    };
    // hpp-environments' ground: its collision box's top is 1 cm under its visual top.
    assert_off_geometry(&warnings, &[("ground/top", 10.0)]);
    assert_eq!(c, UR3_SPHERES);
}

#[test]
fn baxter_manipulation_boxes() {
    let Some((c, warnings)) = counts("baxter-manipulation-boxes") else {
        return;
    };
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(c, BAXTER_BOXES);
}

#[test]
fn pr2_manipulation_two_hand() {
    let Some((c, warnings)) = counts("pr2-manipulation-two-hand") else {
        return;
    };
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(c, PR2_TWO_HAND);
}

#[test]
fn construction_set() {
    let Some((c, warnings)) = counts("construction-set") else {
        return;
    };
    // HPP places the objects at z = 0.025 whatever their size, over that ground.
    assert_off_geometry(
        &warnings,
        &[
            ("sphere0/bottom", 5.0),
            ("sphere1/bottom", 5.0),
            ("cylinder0/bottom", 20.0),
            ("cylinder1/bottom", 20.0),
            ("ground/top", 10.0),
        ],
    );
    assert_eq!(c, CONSTRUCTION_SET);
}

/// The warnings are exactly: each contact lies off its link's collision geometry by the
/// gap given (mm).
fn assert_off_geometry(warnings: &[String], expected: &[(&str, f64)]) {
    let wanted: Vec<String> = expected
        .iter()
        .map(|(contact, mm)| format!("contact `{contact}` lies {mm:.1} mm off the collision"))
        .collect();
    assert_eq!(warnings.len(), wanted.len(), "{warnings:?}");
    for w in &wanted {
        assert!(
            warnings.iter().any(|m| m.starts_with(w)),
            "{w} in {warnings:?}"
        );
    }
}

// (grasp states, waypoint states, transitions) of HPP's factory on the same inputs.
const UR3_SPHERES: (usize, usize, usize) = (3, 6, 31);
const BAXTER_BOXES: (usize, usize, usize) = (7, 24, 103);
const PR2_TWO_HAND: (usize, usize, usize) = (7, 16, 71);
const CONSTRUCTION_SET: (usize, usize, usize) = (9, 19, 111);

/// ur3-spheres plans: its handles leave the rotation about x free, so every grasp leaf is
/// one of a continuum and the trees from start and goal meet only through the level-set
/// transitions' leaves (without them, thousands of nodes in components that never connect).
/// The plan found swaps the spheres: it ends in the goal state with both at their goals.
#[test]
fn ur3_spheres_plans() {
    use agimus_runtime::planner::{plan_artifact, PlannerSettings};

    let Some((artifact, model, graph)) = runtime_problem("ur3-spheres") else {
        return;
    };
    let mut settings = PlannerSettings::for_artifact(&artifact.planner);
    // Seed 0 needs 105 iterations; the budget leaves room without making a miss slow.
    settings.max_iterations = 600;
    settings.time_budget = std::time::Duration::from_secs(600);
    let report = plan_artifact(&model, &graph, &artifact, &settings, 0)
        .unwrap_or_else(|e| panic!("ur3-spheres is not planned: {e}"));
    let plan = &report.plan;
    let last = plan.segments.last().expect("segments");
    assert_eq!(
        last.to_state, "free",
        "the plan ends with both spheres placed"
    );
    let q = &last.samples.last().expect("samples").q;
    let pose = |body: &str| {
        let b = model.body_id(body).expect("sphere");
        let j = model.joint(model.body(b).root_joint.expect("free flyer"));
        q[j.idx_q..j.idx_q + 3].to_vec()
    };
    for (body, x) in [("sphere0", 0.3), ("sphere1", 0.2)] {
        let p = pose(body);
        assert!(
            (p[0] - x).abs() < 1e-3 && p[1].abs() < 1e-3 && (p[2] - 0.02).abs() < 1e-3,
            "{body} ends at {p:?}, not at x = {x}"
        );
    }
}

/// construction-set plans: its goal names the magnets' grasps and the arms' posture, no
/// object pose, so the search walks the assembly's state sequence and makes its goal
/// configuration where the walk put the assembly down. The plan ends with both spheres on
/// the cylinder's magnets and both arms at their posture.
#[test]
fn construction_set_plans_by_walking_its_state_sequence() {
    use agimus_runtime::planner::{plan_artifact, PlannerSettings, SearchStage};

    let Some((artifact, model, graph)) = runtime_problem("construction-set") else {
        return;
    };
    let mut settings = PlannerSettings::for_artifact(&artifact.planner);
    settings.time_budget = std::time::Duration::from_secs(120);
    let report = plan_artifact(&model, &graph, &artifact, &settings, 0)
        .unwrap_or_else(|e| panic!("construction-set is not planned: {e}"));
    let statistics = &report.plan.statistics;
    assert_eq!(statistics.solved_by, SearchStage::SequenceWalk);
    let last = report.plan.segments.last().expect("segments");
    assert_eq!(
        last.to_state,
        "cylinder0/magnet0 grasps sphere0/magnet : cylinder0/magnet1 grasps sphere1/magnet"
    );
    let q = &last.samples.last().expect("samples").q;
    for (joint, value) in &artifact.problem.goal.joints {
        let j = model.joint(model.joint_id(joint).expect("a goal joint"));
        assert!(
            (q[j.idx_q] - value).abs() < 1e-6,
            "{joint} ends at {}",
            q[j.idx_q]
        );
    }
}

/// construction-set executes in the kinematic world: the spheres, held by the magnets of a
/// cylinder that an arm carries, move with it. Both the estimate (a sphere placed from its
/// carrier's believed pose) and the controller's Jacobians (a sphere's columns folded into
/// the cylinder's, then into the arm's) follow the chain of carriers; without that the
/// controller corrected errors it could not change and r0's retreat timed out (4 of 20
/// seeds succeeded).
#[test]
fn construction_set_runs_in_the_kinematic_world() {
    use agimus_runtime::exec::system::{run_artifact, RunOptions, WorldKind};
    use agimus_runtime::exec::NoObserver;
    use agimus_runtime::planner::PlannerSettings;

    let Some((artifact, model, _)) = runtime_problem("construction-set") else {
        return;
    };
    for seed in [0, 1] {
        let options = RunOptions {
            seed,
            world_kind: WorldKind::Kinematic,
            planner: PlannerSettings::for_artifact(&artifact.planner),
            ..RunOptions::default()
        };
        let model = std::sync::Arc::new(model.clone());
        let report = run_artifact(&artifact, model, &options, &mut NoObserver).expect("set-up");
        assert!(
            report.success,
            "seed {seed}: {:?} {:?}",
            report.stopped, report.failures
        );
        assert_eq!(report.replans, 0, "seed {seed}: {:?}", report.failures);
    }
}

/// The search's threads change its speed, never its plan: Baxter's validators, one per
/// thread, answer alike whatever paths each checked before (seed 7 told them apart when
/// the distance bounds were warm-started from the previous path).
#[test]
fn baxter_plans_alike_on_one_thread_and_on_two() {
    use agimus_runtime::planner::{plan_artifact, PlannerSettings};

    let Some((artifact, model, graph)) = runtime_problem("baxter-manipulation-boxes") else {
        return;
    };
    let plan = |threads| {
        let settings = PlannerSettings {
            search_threads: threads,
            ..PlannerSettings::for_artifact(&artifact.planner)
        };
        plan_artifact(&model, &graph, &artifact, &settings, 7)
            .unwrap_or_else(|e| panic!("baxter is not planned: {e}"))
            .plan
            .to_json()
    };
    assert_eq!(plan(1), plan(2));
}

/// pr2-manipulation-two-hand starts on `free`: the box's SRDF contact `box_surface` is two
/// opposite faces (x = -0.015 and x = +0.015), and the box starts with its -x face up, so
/// only the +x face (`box_surface_1`) can rest on the table. `use_contacts: [box_surface]`
/// selects both polygons, as HPP's contact of that name is both; the start is 14.9 mm above
/// the table (box centre at 0.76, face at 0.745, table top at 0.730, margin 0.1 mm) and is
/// settled onto `free`.
#[test]
fn pr2_two_hand_starts_on_free() {
    use agimus_runtime::planner::{
        initial_configuration, planning_problem, PlannerSettings, SystemContext,
    };

    let Some((artifact, model, graph)) = runtime_problem("pr2-manipulation-two-hand") else {
        return;
    };
    let box_contacts: Vec<&str> = (artifact.contacts.iter())
        .filter(|c| c.owner == "box")
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(box_contacts, ["box/box_surface", "box/box_surface_1"]);
    let settings = PlannerSettings::for_artifact(&artifact.planner);
    let q = initial_configuration(&model, &artifact).expect("initial configuration");
    let mut ctx = SystemContext::new(&model, &artifact, &graph, &q, &settings).expect("context");
    let (problem, settled) = planning_problem(&mut ctx, &graph, &artifact, &q)
        .unwrap_or_else(|e| panic!("pr2-manipulation-two-hand does not start: {e}"));
    assert_eq!(graph.state(problem.init_state).name, "free");
    let settled = settled.expect("the box starts above the table");
    assert!(
        (settled.distance - 0.0149).abs() < 1e-3,
        "settled {} from the start",
        settled.distance
    );
}
