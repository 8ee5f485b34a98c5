//! Controller stacks: the paper's Fig. 4 (Talos box flip) and the step tasks of a waypoint
//! chain.
//!
//! Fig. 4: SoT_5 = CoM, RF, LF ≻ τ_l ≻ posture is the segment pregrasp -> grasp of the left
//! hand on a resting box (nothing held yet: the left gripper closes until contact);
//! SoT_6 = CoM, RF, LF ≻ RH/h4 ≻ τ_l ≻ posture is the same step while the right hand holds
//! handle 4.

use agimus_compiler::factory::fixtures;
use agimus_compiler::{compile_ir, CompileOptions};
use agimus_runtime::artifact::{EndCondition, Reference, StepKind, TaskDef, TaskKind};

fn levels(compiled: &agimus_compiler::Compiled, transition: &str) -> Vec<Vec<String>> {
    let t = compiled
        .graph
        .find_transition(transition)
        .unwrap_or_else(|| panic!("no transition {transition}"));
    let c = agimus_compiler::emit::controller_def_of(compiled, t).unwrap();
    c.levels
        .iter()
        .map(|l| {
            let mut names: Vec<String> = l.iter().map(|t| t.name.clone()).collect();
            names.sort();
            names
        })
        .collect()
}

fn balance() -> Vec<String> {
    vec![
        "talos com".to_owned(),
        "talos/left_sole_link fixed".to_owned(),
        "talos/right_sole_link fixed".to_owned(),
    ]
}

#[test]
fn paper_fig4_sot5_and_sot6() {
    let compiled = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    // SoT_5: CoM, RF, LF ≻ τ_l ≻ posture, the step's level with the visual servo of the
    // approach (the paper's stated future work) beside the contact task.
    assert_eq!(
        levels(&compiled, "talos/left_gripper > box/handle1 | f_12"),
        vec![
            balance(),
            vec![
                "talos/left_gripper approaches box/handle1".to_owned(),
                "talos/left_gripper closes on box/handle1".to_owned()
            ],
            vec!["posture".to_owned()],
        ]
    );
    // SoT_6: CoM, RF, LF ≻ RH/h4 ≻ τ_l ≻ posture (right gripper = gripper 1 holds handle4 =
    // handle 3).
    assert_eq!(
        levels(&compiled, "talos/left_gripper > box/handle1 | 1-3_12"),
        vec![
            balance(),
            vec!["talos/right_gripper holds box/handle4".to_owned()],
            vec![
                "talos/left_gripper approaches box/handle1".to_owned(),
                "talos/left_gripper closes on box/handle1".to_owned()
            ],
            vec!["posture".to_owned()],
        ]
    );
    // The tasks are what their names say.
    let t = compiled
        .graph
        .find_transition("talos/left_gripper > box/handle1 | 1-3_12")
        .unwrap();
    let c = agimus_compiler::emit::controller_def_of(&compiled, t).unwrap();
    assert_eq!(c.step, StepKind::Approach);
    assert!(matches!(
        &c.levels[1][0].task,
        TaskKind::RelativePose { frame, relative_to, .. }
            if frame == "talos/right_gripper" && relative_to == "box/handle4"
    ));
    assert!(matches!(
        &c.levels[2][0],
        TaskDef { task: TaskKind::RelativePose { frame, relative_to, .. }, reference: Reference::Measured, .. }
            if frame == "talos/left_gripper" && relative_to == "box/handle1"
    ));
    assert!(
        matches!(c.levels[2][1].end, EndCondition::Contact { force_threshold_n, .. } if force_threshold_n > 0.0)
    );
}

#[test]
fn resting_object_chain_steps() {
    let compiled = compile_ir(&fixtures::ur5_one_box(), &CompileOptions::default()).unwrap();
    let expect = [
        (
            "ur5/gripper > box/handle | f_01",
            StepKind::ToPregrasp,
            vec![vec!["posture"]],
        ),
        (
            "ur5/gripper > box/handle | f_12",
            StepKind::Approach,
            vec![
                vec![
                    "ur5/gripper approaches box/handle",
                    "ur5/gripper closes on box/handle",
                ],
                vec!["posture"],
            ],
        ),
        (
            "ur5/gripper > box/handle | f_23",
            StepKind::Lift,
            vec![
                vec!["ur5/gripper holds box/handle"],
                vec!["box pose"],
                vec!["box lift"],
                vec!["posture"],
            ],
        ),
        (
            "ur5/gripper > box/handle | f_34",
            StepKind::Depart,
            vec![vec!["ur5/gripper holds box/handle"], vec!["posture"]],
        ),
        (
            "ur5/gripper < box/handle | 0-0_43",
            StepKind::ToPreplace,
            vec![vec!["ur5/gripper holds box/handle"], vec!["posture"]],
        ),
        (
            "ur5/gripper < box/handle | 0-0_32",
            StepKind::Lower,
            vec![
                vec!["ur5/gripper holds box/handle"],
                vec!["box pose"],
                vec!["box lower"],
                vec!["posture"],
            ],
        ),
        (
            "ur5/gripper < box/handle | 0-0_21",
            StepKind::Release,
            vec![
                vec![
                    "ur5/gripper retreats from box/handle",
                    "ur5/gripper releases box/handle",
                ],
                vec!["posture"],
            ],
        ),
        (
            "ur5/gripper < box/handle | 0-0_10",
            StepKind::Retreat,
            vec![vec!["posture"]],
        ),
        (
            "Loop | 0-0",
            StepKind::Transit,
            vec![vec!["ur5/gripper holds box/handle"], vec!["posture"]],
        ),
        ("Loop | f", StepKind::Transit, vec![vec!["posture"]]),
    ];
    for (name, step, stack) in expect {
        let t = compiled.graph.find_transition(name).unwrap();
        let c = agimus_compiler::emit::controller_def_of(&compiled, t).unwrap();
        assert_eq!(c.step, step, "{name}");
        let got: Vec<Vec<String>> = c
            .levels
            .iter()
            .map(|l| l.iter().map(|t| t.name.clone()).collect())
            .collect();
        let want: Vec<Vec<String>> = stack
            .iter()
            .map(|l| l.iter().map(|s| (*s).to_owned()).collect())
            .collect();
        assert_eq!(got, want, "{name}");
    }
    // Waypoint transitions have no controller of their own.
    let parent = compiled
        .graph
        .find_transition("ur5/gripper > box/handle | f")
        .unwrap();
    assert!(compiled.controllers.of_transition(parent).is_none());
}

#[test]
fn two_grippers_on_one_object_hold_relative_to_the_first() {
    let compiled = compile_ir(&fixtures::talos_no_rules(), &CompileOptions::default()).unwrap();
    let stack = levels(&compiled, "Loop | 0-0:1-1");
    assert_eq!(
        stack,
        vec![
            vec![
                "talos/left_gripper holds box/handle1".to_owned(),
                "talos/right_gripper holds box/handle2 relative to talos/left_gripper".to_owned()
            ],
            vec!["posture".to_owned()]
        ]
    );
}
