//! The emitted artifact, DOT and SVG: snapshots for the UR5 case, determinism (two
//! compilations give byte-identical outputs), written files.

use agimus_compiler::emit::{
    artifact_json, to_artifact, to_dot, to_svg, write_artifact, EmitOptions,
};
use agimus_compiler::factory::fixtures;
use agimus_compiler::{compile_ir, CompileOptions};

#[test]
fn ur5_artifact_snapshot() {
    let compiled = compile_ir(&fixtures::ur5_one_box(), &CompileOptions::default()).unwrap();
    let text = artifact_json(&to_artifact(&compiled).unwrap()).unwrap();
    insta::assert_snapshot!("ur5_artifact", text);
}

#[test]
fn ur5_dot_snapshot() {
    let compiled = compile_ir(&fixtures::ur5_one_box(), &CompileOptions::default()).unwrap();
    insta::assert_snapshot!("ur5_dot", to_dot(&compiled));
}

#[test]
fn compiling_twice_gives_identical_bytes() {
    let one = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    let two = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    let a = artifact_json(&to_artifact(&one).unwrap()).unwrap();
    let b = artifact_json(&to_artifact(&two).unwrap()).unwrap();
    assert_eq!(a.as_bytes(), b.as_bytes());
    assert_eq!(to_dot(&one), to_dot(&two));
    assert_eq!(to_svg(&one), to_svg(&two));
}

#[test]
fn svg_draws_states_as_ellipses_and_waypoints_as_hexagons() {
    let compiled = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    let svg = to_svg(&compiled);
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<ellipse").count(), 17);
    assert_eq!(svg.matches("<polygon").count(), 40);
    // One loop arc per grasp state.
    assert_eq!(svg.matches("<path d=").count(), 17);
    let dot = to_dot(&compiled);
    assert_eq!(dot.matches("shape=hexagon").count(), 40);
    assert_eq!(dot.matches("shape=ellipse").count(), 17);
}

#[test]
fn layout_puts_more_grasps_lower() {
    let compiled = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    let layout = agimus_compiler::emit::layout::layered_layout(&compiled.graph);
    let y = |name: &str| {
        let s = compiled.graph.find_state(name).unwrap();
        layout.nodes[s.index()].y
    };
    let free = y("free");
    let one = y("talos/left_gripper grasps box/handle1");
    let two = y("talos/left_gripper grasps box/handle1 : talos/right_gripper grasps box/handle3");
    let pregrasp = y("talos/left_gripper > box/handle1 | f_pregrasp");
    assert!(free < pregrasp && pregrasp < one && one < two);
    // No two nodes of a layer overlap.
    for a in &layout.nodes {
        for b in &layout.nodes {
            if a.state != b.state && a.layer == b.layer {
                assert!((a.x - b.x).abs() >= (a.width + b.width) / 2.0 - 1e-9);
            }
        }
    }
}

#[test]
fn the_artifact_carries_what_the_graph_layout_needs() {
    // The run report draws the executed path on the artifact's graph: its layout must be
    // the compiler's drawing of it.
    let compiled = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    let artifact = to_artifact(&compiled).unwrap();
    let from_artifact =
        agimus_runtime::graph::layout::artifact_layout(&artifact, |s| s.name.clone());
    assert_eq!(
        from_artifact,
        agimus_compiler::emit::layout::layered_layout(&compiled.graph)
    );
}

#[test]
fn write_artifact_writes_the_files() {
    let compiled = compile_ir(&fixtures::ur5_one_box(), &CompileOptions::default()).unwrap();
    let dir = std::env::temp_dir().join(format!("agimus_emit_test_{}", std::process::id()));
    let files = write_artifact(&compiled, &dir, &EmitOptions::default()).unwrap();
    let text = std::fs::read_to_string(&files.artifact).unwrap();
    let artifact = agimus_runtime::artifact::artifact_from_json(&text).unwrap();
    assert_eq!(artifact.states.len(), 5);
    assert!(std::fs::read_to_string(files.dot.unwrap())
        .unwrap()
        .starts_with("digraph"));
    assert!(std::fs::read_to_string(files.svg.unwrap())
        .unwrap()
        .starts_with("<svg"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn talos_box_flip_graph_snapshot() {
    let compiled = compile_ir(&fixtures::talos_box_flip(), &CompileOptions::default()).unwrap();
    let g = &compiled.graph;
    let list = |r| {
        g.constraint_list(r)
            .iter()
            .map(|&c| g.constraints.name(c))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = String::new();
    for s in &g.states {
        out.push_str(&format!(
            "state {} [{}]\n",
            g.names.get(s.name),
            list(s.constraints)
        ));
    }
    for (i, t) in g.transitions.iter().enumerate() {
        let id = agimus_compiler::factory::TransitionId(i as u32);
        out.push_str(&format!(
            "{} : {} -> {} w={} in={} short={} path=[{}]\n",
            g.transition_name(id),
            g.state_name(t.from),
            g.state_name(t.to),
            t.weight,
            g.state_name(t.containing),
            t.short,
            list(t.path_constraints)
        ));
    }
    insta::assert_snapshot!("talos_box_flip_graph", out);
}
