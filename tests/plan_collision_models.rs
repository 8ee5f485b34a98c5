//! A concave environment mesh on the product's path: the UR5 box starts in the opening of
//! a U-shaped holder (tests/data/ur5-holder). `auto` keeps the closed, strongly concave
//! mesh exact and the task plans (a valid walk on its leaves, certified collision-free);
//! as its convex hull the holder contains the box and the start is refused as in collision,
//! naming the pair.

mod plan_common;

use std::path::Path;
use std::time::Duration;

use agimus_compiler::spec::{load, LoadOptions};
use agimus_compiler::{compile_ir, CompileOptions};
use agimus_runtime::geometry::GeometryModel;
use agimus_runtime::model::MeshModel;
use agimus_runtime::planner::{plan_artifact, PlanFailure, PlannerSettings};
use plan_common::{check_plan, from_compiled, Example};

fn holder_task(model: MeshModel) -> Example {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ur5-holder/task.yaml");
    let mut ir = match load(&path, &LoadOptions::default()) {
        Ok((task, _)) => task.get().clone(),
        Err(d) => panic!("{d:#?}"),
    };
    let holder = ir
        .system
        .bodies
        .iter_mut()
        .find(|b| b.name == "holder")
        .unwrap();
    assert_eq!(holder.collision.model, MeshModel::Auto, "as written");
    holder.collision.model = model;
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
