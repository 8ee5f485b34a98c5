//! Graph structure beyond the HPP golden files: the paper's pruned Talos graph, level-set
//! transitions of partial grasps, the synthetic 4 x 5 x 2 case (HPP: 80,741 states,
//! 374,821 transitions), rule pruning and `possible_grasps`.

use agimus_compiler::factory::{build_graph, fixtures, FactoryError, TransitionId};
use agimus_runtime::artifact::TransitionKind;

fn path_names(g: &agimus_compiler::factory::Graph, name: &str) -> Vec<String> {
    let t = g.transition(g.find_transition(name).unwrap());
    g.constraint_list(t.path_constraints)
        .iter()
        .map(|&c| g.constraints.name(c).to_owned())
        .collect()
}

#[test]
fn talos_box_flip_counts() {
    let g = build_graph(&fixtures::talos_box_flip()).unwrap();
    assert_eq!(g.grasp_state_count(), 17);
    assert_eq!(g.states.len(), 57);
    assert_eq!(g.transitions.len(), 193);
    // The four same-face pairs are gone, the cross-face ones kept.
    assert!(g
        .find_state(
            "talos/left_gripper grasps box/handle1 : talos/right_gripper grasps box/handle2"
        )
        .is_none());
    assert!(g
        .find_state(
            "talos/left_gripper grasps box/handle1 : talos/right_gripper grasps box/handle3"
        )
        .is_some());
    // Balance constraints in every state, waypoints included.
    for s in &g.states {
        let names: Vec<&str> = g
            .constraint_list(s.constraints)
            .iter()
            .map(|&c| g.constraints.name(c))
            .collect();
        assert!(names.contains(&"balance_talos/com") && names.contains(&"balance_talos/feet"));
    }
}

#[test]
fn partial_mask_creates_level_set_transitions() {
    let mut ir = fixtures::ur5_one_box();
    ir.handles[0].mask = [true, true, true, true, true, false];
    let g = build_graph(&ir).unwrap();
    assert_eq!(g.states.len(), 5);
    assert_eq!(g.transitions.len(), 16);
    let fwd = "ur5/gripper > box/handle | f";
    let bwd = "ur5/gripper < box/handle | 0-0";
    let fls = g.find_transition(&format!("{fwd}_ls")).unwrap();
    let bls = g.find_transition(&format!("{bwd}_ls")).unwrap();
    assert_eq!(g.transition(fls).weight, 10);
    assert_eq!(g.transition(fls).kind, TransitionKind::GraspLevelSet);
    let subs = |t: TransitionId| -> Vec<String> {
        g.sub_transitions(t)
            .iter()
            .map(|&s| g.transition_name(s).to_owned())
            .collect()
    };
    assert_eq!(
        subs(fls),
        [
            format!("{fwd}_01_ls"),
            format!("{fwd}_12"),
            format!("{fwd}_23"),
            format!("{fwd}_34")
        ]
    );
    assert_eq!(
        subs(bls),
        [
            format!("{bwd}_43_ls"),
            format!("{bwd}_32"),
            format!("{bwd}_21"),
            format!("{bwd}_10")
        ]
    );
    let names = |r| -> Vec<String> {
        g.constraint_list(r)
            .iter()
            .map(|&c| g.constraints.name(c).to_owned())
            .collect()
    };
    let f01ls = g.transition(g.find_transition(&format!("{fwd}_01_ls")).unwrap());
    let (cond, param) = f01ls.level_set.unwrap();
    assert_eq!(names(cond), ["ur5/gripper grasps box/handle"]);
    assert_eq!(names(param), ["ur5/gripper grasps box/handle/complement"]);
    assert_eq!(names(f01ls.path_constraints), ["place_box/complement"]);
    let b43ls = g.transition(g.find_transition(&format!("{bwd}_43_ls")).unwrap());
    let (cond, param) = b43ls.level_set.unwrap();
    assert_eq!(names(cond), ["place_box"]);
    assert_eq!(names(param), ["place_box/complement"]);
    assert_eq!(
        g.state_name(b43ls.containing),
        "ur5/gripper grasps box/handle"
    );
    // Foliations on the plain sub-transitions and loops.
    assert_eq!(
        path_names(&g, &format!("{fwd}_12")),
        [
            "place_box/complement",
            "ur5/gripper grasps box/handle/complement"
        ]
    );
    assert_eq!(
        path_names(&g, &format!("{fwd}_23")),
        ["ur5/gripper grasps box/handle/complement"]
    );
    assert_eq!(
        path_names(&g, "Loop | 0-0"),
        ["ur5/gripper grasps box/handle/complement"]
    );
}

#[test]
fn synthetic_4x5x2_matches_hpp_counts() {
    let g = build_graph(&fixtures::synthetic(4, 5, 2)).unwrap();
    assert_eq!(g.grasp_state_count(), 8501);
    assert_eq!(g.states.len(), 80_741);
    assert_eq!(g.transitions.len(), 374_821);
}

#[test]
fn possible_grasps_restrict_grippers() {
    let mut ir = fixtures::talos_no_rules();
    ir.grippers[0].possible_handles = Some(vec!["box/handle1".into()]);
    let g = build_graph(&ir).unwrap();
    // left: h1 or nothing; right: anything else -> 1 + 1 + 4 + 3 = 9 grasp states.
    assert_eq!(g.grasp_state_count(), 9);
    ir.grippers[0].possible_handles = Some(vec!["box/nope".into()]);
    assert!(matches!(
        build_graph(&ir),
        Err(FactoryError::UnknownPossibleHandle { .. })
    ));
}

#[test]
fn rules_refusing_free_leave_it_out() {
    // As HPP's factory: `free` is no state, the held state is, with its loop and no grasp
    // transition (it has no neighbour).
    let mut ir = fixtures::ur5_one_box();
    ir.rules = Some(vec![agimus_compiler::ir::RuleIr {
        grasps: vec![("ur5/gripper".into(), "box/handle".into())],
        allow: true,
    }]);
    let g = build_graph(&ir).unwrap();
    assert!(g.find_state("free").is_none());
    assert_eq!(g.grasp_state_count(), 1);
    assert_eq!(g.states.len(), 1);
    let names: Vec<&str> = (0..g.transitions.len())
        .map(|i| g.transition_name(TransitionId(i as u32)))
        .collect();
    assert_eq!(names, ["Loop | 0-0"]);
    assert_eq!(
        g.state_name(g.grasp_states[0].state),
        "ur5/gripper grasps box/handle"
    );
    // `free` refused: counted as removed by the statistics.
    assert_eq!(g.grasps.refused_count(), 1);
}

#[test]
fn rules_refusing_every_vector_are_an_error() {
    let mut ir = fixtures::ur5_one_box();
    ir.rules = Some(vec![agimus_compiler::ir::RuleIr {
        grasps: vec![(".*".into(), ".*".into())],
        allow: false,
    }]);
    assert!(matches!(
        build_graph(&ir),
        Err(FactoryError::EveryVectorRefused)
    ));
}

#[test]
fn allowed_vectors_behind_refused_ones_are_states_as_in_hpp() {
    // Only free and the two-grasp vector are allowed: the one-grasp vectors in between are
    // refused. HPP's factory explores every vector, so the two-grasp vector is a state (with
    // its loop only: no allowed neighbour differs from it by one grasp).
    let mut ir = fixtures::talos_no_rules();
    ir.rules = Some(vec![
        agimus_compiler::ir::RuleIr {
            grasps: vec![
                ("talos/left_gripper".into(), "box/handle1".into()),
                ("talos/right_gripper".into(), "box/handle3".into()),
            ],
            allow: true,
        },
        agimus_compiler::ir::RuleIr {
            grasps: vec![("talos/.*".into(), "".into())],
            allow: true,
        },
    ]);
    let g = build_graph(&ir).unwrap();
    assert_eq!(g.grasp_state_count(), 2);
    let both = "talos/left_gripper grasps box/handle1 : talos/right_gripper grasps box/handle3";
    let s = g.find_state(both).expect("the two-grasp state");
    let touching: Vec<&str> = (0..g.transitions.len())
        .map(|i| agimus_compiler::factory::TransitionId(i as u32))
        .filter(|&t| g.transition(t).from == s || g.transition(t).to == s)
        .map(|t| g.transition_name(t))
        .collect();
    assert_eq!(touching, ["Loop | 0-0:1-2"]);
    let a = agimus_compiler::explain::explain_absent(&ir, &[0, 2]).unwrap();
    assert!(a.to_string().contains("it is a state of the graph"), "{a}");
}
