//! `--prune auto` on the examples: on the Talos box flip without its hand-written rules it
//! must remove exactly the four states the paper's operator removed (both hands on one face
//! of the box) and arrive at the graph the rules give; nothing feasible is removed from the
//! UR5 example; the verdicts are reproducible under a seed.

#[path = "support/example_task.rs"]
mod example_task;

use agimus_compiler::factory::StateKind;
use agimus_compiler::ir::Validated;
use agimus_compiler::prune::{prune_auto, PruneSettings};
use agimus_compiler::{compile_ir, CompileOptions, Compiled};
use agimus_runtime::artifact::Feasibility;
use example_task::load_example;

fn grasp_state_names(c: &Compiled) -> Vec<String> {
    let mut names: Vec<String> = (0..c.graph.states.len())
        .map(|i| agimus_compiler::factory::StateId(i as u32))
        .filter(|&s| c.graph.states[s.0 as usize].kind == StateKind::Grasp)
        .map(|s| c.graph.state_name(s).to_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn talos_without_rules_prunes_to_the_paper_s_17_grasp_states() {
    let with_rules = load_example("talos-box-flip");
    let by_hand = compile_ir(&with_rules, &CompileOptions::default()).unwrap();
    let mut no_rules = with_rules.clone();
    no_rules.rules = None;
    let unpruned = compile_ir(&no_rules, &CompileOptions::default()).unwrap();
    assert_eq!(unpruned.summary.grasp_states, 21);

    let settings = PruneSettings::default();
    let pruned = prune_auto(
        &Validated::assume_valid(no_rules.clone()),
        &CompileOptions::default(),
        &settings,
    )
    .unwrap();
    assert_eq!(pruned.summary.grasp_states, 17);
    assert_eq!(grasp_state_names(&pruned), grasp_state_names(&by_hand));
    assert_eq!(pruned.summary.states, by_hand.summary.states);
    assert_eq!(pruned.summary.transitions, by_hand.summary.transitions);

    let report = pruned.pruning.as_ref().expect("evidence recorded");
    let mut removed = report.pruned.clone();
    removed.sort();
    let face = |a: &str, b: &str| {
        format!("talos/left_gripper grasps box/{a} : talos/right_gripper grasps box/{b}")
    };
    let mut expected = vec![
        face("h1", "h2"),
        face("h2", "h1"),
        face("h3", "h4"),
        face("h4", "h3"),
    ];
    expected.sort();
    assert_eq!(removed, expected);
    for s in &report.states {
        if s.verdict == Feasibility::Infeasible {
            assert_eq!(s.tries, settings.tries_per_state);
            assert_eq!(s.projection_failures + s.collisions, s.tries);
            assert!(!s.colliding_pairs.is_empty(), "{}: no pair named", s.state);
        }
    }
    let artifact = agimus_compiler::emit::to_artifact(&pruned).unwrap();
    assert_eq!(artifact.pruning.as_ref(), Some(report));
}

#[test]
fn pruning_is_reproducible_under_a_seed_and_keeps_feasible_states() {
    let ur5 = load_example("ur5-pick-place");
    let settings = PruneSettings {
        seed: 7,
        tries_per_state: 50,
    };
    let a = prune_auto(
        &Validated::assume_valid(ur5.clone()),
        &CompileOptions::default(),
        &settings,
    )
    .unwrap();
    let b = prune_auto(
        &Validated::assume_valid(ur5.clone()),
        &CompileOptions::default(),
        &settings,
    )
    .unwrap();
    assert_eq!(a.pruning, b.pruning);
    let report = a.pruning.unwrap();
    assert!(report.pruned.is_empty(), "{report:#?}");
    // The cube's six handles: each grasp state is tried, and each is feasible.
    assert_eq!(report.states.len(), 6);
    assert!(report
        .states
        .iter()
        .all(|s| s.verdict == Feasibility::Feasible));
    assert_eq!(a.summary.grasp_states, 7);
}
