//! Property tests (seeded) of the rule semantics and of the graph invariants, against an
//! independent brute-force reference: every grasp vector (each gripper holds nothing or a
//! handle nobody else holds), judged rule by rule (full-match patterns, `""` = holds
//! nothing, a rule applies when every gripper a pair selects holds a handle its pattern
//! matches, first applicable rule decides, none = refused, no rules = everything), kept
//! when reachable from `free` through judged-allowed vectors.

use std::collections::{BTreeSet, HashSet};

use agimus_compiler::factory::{build_graph, fixtures, Graph, StateId, StateKind, NO_HANDLE};
use agimus_compiler::ir::{RuleIr, TaskIr};
use agimus_runtime::artifact::TransitionKind;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use regex::Regex;

const GRIPPER_PATTERNS: &[&str] = &[
    "robot/g0",
    "robot/g1",
    "robot/g.*",
    ".*",
    "robot/g[01]",
    "g0",
];
const HANDLE_PATTERNS: &[&str] = &["", "o0/h0", "o0/.*", ".*", "o1/h[01]", "o.*/h1", "h0"];

fn full(p: &str) -> Regex {
    Regex::new(&format!("^(?:{p})$")).unwrap()
}

fn reference_allowed(ir: &TaskIr, v: &[u16]) -> bool {
    for (g, &h) in v.iter().enumerate() {
        if h != NO_HANDLE {
            if let Some(possible) = &ir.grippers[g].possible_handles {
                if !possible.contains(&ir.handles[h as usize].name) {
                    return false;
                }
            }
        }
    }
    let Some(rules) = &ir.rules else { return true };
    for rule in rules {
        let applies = rule.grasps.iter().all(|(gp, hp)| {
            let (gre, hre) = (full(gp), full(hp));
            ir.grippers.iter().enumerate().all(|(g, gripper)| {
                if !gre.is_match(&gripper.name) {
                    return true;
                }
                let held = if v[g] == NO_HANDLE {
                    ""
                } else {
                    ir.handles[v[g] as usize].name.as_str()
                };
                hre.is_match(held)
            })
        });
        if applies {
            return rule.allow;
        }
    }
    false
}

fn all_vectors(grippers: usize, handles: usize) -> Vec<Vec<u16>> {
    let mut out = vec![vec![]];
    for _ in 0..grippers {
        let mut next = Vec::new();
        for v in &out {
            next.push([v.clone(), vec![NO_HANDLE]].concat());
            for h in 0..handles as u16 {
                if !v.contains(&h) {
                    next.push([v.clone(), vec![h]].concat());
                }
            }
        }
        out = next;
    }
    out
}

/// HPP's states: every vector its rules allow (its factory visits every vector, through
/// refused ones too, `free` included: a graph may have no `free`).
fn reference_states(ir: &TaskIr) -> BTreeSet<Vec<u16>> {
    let (ng, nh) = (ir.grippers.len(), ir.handles.len());
    all_vectors(ng, nh)
        .into_iter()
        .filter(|v| reference_allowed(ir, v))
        .collect()
}

fn check_invariants(g: &Graph) {
    let grasp_vector = |s: StateId| g.state_grasps(s).to_vec();
    // No handle held twice.
    for s in 0..g.states.len() {
        let v = grasp_vector(StateId(s as u32));
        let held: Vec<u16> = v.iter().copied().filter(|&h| h != NO_HANDLE).collect();
        let unique: HashSet<u16> = held.iter().copied().collect();
        assert_eq!(held.len(), unique.len());
    }
    // Every grasp state has exactly one loop.
    for gs in &g.grasp_states {
        let loops = g
            .transitions
            .iter()
            .filter(|t| t.kind == TransitionKind::Loop && t.from == gs.state && t.to == gs.state)
            .count();
        assert_eq!(loops, 1);
    }
    for (i, t) in g.transitions.iter().enumerate() {
        let id = agimus_compiler::factory::TransitionId(i as u32);
        match t.kind {
            TransitionKind::Grasp
            | TransitionKind::Release
            | TransitionKind::GraspLevelSet
            | TransitionKind::ReleaseLevelSet => {
                // Ends differ by exactly one grasp.
                let (a, b) = (grasp_vector(t.from), grasp_vector(t.to));
                let diff = a.iter().zip(&b).filter(|(x, y)| x != y).count();
                assert_eq!(diff, 1, "{}", g.transition_name(id));
                let (small, large) =
                    if t.kind == TransitionKind::Grasp || t.kind == TransitionKind::GraspLevelSet {
                        (&a, &b)
                    } else {
                        (&b, &a)
                    };
                for (x, y) in small.iter().zip(large) {
                    assert!(x == y || (*x == NO_HANDLE && *y != NO_HANDLE));
                }
                // The sub-transition chain connects the ends.
                let subs = g.sub_transitions(id);
                assert!(subs.len() == 2 || subs.len() == 4);
                assert_eq!(g.transition(subs[0]).from, t.from);
                assert_eq!(g.transition(subs[subs.len() - 1]).to, t.to);
                for w in subs.windows(2) {
                    let (x, y) = (g.transition(w[0]), g.transition(w[1]));
                    assert_eq!(x.to, y.from);
                    assert!(matches!(g.state(x.to).kind, StateKind::Waypoint { .. }));
                }
                for &s in subs {
                    assert_eq!(g.transition(s).weight, -1);
                }
                assert_eq!(
                    t.weight,
                    if subs.is_empty() {
                        0
                    } else if matches!(t.kind, TransitionKind::Grasp | TransitionKind::Release) {
                        1
                    } else {
                        10
                    }
                );
            }
            TransitionKind::Loop => assert_eq!(t.weight, 0),
            TransitionKind::Step | TransitionKind::LevelSetStep => assert_eq!(t.weight, -1),
        }
    }
}

fn task_strategy() -> impl Strategy<Value = TaskIr> {
    let rule = (
        proptest::collection::vec((0..GRIPPER_PATTERNS.len(), 0..HANDLE_PATTERNS.len()), 1..3),
        any::<bool>(),
    );
    (
        1usize..=3,
        1usize..=2,
        1usize..=2,
        proptest::option::of(proptest::collection::vec(rule, 0..5)),
        proptest::option::of(proptest::collection::vec(0usize..4, 1..3)),
    )
        .prop_map(|(ng, no, nh, rules, possible)| {
            let mut ir = fixtures::synthetic(ng, no, nh);
            ir.rules = rules.map(|rules| {
                rules
                    .into_iter()
                    .map(|(pairs, allow)| RuleIr {
                        grasps: pairs
                            .into_iter()
                            .map(|(g, h)| {
                                (
                                    GRIPPER_PATTERNS[g].to_owned(),
                                    HANDLE_PATTERNS[h].to_owned(),
                                )
                            })
                            .collect(),
                        allow,
                    })
                    .collect()
            });
            if let Some(possible) = possible {
                let names: Vec<String> = possible
                    .into_iter()
                    .map(|i| ir.handles[i % ir.handles.len()].name.clone())
                    .collect();
                ir.grippers[0].possible_handles = Some(names);
            }
            ir
        })
}

fn seeded(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x05ee_da61),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(seeded(192))]

    #[test]
    fn graph_states_are_the_reference_states(ir in task_strategy()) {
        let expected = reference_states(&ir);
        match build_graph(&ir) {
            Err(agimus_compiler::factory::FactoryError::EveryVectorRefused) => {
                prop_assert!(expected.is_empty());
            }
            Err(e) => panic!("{e}"),
            Ok(g) => {
                let got: BTreeSet<Vec<u16>> = (0..g.grasps.len()).map(|i| g.grasps.vector(i).to_vec()).collect();
                prop_assert_eq!(got, expected);
                check_invariants(&g);
            }
        }
    }
}

#[test]
fn no_rules_keeps_every_vector() {
    for (ng, no, nh) in [(1, 1, 1), (2, 1, 4), (3, 2, 2), (2, 3, 1)] {
        let ir = fixtures::synthetic(ng, no, nh);
        let g = build_graph(&ir).unwrap();
        assert_eq!(g.grasp_state_count(), all_vectors(ng, no * nh).len());
        check_invariants(&g);
    }
}

#[test]
fn first_applicable_rule_decides() {
    // Rule 0 refuses g0 on o0/h0; rule 1 would allow everything.
    let mut ir = fixtures::synthetic(1, 1, 2);
    ir.rules = Some(vec![
        RuleIr {
            grasps: vec![("robot/g0".into(), "o0/h0".into())],
            allow: false,
        },
        RuleIr {
            grasps: vec![(".*".into(), ".*".into())],
            allow: true,
        },
    ]);
    let g = build_graph(&ir).unwrap();
    assert!(g.find_state("robot/g0 grasps o0/h0").is_none());
    assert!(g.find_state("robot/g0 grasps o0/h1").is_some());
    // Swapped: the allowing rule comes first and decides.
    ir.rules.as_mut().unwrap().reverse();
    assert!(build_graph(&ir)
        .unwrap()
        .find_state("robot/g0 grasps o0/h0")
        .is_some());
}

#[test]
fn patterns_match_whole_names_and_empty_means_nothing() {
    let mut ir = fixtures::synthetic(1, 1, 2);
    // "h0" is a suffix of "o0/h0" but does not match the whole name.
    ir.rules = Some(vec![
        RuleIr {
            grasps: vec![("robot/g0".into(), "h0".into())],
            allow: true,
        },
        RuleIr {
            grasps: vec![("robot/g0".into(), "".into())],
            allow: true,
        },
    ]);
    let g = build_graph(&ir).unwrap();
    assert_eq!(g.grasp_state_count(), 1); // only free: "" matched "holds nothing"
    ir.rules.as_mut().unwrap()[0].grasps[0].1 = "o0/h0".into();
    assert_eq!(build_graph(&ir).unwrap().grasp_state_count(), 2);
}
