//! A task whose robot always holds something (`tests/in/dual-arm-always-held.yaml`: the
//! rules refuse `free`, the left arm starts holding the bar, the goal is the right arm
//! holding it alone) plans a hand-over in the air and runs to its goal with `agimus run`, in
//! the kinematic and the physical world: both start with the bar in the left gripper.

mod cli_common;
mod plan_common;

use std::path::Path;
use std::time::Duration;

use agimus_runtime::math::Pose;
use agimus_runtime::planner::{
    initial_configuration, plan_artifact, settle_start, PlanFailure, PlannerSettings, SystemContext,
};
use cli_common::{agimus, root, scratch_in, text};
use plan_common::{check_plan, task};

const TASK: &str = "tests/in/dual-arm-always-held.yaml";
const START: &str = "left_arm/gripper grasps bar/left_end";
const GOAL: &str = "right_arm/gripper grasps bar/right_end";

#[test]
fn the_bar_is_handed_over_without_being_put_down() {
    let ex = task(&root().join(TASK));
    let s = PlannerSettings {
        time_budget: Duration::from_secs(60),
        max_iterations: usize::MAX,
        ..PlannerSettings::default()
    };
    let report = match plan_artifact(&ex.model, &ex.graph, &ex.artifact, &s, 1) {
        Ok(r) => r,
        Err(PlanFailure::NotFound { diagnostics }) => panic!("not solved\n{diagnostics}"),
        Err(e) => panic!("{e}"),
    };
    // The start was projected onto the initial state: the bar moved into the left gripper.
    let settled = report.settled.as_ref().expect("the start is projected");
    assert_eq!(ex.graph.state(settled.state).name, START);
    let plan = &report.plan;
    check_plan(&ex, plan, &s);
    assert_eq!(plan.segments[0].from_state, START);
    assert_eq!(plan.segments.last().unwrap().to_state, GOAL);
    // Every state on the way, waypoints included, holds the bar; it goes through a
    // two-hand state.
    for seg in &plan.segments {
        for name in [&seg.from_state, &seg.to_state] {
            let state = ex.graph.state(ex.graph.state_by_name(name).unwrap());
            assert!(state.grasps.iter().any(Option::is_some), "{name}");
        }
    }
    eprintln!(
        "{}",
        plan.segments
            .iter()
            .map(|s| s.transition.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert!(plan.segments.iter().any(|seg| seg.to_state.contains(" : ")));
}

#[test]
fn a_start_already_on_the_initial_state_is_kept_as_is() {
    let ex = task(&root().join(TASK));
    let settings = PlannerSettings::default();
    let q0 = initial_configuration(&ex.model, &ex.artifact).unwrap();
    let mut ctx = SystemContext::new(&ex.model, &ex.artifact, &ex.graph, &q0, &settings).unwrap();
    let (state, settled) = settle_start(&mut ctx, &ex.graph, &ex.artifact, &q0).unwrap();
    assert_eq!(ex.graph.state(state).name, START);
    // The task gives the bar 0.3 m above the table, away from the gripper: projected.
    let settled = settled.expect("the start is projected onto the initial state");
    assert!(settled.distance > 0.01, "{}", settled.distance);
    // The projection written back as the problem's start is kept as is.
    let mut artifact = ex.artifact.clone();
    let initial = &mut artifact.problem.initial;
    for (name, value) in &mut initial.joints {
        let j = ex.model.joint_id(name).unwrap();
        *value = settled.q[ex.model.joint(j).idx_q];
    }
    let bar = ex.model.body_id("bar").unwrap();
    let root = ex.model.joint(ex.model.body(bar).root_joint.unwrap()).idx_q;
    let q = &settled.q[root..root + 7];
    initial.poses = vec![(
        "bar".to_owned(),
        Pose {
            xyz: [q[0], q[1], q[2]],
            quat_xyzw: [q[3], q[4], q[5], q[6]],
        },
    )];
    let q1 = initial_configuration(&ex.model, &artifact).unwrap();
    let mut ctx = SystemContext::new(&ex.model, &artifact, &ex.graph, &q1, &settings).unwrap();
    let (state, settled) = settle_start(&mut ctx, &ex.graph, &artifact, &q1).unwrap();
    assert_eq!(ex.graph.state(state).name, START);
    assert!(settled.is_none(), "{settled:?}");
}

fn run(world: &str) -> serde_json::Value {
    let dir = scratch_in("always-held", world);
    let out = agimus(&[
        "run",
        TASK,
        "-o",
        dir.to_str().unwrap(),
        "-q",
        "--seed",
        "1",
        "--world",
        world,
        "--format",
        "json",
    ]);
    let report: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|_| panic!("{}\n{}", text(&out.stdout), text(&out.stderr)));
    assert!(out.status.success(), "{report:#}\n{}", text(&out.stderr));
    assert_eq!(report["success"], true, "{report:#}");
    // The supervisor's first estimate sees the bar in the left gripper (the world started
    // with that grip closed), the left gripper never had to close on it first, and nothing
    // was dropped.
    assert_eq!(report["estimates"][0]["state"], START, "{report:#}");
    let grasps = report["grasps"].as_array().unwrap();
    assert_eq!(grasps[0]["gripper"], "right_arm/gripper", "{report:#}");
    assert_eq!(
        report["failures"].as_array().unwrap().len(),
        0,
        "{report:#}"
    );
    assert_eq!(report["replans"], 0, "{report:#}");
    check_outputs(&dir);
    report
}

fn check_outputs(dir: &Path) {
    let plan: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("plan.json")).unwrap()).unwrap();
    let segments = plan["segments"].as_array().unwrap();
    assert_eq!(segments[0]["from_state"], START);
    assert_eq!(segments.last().unwrap()["to_state"], GOAL);
}

#[test]
fn run_in_the_kinematic_world_starts_holding_and_reaches_the_goal() {
    let report = run("kinematic");
    assert_eq!(report["execution"]["world"], "kinematic", "{report:#}");
}

#[test]
fn run_in_the_physical_world_starts_holding_and_reaches_the_goal() {
    let report = run("physical");
    assert_eq!(report["execution"]["world"], "physical", "{report:#}");
}
