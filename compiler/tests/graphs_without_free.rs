//! Graphs without `free`: rules that refuse the state where nothing is held leave it out, as
//! HPP's factory does. `tests/in/dual-arm-always-held.yaml` (two UR5 arms, a bar always
//! held by one hand or both) compiles to HPP's own graph for the same input
//! (`dual-arm-always-held.hpp-graph.json`, written by `benches/hpp-suite/hpp_graphs.py`'s
//! `dual_arm_always_held` with HPP 9.0.2's factory), and its artifact starts in the
//! initial grasp state it names.

use std::path::PathBuf;

use agimus_compiler::emit::to_artifact;
use agimus_compiler::graph_file::{describe, diff, read_description};
use agimus_compiler::{compile, spec, CompileOptions};

fn input(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/in")
        .join(name)
}

fn compiled() -> agimus_compiler::emit::Compiled {
    let (task, warnings) = match spec::load(
        &input("dual-arm-always-held.yaml"),
        &spec::LoadOptions::default(),
    ) {
        Ok(ok) => ok,
        Err(d) => panic!("does not check:\n{}", spec::render_plain(&d)),
    };
    assert!(warnings.is_empty(), "{}", spec::render_plain(&warnings));
    compile(&task, &CompileOptions::default()).expect("compiles")
}

#[test]
fn graph_equals_hpps_without_free() {
    let c = compiled();
    let ours = describe("dual-arm-always-held", &c.graph);
    let text =
        std::fs::read_to_string(input("dual-arm-always-held.hpp-graph.json")).expect("HPP's graph");
    let hpp = read_description(&text).expect("HPP's graph export");
    let difference = diff(&hpp, &ours);
    assert!(
        difference.is_empty(),
        "differs from HPP's graph:\n{difference}"
    );
    // 6 grasp states (one or two hands on the bar), 4 pregrasp waypoints, 30 transitions.
    assert_eq!(
        (
            ours.counts.grasp_states,
            ours.counts.waypoint_states,
            ours.counts.transitions
        ),
        (6, 4, 30)
    );
    assert!(c.graph.find_state("free").is_none());
    // Kept vectors fewest grasps first: the four one-hand states, then the two two-hand ones.
    let order: Vec<&str> = c
        .graph
        .grasp_states
        .iter()
        .map(|s| c.graph.state_name(s.state))
        .collect();
    assert_eq!(
        order,
        [
            "left_arm/gripper grasps bar/left_end",
            "left_arm/gripper grasps bar/right_end",
            "right_arm/gripper grasps bar/left_end",
            "right_arm/gripper grasps bar/right_end",
            "left_arm/gripper grasps bar/left_end : right_arm/gripper grasps bar/right_end",
            "left_arm/gripper grasps bar/right_end : right_arm/gripper grasps bar/left_end",
        ]
    );
    // `free` is counted as refused by the first rule.
    assert_eq!(c.summary.rules[0].removed, 1);
    assert_eq!(c.summary.vectors_considered, 7);
}

#[test]
fn artifact_names_the_initial_and_goal_states() {
    let artifact = to_artifact(&compiled()).expect("emits");
    assert_eq!(
        artifact.problem.initial_state.as_deref(),
        Some("left_arm/gripper grasps bar/left_end")
    );
    assert_eq!(
        artifact.problem.goal_state.as_deref(),
        Some("right_arm/gripper grasps bar/right_end")
    );
    // Through JSON and back.
    let text = serde_json::to_string(&artifact).unwrap();
    let back: agimus_runtime::artifact::Artifact = serde_json::from_str(&text).unwrap();
    assert_eq!(back.problem, artifact.problem);
}
