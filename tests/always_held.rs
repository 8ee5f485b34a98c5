//! A task whose robot always holds something (`tests/in/dual-arm-always-held.yaml`: the
//! rules refuse `free`, the left arm starts holding the bar, the goal is the right arm
//! holding it alone) plans a hand-over in the air and runs to its goal with `agimus run`, in
//! the kinematic and the physical world: both start with the bar in the left gripper.

mod cli_common;
mod plan_common;

use std::path::Path;
use std::time::Duration;

use agimus_runtime::planner::{plan_artifact, PlanFailure, PlannerSettings};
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
