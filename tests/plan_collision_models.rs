//! A concave environment mesh on the product's path: the UR5 box starts in the opening of
//! a U-shaped holder (tests/data/ur5-holder). `auto` keeps the closed, strongly concave
//! mesh exact and the task plans (a valid walk on its leaves, certified collision-free);
//! as its convex hull the holder contains the box and the start is refused as in collision,
//! naming the pair. As a convex decomposition it plans too, from the parts the artifact
//! embeds (computed once, at compile time).

mod plan_common;

use std::path::Path;
use std::time::Duration;

use agimus_compiler::spec::{load_source, LoadOptions, SourceFile};
use agimus_compiler::{compile_ir, CompileOptions};
use agimus_runtime::geometry::GeometryModel;
use agimus_runtime::model::MeshModel;
use agimus_runtime::planner::{plan_artifact, PlanFailure, PlannerSettings};
use plan_common::{check_plan, from_compiled, Example};

/// The holder task with the holder's collision model written as `model`.
fn holder_task(model: MeshModel) -> Example {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ur5-holder/task.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let written = "collision: {model: auto}";
    assert!(text.contains(written));
    let text = text.replace(
        written,
        &format!("collision: {{model: {}}}", model.as_str()),
    );
    let ir = match load_source(&SourceFile::new(&path, text), &LoadOptions::default()) {
        Ok((task, _)) => task.get().clone(),
        Err(d) => panic!("{d:#?}"),
    };
    from_compiled(&compile_ir(&ir, &CompileOptions::default()).expect("compiles"))
}

fn settings() -> PlannerSettings {
    PlannerSettings {
        time_budget: Duration::from_secs(60),
        ..PlannerSettings::default()
    }
}

#[test]
fn the_box_in_the_holder_s_opening_is_picked_when_the_mesh_is_exact() {
    let ex = holder_task(MeshModel::Auto);
    let geometry = GeometryModel::build(&ex.model).unwrap();
    let holder = geometry
        .objects()
        .iter()
        .find(|o| o.name.starts_with("holder/"))
        .unwrap();
    assert_eq!(holder.mesh_model, Some(MeshModel::Mesh), "auto on a U");
    let s = settings();
    let report = match plan_artifact(&ex.model, &ex.graph, &ex.artifact, &s, 1) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    check_plan(&ex, &report.plan, &s);
    let transitions: Vec<&str> = report
        .plan
        .segments
        .iter()
        .map(|s| s.transition.as_str())
        .collect();
    assert!(
        transitions
            .iter()
            .any(|t| t.contains("ur5/gripper > box/handle")),
        "{transitions:?}"
    );
}

#[test]
fn as_a_hull_the_holder_contains_the_box_and_the_start_is_refused() {
    let ex = holder_task(MeshModel::ConvexHull);
    match plan_artifact(&ex.model, &ex.graph, &ex.artifact, &settings(), 1) {
        Err(e @ PlanFailure::InCollision { .. }) => {
            let text = e.to_string();
            assert!(text.contains("box/") && text.contains("holder/"), "{text}");
        }
        Err(e) => panic!("another failure: {e}"),
        Ok(_) => panic!("a start inside the hull was accepted"),
    }
}

#[test]
fn a_decomposed_holder_plans_from_the_parts_its_artifact_embeds() {
    let ex = holder_task(MeshModel::ConvexDecomposition);
    assert_eq!(ex.artifact.convex_parts.len(), 1, "the holder's mesh");
    let json = agimus_compiler::emit::artifact_json(&ex.artifact).unwrap();
    let back = agimus_runtime::artifact::artifact_from_json(&json).unwrap();
    assert_eq!(
        back.convex_parts, ex.artifact.convex_parts,
        "exact through JSON"
    );
    let geometry = GeometryModel::build_with_parts(&ex.model, &back.convex_parts).unwrap();
    let holder = geometry
        .objects()
        .iter()
        .find(|o| o.name.starts_with("holder/"))
        .unwrap();
    let key = holder.decomposition_key.as_deref().unwrap();
    assert!(back.convex_parts.contains_key(key));
    let s = settings();
    let report = match plan_artifact(&ex.model, &ex.graph, &back, &s, 1) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    check_plan(&ex, &report.plan, &s);
}
