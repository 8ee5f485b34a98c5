//! End to end through the task files: `spec::load` of `examples/*/task.yaml`, compile,
//! artifact; insta snapshots of the summaries and of the Talos controllers, and the
//! artifact loads into the runtime graph.

#[path = "support/example_task.rs"]
mod example_task;

use agimus_compiler::emit::{artifact_json, to_artifact};
use agimus_compiler::{CompileOptions, Compiled};
use agimus_runtime::artifact::artifact_from_json;
use agimus_runtime::graph::ConstraintGraph;
use example_task::load_example;

fn compile_example(name: &str) -> Compiled {
    agimus_compiler::compile_ir(&load_example(name), &CompileOptions::default()).unwrap()
}

fn controllers_text(compiled: &Compiled) -> String {
    let mut out = String::new();
    for i in 0..compiled.graph.transitions.len() {
        let id = agimus_compiler::factory::TransitionId(i as u32);
        if let Some(c) = agimus_compiler::emit::controller_def_of(compiled, id) {
            out.push_str(&format!("{} [{:?}]\n", c.name, c.step));
            for level in &c.levels {
                let names: Vec<&str> = level.iter().map(|t| t.name.as_str()).collect();
                out.push_str(&format!("  > {}\n", names.join(", ")));
            }
        }
    }
    out
}

#[test]
fn examples_compile_and_load_in_the_runtime() {
    for name in ["ur5-pick-place", "talos-box-flip", "dual-arm-handover"] {
        let compiled = compile_example(name);
        let artifact = to_artifact(&compiled).unwrap();
        let text = artifact_json(&artifact).unwrap();
        let back = artifact_from_json(&text).unwrap();
        let graph = ConstraintGraph::from_artifact(&back).unwrap();
        assert_eq!(graph.state_count(), compiled.summary.states);
        // Every executable transition finds its controller by name.
        for (_, t) in graph.transitions() {
            if t.waypoints.is_empty() {
                assert!(
                    graph.controller_of_transition(&t.name).is_some(),
                    "{}",
                    t.name
                );
            }
        }
        insta::assert_snapshot!(format!("summary_{name}"), compiled.summary.to_string());
    }
}

#[test]
fn talos_example_matches_the_paper_counts_and_stacks() {
    let compiled = compile_example("talos-box-flip");
    assert_eq!(compiled.summary.grasp_states, 17);
    assert_eq!(compiled.summary.states, 57);
    assert_eq!(compiled.summary.transitions, 193);
    insta::assert_snapshot!("talos_box_flip_controllers", controllers_text(&compiled));
}

#[test]
fn the_ur5_cube_prefers_its_top_handle_by_weight_and_rests_on_any_face() {
    let compiled = compile_example("ur5-pick-place");
    let artifact = to_artifact(&compiled).unwrap();
    let box_def = artifact.objects.iter().find(|o| o.name == "box").unwrap();
    assert_eq!(box_def.contacts.len(), 6, "{:?}", box_def.contacts);
    assert_eq!(box_def.handles.len(), 6, "{:?}", box_def.handles);
    // One placement state per grasp of the box: the six faces add no state.
    assert_eq!(compiled.summary.grasp_states, 7);
    for t in &artifact.transitions {
        let expected = if t.weight < 0 {
            continue;
        } else if t.name.starts_with("Loop") {
            0
        } else if t.name.contains("box/handle |") {
            20
        } else {
            1
        };
        assert_eq!(t.weight, expected, "{}", t.name);
    }
    // `explain --state free`: the top handle's grasp is picked 20 times as often as each of
    // the five others, the loop only connects.
    let free = agimus_compiler::explain::explain_state(&compiled, "free").unwrap();
    let picks: Vec<(&str, i64)> = free
        .choices
        .iter()
        .map(|c| (c.transition.as_str(), c.weight))
        .collect();
    assert_eq!(picks.len(), 6, "{picks:?}");
    let top = free
        .choices
        .iter()
        .find(|c| c.transition == "ur5/gripper > box/handle | f")
        .unwrap();
    assert!((top.probability - 20.0 / 25.0).abs() < 1e-12, "{picks:?}");
    let total: f64 = free.choices.iter().map(|c| c.probability).sum();
    assert!((total - 1.0).abs() < 1e-12);
    assert!(free
        .to_string()
        .contains(" 80.0 %  weight  20  ur5/gripper > box/handle | f"));
}

#[test]
fn the_planner_draws_transitions_with_the_frequencies_explain_prints() {
    use agimus_runtime::planner::PlanGraph;
    use rand::SeedableRng;

    let mut ir = load_example("ur5-pick-place");
    // One grasp at weight 0 on top of the example's own weights: it must never be drawn.
    ir.settings
        .transition_weights
        .push(("ur5/gripper > box/handle_left \\| f".to_string(), 0));
    let compiled = agimus_compiler::compile_ir(&ir, &CompileOptions::default()).unwrap();
    let artifact = to_artifact(&compiled).unwrap();
    let constraint_graph = ConstraintGraph::from_artifact(&artifact).unwrap();
    let free = constraint_graph.state_by_name("free").unwrap();
    let graph = PlanGraph::from_constraint_graph(&constraint_graph);
    let report = agimus_compiler::explain::explain_state(&compiled, "free").unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let draws = 100_000;
    let mut counts = std::collections::HashMap::<String, usize>::new();
    for _ in 0..draws {
        let t = graph.draw_transition(free, &mut rng).expect("a transition");
        *counts.entry(graph.transition(t).name.clone()).or_default() += 1;
    }
    assert_eq!(
        counts.get("ur5/gripper > box/handle_left | f"),
        None,
        "{counts:?}"
    );
    assert!(!counts.keys().any(|n| n.starts_with("Loop")), "{counts:?}");
    for choice in &report.choices {
        let n = counts.get(&choice.transition).copied().unwrap_or(0) as f64;
        let p = choice.probability;
        // Binomial: within 5 standard deviations of the expected count.
        let sigma = (draws as f64 * p * (1.0 - p)).sqrt();
        assert!(
            (n - draws as f64 * p).abs() <= 5.0 * sigma + 1e-9,
            "{}: drawn {n} times, explain says p = {p}",
            choice.transition
        );
    }
    let top = &report
        .choices
        .iter()
        .find(|c| c.transition == "ur5/gripper > box/handle | f")
        .unwrap();
    assert!(
        (top.probability - 20.0 / 24.0).abs() < 1e-12,
        "{:?}",
        report.choices
    );
}
