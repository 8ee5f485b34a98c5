//! HPP's benchmark problems (`benches/hpp-suite/`, written from hpp_benchmark's 2024/11-28
//! scripts) check and compile unmodified, and their graphs have the counts HPP's factory
//! gives for the same grippers, handles, contacts and rules; beyond the counts, the whole
//! graph equals HPP's (`<problem>/hpp-graph.json`, written by `hpp_graphs.py` with HPP
//! 9.0.2's factory): state names and constraints, transitions, waypoints, weights.

mod pypi_models;

use std::path::PathBuf;

use agimus_compiler::graph_file::{describe, diff, read_description};
use agimus_compiler::{compile, spec, CompileOptions};

fn task(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../benches/hpp-suite")
        .join(name)
        .join("task.yaml")
}

/// (grasp states, waypoint states, transitions) of the compiled problem, with its warnings.
fn counts(name: &str) -> Option<((usize, usize, usize), Vec<String>)> {
    let share = pypi_models::share()?;
    let (validated, warnings) = match spec::load(&task(name), &pypi_models::options(&share)) {
        Ok(ok) => ok,
        Err(diagnostics) => panic!(
            "{name} does not check:\n{}",
            spec::render_plain(&diagnostics)
        ),
    };
    let compiled = compile(&validated, &CompileOptions::default())
        .unwrap_or_else(|e| panic!("{name} does not compile: {e}"));
    let d = describe(name, &compiled.graph);
    let hpp_path = task(name).with_file_name("hpp-graph.json");
    let hpp = read_description(&std::fs::read_to_string(&hpp_path).expect("hpp-graph.json"))
        .expect("HPP's graph export");
    let difference = diff(&hpp, &d);
    assert!(
        difference.is_empty(),
        "{name} differs from HPP's graph:\n{difference}"
    );
    Some((
        (
            d.counts.grasp_states,
            d.counts.waypoint_states,
            d.counts.transitions,
        ),
        warnings.iter().map(|w| w.message.clone()).collect(),
    ))
}

#[test]
fn ur3_spheres() {
    let Some((c, warnings)) = counts("ur3-spheres") else {
        return;
    };
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(c, UR3_SPHERES);
}

#[test]
fn baxter_manipulation_boxes() {
    let Some((c, warnings)) = counts("baxter-manipulation-boxes") else {
        return;
    };
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(c, BAXTER_BOXES);
}

#[test]
fn pr2_manipulation_two_hand() {
    let Some((c, warnings)) = counts("pr2-manipulation-two-hand") else {
        return;
    };
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(c, PR2_TWO_HAND);
}

#[test]
fn construction_set() {
    let Some((c, warnings)) = counts("construction-set") else {
        return;
    };
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(c, CONSTRUCTION_SET);
}

// (grasp states, waypoint states, transitions) of HPP's factory on the same inputs.
const UR3_SPHERES: (usize, usize, usize) = (3, 6, 31);
const BAXTER_BOXES: (usize, usize, usize) = (7, 24, 103);
const PR2_TWO_HAND: (usize, usize, usize) = (7, 16, 71);
const CONSTRUCTION_SET: (usize, usize, usize) = (9, 19, 111);
