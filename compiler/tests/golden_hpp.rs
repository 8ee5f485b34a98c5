//! Golden equivalence with HPP: the graphs of `ur5_1g_1o_1h` and `talos_norules` as
//! hpp-manipulation 9.0.2 / hpp-python 9.0.2 generate them (copied from the shared
//! hpp-golden set into `tests/snapshots/golden_hpp_*.json`) must come out identical: state
//! names and constraint lists, transition names, endpoints, weights, waypoint structure,
//! containing states, short flags and path constraints.

use std::collections::BTreeMap;

use agimus_compiler::factory::{build_graph, fixtures, Graph, TransitionId};
use agimus_compiler::ir::TaskIr;
use serde_json::{json, Value};

fn sorted(mut v: Vec<String>) -> Vec<String> {
    v.sort();
    v
}

/// Our graph in the golden's vocabulary, keyed by name.
fn ours(graph: &Graph) -> (BTreeMap<String, Value>, BTreeMap<String, Value>) {
    let mut states = BTreeMap::new();
    for (i, s) in graph.states.iter().enumerate() {
        let name = graph.names.get(s.name).to_owned();
        let constraints: Vec<String> = graph
            .constraint_list(s.constraints)
            .iter()
            .map(|&c| graph.constraints.name(c).to_owned())
            .collect();
        let _ = i;
        let previous = states.insert(
            name.clone(),
            json!({"name": name, "numerical_constraints": sorted(constraints)}),
        );
        assert!(previous.is_none(), "duplicate state {name}");
    }
    let mut transitions = BTreeMap::new();
    for i in 0..graph.transitions.len() {
        let id = TransitionId(i as u32);
        let t = graph.transition(id);
        let name = graph.transition_name(id).to_owned();
        let subs: Vec<String> = graph
            .sub_transitions(id)
            .iter()
            .map(|&s| graph.transition_name(s).to_owned())
            .collect();
        let path: Vec<String> = graph
            .constraint_list(t.path_constraints)
            .iter()
            .map(|&c| graph.constraints.name(c).to_owned())
            .collect();
        let mut v = json!({
            "name": name,
            "from": graph.state_name(t.from),
            "to": graph.state_name(t.to),
            "weight": t.weight,
            "is_waypoint_edge": !subs.is_empty(),
            "n_waypoints": if subs.is_empty() { 0 } else { subs.len() - 1 },
            "containing_state": graph.state_name(t.containing),
            "short": t.short,
            "path_constraints": sorted(path),
        });
        if !subs.is_empty() {
            v["waypoint_sub_transitions"] = json!(subs);
        }
        let previous = transitions.insert(name.clone(), v);
        assert!(previous.is_none(), "duplicate transition {name}");
    }
    (states, transitions)
}

fn golden(file: &str) -> (Value, BTreeMap<String, Value>, BTreeMap<String, Value>) {
    let path = format!("{}/tests/snapshots/{file}", env!("CARGO_MANIFEST_DIR"));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut states = BTreeMap::new();
    for s in doc["states"].as_array().unwrap() {
        let mut s = s.clone();
        let c: Vec<String> = serde_json::from_value(s["numerical_constraints"].clone()).unwrap();
        s["numerical_constraints"] = json!(sorted(c));
        let _ = states.insert(s["name"].as_str().unwrap().to_owned(), s);
    }
    let mut transitions = BTreeMap::new();
    for t in doc["transitions"].as_array().unwrap() {
        let mut t = t.clone();
        let c: Vec<String> = serde_json::from_value(t["path_constraints"].clone()).unwrap();
        t["path_constraints"] = json!(sorted(c));
        let _ = transitions.insert(t["name"].as_str().unwrap().to_owned(), t);
    }
    (doc["counts"].clone(), states, transitions)
}

fn check(ir: TaskIr, file: &str) {
    let graph = build_graph(&ir).unwrap();
    let (counts, gs, gt) = golden(file);
    let (os, ot) = ours(&graph);
    assert_eq!(
        graph.grasp_state_count() as u64,
        counts["grasp_states"].as_u64().unwrap()
    );
    assert_eq!(
        graph.waypoint_state_count() as u64,
        counts["waypoint_states"].as_u64().unwrap()
    );
    assert_eq!(os.len() as u64, counts["states"].as_u64().unwrap());
    assert_eq!(ot.len() as u64, counts["transitions"].as_u64().unwrap());
    assert_eq!(os.keys().collect::<Vec<_>>(), gs.keys().collect::<Vec<_>>());
    for (name, g) in &gs {
        assert_eq!(&os[name], g, "state {name}");
    }
    assert_eq!(ot.keys().collect::<Vec<_>>(), gt.keys().collect::<Vec<_>>());
    for (name, g) in &gt {
        assert_eq!(&ot[name], g, "transition {name}");
    }
}

#[test]
fn ur5_one_gripper_one_box_matches_hpp() {
    check(fixtures::ur5_one_box(), "golden_hpp_ur5_1g_1o_1h.json");
}

#[test]
fn talos_no_rules_matches_hpp() {
    check(fixtures::talos_no_rules(), "golden_hpp_talos_norules.json");
}
