//! `explain`: why a grasp combination is absent, the transitions of a state, the stack of
//! a transition.

use agimus_compiler::explain::{
    explain_absent, explain_state, explain_transition, grasp_vector, AbsenceReason,
};
use agimus_compiler::factory::fixtures;
use agimus_compiler::{compile_ir, CompileOptions};

#[test]
fn absent_combinations_say_why() {
    let mut ir = fixtures::talos_box_flip();
    let v = grasp_vector(
        &ir,
        &[
            ("talos/left_gripper", "box/handle1"),
            ("talos/right_gripper", "box/handle2"),
        ],
    )
    .unwrap();
    let a = explain_absent(&ir, &v).unwrap();
    assert!(
        matches!(a.reason, AbsenceReason::RefusedByRule { rule: 0, .. }),
        "{a}"
    );
    assert!(a.to_string().contains("refused by rule 0"));

    let twice = explain_absent(&ir, &[0, 0]).unwrap();
    assert!(
        matches!(twice.reason, AbsenceReason::HandleHeldTwice { ref handle, .. } if handle == "box/handle1")
    );

    let present = explain_absent(&ir, &[0, 2]).unwrap();
    assert_eq!(present.reason, AbsenceReason::Present);

    ir.grippers[1].possible_handles = Some(vec!["box/handle4".into()]);
    let not_possible = explain_absent(&ir, &[0, 2]).unwrap();
    assert_eq!(
        not_possible.reason,
        AbsenceReason::NotInPossibleGrasps {
            gripper: "talos/right_gripper".into(),
            handle: "box/handle3".into()
        }
    );
    assert!(grasp_vector(&ir, &[("talos/nose", "box/handle1")]).is_err());
}

#[test]
fn state_and_transition_reports() {
    let compiled = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    let free = explain_state(&compiled, "free").unwrap();
    // Loop + 8 grasp transitions + their 8 first sub-transitions, each way.
    assert_eq!(free.outgoing.len(), 17);
    assert_eq!(free.incoming.len(), 17);
    assert!(free
        .outgoing
        .contains(&"talos/right_gripper > box/handle4 | f_01".to_owned()));
    assert!(free
        .incoming
        .contains(&"talos/right_gripper < box/handle4 | 1-3_10".to_owned()));
    assert_eq!(
        free.constraints,
        ["place_box", "balance_talos/com", "balance_talos/feet"]
    );
    let t = explain_transition(&compiled, "talos/left_gripper > box/handle1 | 1-3_12").unwrap();
    let text = t.to_string();
    assert!(
        text.contains("2. talos/right_gripper holds box/handle4"),
        "{text}"
    );
    assert!(
        text.contains(
            "3. talos/left_gripper approaches box/handle1, talos/left_gripper closes on box/handle1"
        ),
        "{text}"
    );
    let parent = explain_transition(&compiled, "talos/left_gripper > box/handle1 | 1-3").unwrap();
    assert!(parent.controller.is_none());
    assert_eq!(parent.waypoints.len(), 2);
    assert!(explain_state(&compiled, "nowhere").is_none());
}
