//! The robot descriptions everyone in the field uses load unmodified: example-robot-data
//! 6.0.0's UR5 (with and without gripper), Talos (reduced), UR3 with gripper, Baxter and
//! PR2, as the copies in `../shared/reference-models/` and the files of
//! `pip install example-robot-data` (whose package holds the meshes). Each is named by a
//! task, checked (its HPP `<gripper>`s come in), compiled, and its artifact's model is
//! built with no package path at all: the collision meshes come from the artifact.

mod pypi_models;

use std::path::{Path, PathBuf};

use agimus_compiler::emit::{artifact_json, to_artifact};
use agimus_compiler::{compile, spec, CompileOptions};
use agimus_runtime::artifact::{artifact_from_json, build_model};
use agimus_runtime::geometry::GeometryModel;
use agimus_runtime::model::PackageResolver;

fn reference(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/reference-models")
        .join(file)
}

/// Checks and compiles a task naming `urdf` and `srdf` as robot `r`; returns its grippers
/// and the number of embedded meshes.
fn load(name: &str, urdf: &Path, srdf: &Path, share: &Path) -> (Vec<String>, usize) {
    let dir = std::env::temp_dir().join(format!("agimus-reference-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let task = dir.join("task.yaml");
    std::fs::write(
        &task,
        format!(
            "version: 1\nname: {name}\nrobots:\n  r:\n    urdf: {}\n    srdf: {}\n",
            urdf.display(),
            srdf.display()
        ),
    )
    .unwrap();
    let (validated, _warnings) = match spec::load(&task, &pypi_models::options(share)) {
        Ok(ok) => ok,
        Err(d) => panic!("{name} does not load:\n{}", spec::render_plain(&d)),
    };
    let compiled = compile(&validated, &CompileOptions::default()).expect("compiles");
    let artifact = to_artifact(&compiled).expect("artifact");
    let json = artifact_json(&artifact).expect("artifact JSON");
    let _ = std::fs::remove_dir_all(&dir);
    // The artifact alone, no package anywhere: its meshes are embedded.
    let loaded = artifact_from_json(&json).expect("the artifact loads (hashes checked)");
    let model = build_model(&loaded, &PackageResolver::new()).expect("model from the artifact");
    let geometry =
        GeometryModel::build(&model).expect("collision geometry from the embedded meshes");
    assert_eq!(geometry.len(), model.collision_geometries().len());
    (
        validated.grippers.iter().map(|g| g.name.clone()).collect(),
        loaded.meshes.len(),
    )
}

#[test]
fn ur5_with_gripper_from_the_shared_copy() {
    let Some(share) = pypi_models::share() else {
        return;
    };
    let (grippers, meshes) = load(
        "ur5-gripper",
        &reference("ur5_gripper.urdf"),
        &reference("ur5_gripper.srdf"),
        &share,
    );
    assert_eq!(grippers, ["r/gripper"]);
    assert!(meshes > 0);
}

#[test]
fn ur5_robot_from_the_shared_copy() {
    let Some(share) = pypi_models::share() else {
        return;
    };
    let (grippers, meshes) = load(
        "ur5-robot",
        &reference("ur5_robot.urdf"),
        &reference("ur5.srdf"),
        &share,
    );
    assert!(grippers.is_empty(), "{grippers:?}");
    assert!(meshes > 0);
}

#[test]
fn talos_reduced_from_the_shared_copy() {
    let Some(share) = pypi_models::share() else {
        return;
    };
    let (grippers, meshes) = load(
        "talos",
        &reference("talos_reduced.urdf"),
        &reference("talos.srdf"),
        &share,
    );
    assert_eq!(grippers, ["r/left_gripper", "r/right_gripper"]);
    assert!(meshes > 0);
}

fn robots(share: &Path) -> PathBuf {
    share.join("example-robot-data/robots")
}

#[test]
fn ur3_with_gripper() {
    let Some(share) = pypi_models::share() else {
        return;
    };
    let r = robots(&share).join("ur_description");
    let (grippers, meshes) = load(
        "ur3",
        &r.join("urdf/ur3_gripper.urdf"),
        &r.join("srdf/ur3_gripper.srdf"),
        &share,
    );
    assert_eq!(grippers, ["r/gripper"]);
    assert!(meshes > 0);
}

#[test]
fn baxter() {
    let Some(share) = pypi_models::share() else {
        return;
    };
    let r = robots(&share).join("baxter_description");
    let (grippers, meshes) = load(
        "baxter",
        &r.join("urdf/baxter.urdf"),
        &r.join("srdf/baxter_manipulation.srdf"),
        &share,
    );
    assert_eq!(grippers, ["r/l_gripper", "r/r_gripper"]);
    assert!(meshes > 0);
}

#[test]
fn pr2() {
    let Some(share) = pypi_models::share() else {
        return;
    };
    let r = robots(&share).join("pr2_description");
    let (grippers, meshes) = load(
        "pr2",
        &r.join("urdf/pr2.urdf"),
        &r.join("srdf/pr2_manipulation.srdf"),
        &share,
    );
    assert_eq!(grippers, ["r/l_gripper", "r/r_gripper"]);
    assert!(meshes > 0);
}

/// A xacro file of hpp-environments (the desk of drawer_desk) is expanded by the `xacro`
/// program (`pip install xacro`; required under `CI=true`).
#[test]
fn xacro_files_are_expanded() {
    let Some(share) = pypi_models::share() else {
        return;
    };
    let has_xacro = std::process::Command::new("xacro")
        .arg("--help")
        .output()
        .is_ok();
    if !has_xacro {
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "the xacro program is not installed (pip install xacro)"
        );
        eprintln!("skipped: no xacro program");
        return;
    }
    let dir = std::env::temp_dir().join(format!("agimus-xacro-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let task = dir.join("task.yaml");
    std::fs::write(
        &task,
        "version: 1\nrobots:\n  desk:\n    urdf: package://hpp_environments/urdf/drawer_desk/desk.urdf.xacro\n",
    )
    .unwrap();
    let result = spec::load(&task, &pypi_models::options(&share));
    let _ = std::fs::remove_dir_all(&dir);
    let (validated, _) = result.unwrap_or_else(|d| panic!("{}", spec::render_plain(&d)));
    let body = &validated.system.bodies[0];
    match &body.urdf {
        agimus_runtime::model::UrdfSource::Text(t) => assert!(t.contains("<link name=\"ground\"")),
        other => panic!("the expanded text is embedded, found {other:?}"),
    }
}
