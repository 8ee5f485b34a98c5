//! The `agimus` binary on the inputs users bring: robot descriptions of the field (their
//! meshes embedded in the artifact, which then runs from an empty directory), xacro files,
//! files given where a task is expected, tasks without a problem, misspelt names in
//! `explain`, and graph golden files (`graph`, `diff-graph`).

use std::path::{Path, PathBuf};
use std::process::Command;

mod cli_common;

use cli_common::{agimus, agimus_in, agimus_to, text};

fn scratch(name: &str) -> PathBuf {
    cli_common::scratch_in("cli-inputs", name)
}

/// The share folder of the PyPI models, or `None` (a failure under `CI=true`).
fn pypi_share() -> Option<PathBuf> {
    let found = std::env::var_os("AGIMUS_PYPI_SHARE")
        .map(PathBuf::from)
        .or_else(|| {
            let out = Command::new("python3")
                .args([
                    "-c",
                    "import sysconfig; print(sysconfig.get_paths()['purelib'])",
                ])
                .output()
                .ok()?;
            Some(PathBuf::from(text(&out.stdout).trim()).join("cmeel.prefix/share"))
        })
        .filter(|p| p.join("example-robot-data").is_dir());
    if found.is_none() {
        let why =
            "the PyPI models are not installed (pip install example-robot-data hpp-environments)";
        assert!(std::env::var("CI").map_or(true, |v| v != "true"), "{why}");
        eprintln!("skipped: {why}");
    }
    found
}

/// The UR5 example with example-robot-data's UR5 (its meshes from the package) in `dir`.
fn real_ur5_task(dir: &Path) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/ur5-pick-place");
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    for file in ["box.urdf", "table.urdf"] {
        std::fs::copy(src.join("models").join(file), models.join(file)).unwrap();
    }
    let task = std::fs::read_to_string(src.join("task.yaml")).unwrap();
    let task = task
        .replace(
            "urdf: models/ur5.urdf",
            "urdf: package://example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf",
        )
        .replace(
            "srdf: models/ur5.srdf",
            "srdf: package://example-robot-data/robots/ur_description/srdf/ur5_gripper.srdf",
        );
    assert!(task.contains("ur5_gripper.srdf"));
    let path = dir.join("task.yaml");
    std::fs::write(&path, task).unwrap();
    path
}

#[test]
fn a_compiled_artifact_plans_in_an_empty_directory() {
    let Some(share) = pypi_share() else { return };
    let dir = scratch("embedded");
    let task = real_ur5_task(&dir);
    let out_dir = dir.join("compiled");
    let share = share.display().to_string();
    let out = agimus_to("compile", &task, &out_dir, &["--package-path", &share]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // Move the artifact alone to an empty directory: no models, no packages.
    let empty = scratch("embedded-alone");
    std::fs::rename(out_dir.join("artifact.json"), empty.join("artifact.json")).unwrap();
    let out = agimus_in(
        &empty,
        &["plan", "artifact.json", "-o", "plan", "--seed", "1"],
    );
    assert!(
        out.status.success(),
        "{}\n{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    assert!(empty.join("plan/plan.json").is_file());
}

#[test]
fn xacro_without_the_program_is_refused_with_the_hint() {
    let dir = scratch("xacro");
    std::fs::write(
        dir.join("arm.urdf.xacro"),
        r#"<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="l" value="1"/><link name="base_link"/></robot>"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("task.yaml"),
        "version: 1\nrobots:\n  arm: {urdf: arm.urdf.xacro}\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_agimus"))
        .args(["check", "task.yaml"])
        .current_dir(&dir)
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("xacro"), "{err}");
    assert!(err.contains("pip install xacro"), "{err}");
}

#[test]
fn a_urdf_given_to_check_says_so() {
    let out = agimus(&["check", "examples/ur5-pick-place/models/ur5.urdf"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("is a URDF"), "{err}");
    assert!(err.contains("agimus model"), "{err}");
}

#[test]
fn plan_refuses_a_task_without_a_problem() {
    let dir = scratch("no-problem");
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/ur5-pick-place");
    let task = std::fs::read_to_string(src.join("task.yaml")).unwrap();
    let cut = task.find("\nproblem:").expect("the example has a problem");
    let task = task[..cut].replace("models/", &format!("{}/models/", src.display()));
    std::fs::write(dir.join("task.yaml"), format!("{task}\n")).unwrap();
    let check = agimus_in(&dir, &["check", "task.yaml"]);
    assert!(check.status.success(), "{}", text(&check.stderr));
    let out = agimus_in(&dir, &["plan", "task.yaml", "-o", "out"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("no goal"), "{err}");
    assert!(err.contains("problem:"), "{err}");
}

#[test]
fn explain_suggests_names_and_answers_json_in_json() {
    let task = "examples/talos-box-flip/task.yaml";
    let out = agimus(&["explain", task, "--grasps", "talos/left_grippr=box/handle1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("talos/left_gripper"), "{err}");
    let out = agimus(&["explain", task, "--state", "free ", "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(doc["error"]["kind"], "unknown_state");
    assert_eq!(doc["error"]["suggestions"][0], "free");
}

#[test]
fn graph_json_is_a_golden_file_diff_graph_compares() {
    let task = "examples/ur5-pick-place/task.yaml";
    let out = agimus(&["graph", task, "--format", "json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let dir = scratch("graph");
    let golden = dir.join("graph.json");
    std::fs::write(&golden, &out.stdout).unwrap();
    let again = agimus(&["graph", task, "--format", "json"]);
    assert_eq!(again.stdout, out.stdout, "canonical: the same bytes twice");
    let same = agimus(&["diff-graph", golden.to_str().unwrap(), task]);
    assert!(same.status.success(), "{}", text(&same.stdout));
    assert!(text(&same.stdout).contains("same graph"));
    // An edited golden file: exit status 1 and the difference by name.
    let mut doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    doc["states"][0]["numerical_constraints"] = serde_json::json!(["place_cup"]);
    std::fs::write(&golden, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
    let differ = agimus(&["diff-graph", golden.to_str().unwrap(), task]);
    assert_eq!(differ.status.code(), Some(1));
    let report = text(&differ.stdout);
    assert!(
        report.contains("+`place_cup`") || report.contains("-`place_cup`"),
        "{report}"
    );
}

#[test]
fn diff_graph_reads_hpp_exports() {
    let golden =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/hpp-golden/ur5_1g_1o_1h.json");
    let out = agimus(&[
        "diff-graph",
        golden.to_str().unwrap(),
        "examples/ur5-pick-place/hpp-benchmark.yaml",
    ]);
    // The example's HPP benchmark problem has HPP's golden inputs (one gripper, one box
    // with one handle and a bottom face, a table top): its graph is HPP's.
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    assert!(text(&out.stdout).contains("same graph: 5 states, 12 transitions"));
}
