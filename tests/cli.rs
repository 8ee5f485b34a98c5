//! The `agimus` binary end to end: exit statuses, files written, machine-readable output.
//!
//! Each test works in its own directory under `CARGO_TARGET_TMPDIR`.

use std::path::{Path, PathBuf};

mod cli_common;

use cli_common::{agimus, agimus_to, edited_ur5, text};

fn scratch(name: &str) -> PathBuf {
    cli_common::scratch_in("cli", name)
}

/// The UR5 example with its goal on the table (clear of its edges) but 0.92 m from the arm's
/// base: beyond its reach.
fn unreachable_ur5(dir: &Path) -> PathBuf {
    edited_ur5(dir, |t| {
        t.replace("[0.5, 0.2, 0.0201]", "[0.80, 0.45, 0.0201]")
    })
}

#[test]
fn check_accepts_every_example() {
    for ex in ["ur5-pick-place", "talos-box-flip", "dual-arm-handover"] {
        let out = agimus(&["check", &format!("examples/{ex}/task.yaml")]);
        assert!(out.status.success(), "{ex}: {}", text(&out.stderr));
    }
}

#[test]
fn check_reports_every_error_with_its_place_and_exits_2() {
    let dir = scratch("check-errors");
    let task = edited_ur5(&dir, |t| {
        t.replace(
            "root_joint: fixed\n\nobjects",
            "root_joint: fixed\n    colour: red\n\nobjects",
        )
        .replace(
            "link: base_link\n        pose",
            "link: base_lnk\n        pose",
        )
    });
    let out = agimus(&["check", task.to_str().unwrap(), "--format", "json"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON diagnostics");
    let all = json.to_string();
    assert!(all.contains("colour"), "unknown key not reported: {all}");
    assert!(all.contains("base_lnk"), "unknown link not reported: {all}");
    assert!(
        all.contains("base_link"),
        "no closest name suggested: {all}"
    );
    assert!(all.contains("line"), "no line numbers: {all}");
}

#[test]
fn compile_is_byte_identical_across_runs() {
    let a = scratch("compile-a");
    let b = scratch("compile-b");
    for dir in [&a, &b] {
        let out = agimus_to("compile", "examples/ur5-pick-place/task.yaml", dir, &[]);
        assert!(out.status.success(), "{}", text(&out.stderr));
    }
    for file in ["artifact.json", "graph.dot", "graph.svg"] {
        let x = std::fs::read(a.join(file)).unwrap();
        let y = std::fs::read(b.join(file)).unwrap();
        assert!(x == y, "{file} differs between two compilations");
    }
}

#[test]
fn plan_writes_a_plan_that_starts_and_ends_in_the_problem_states() {
    let dir = scratch("plan-ur5");
    let out = agimus_to(
        "plan",
        "examples/ur5-pick-place/task.yaml",
        &dir,
        &["--seed", "3", "-q", "--format", "json"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    let segments = plan["segments"].as_array().expect("segments");
    assert_eq!(summary["segments"].as_u64(), Some(segments.len() as u64));
    assert_eq!(segments[0]["from_state"], "free");
    assert_eq!(segments[segments.len() - 1]["to_state"], "free");
    assert!(dir.join("artifact.json").exists());
}

#[test]
fn plan_out_of_reach_ends_in_its_budget_with_diagnostics_and_exits_1() {
    let dir = scratch("plan-unreachable");
    let task = unreachable_ur5(&dir);
    let out_dir = dir.join("out");
    let out = agimus_to(
        "plan",
        &task,
        &out_dir,
        &["--budget", "5", "--max-iterations", "300", "-q"],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(!out_dir.join("plan.json").exists());
    let diagnostics = std::fs::read_to_string(out_dir.join("diagnostics.json")).unwrap();
    assert!(
        diagnostics.contains("ur5/gripper > box/handle"),
        "{diagnostics}"
    );
}

#[test]
fn run_on_the_bundled_example_succeeds_and_writes_its_outputs() {
    let dir = scratch("run-ur5");
    let out = agimus_to(
        "run",
        "examples/ur5-pick-place/task.yaml",
        &dir,
        &["-q", "--format", "json"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    for file in [
        "artifact.json",
        "plan.json",
        "trajectory.csv",
        "run.mcap",
        "report.json",
        "report.html",
    ] {
        let path = dir.join(file);
        let len = std::fs::metadata(&path)
            .unwrap_or_else(|_| panic!("{file} missing"))
            .len();
        assert!(len > 0, "{file} is empty");
    }
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["success"], true, "{report}");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(
        !html.contains("src=\"http"),
        "report.html loads from the network"
    );
    let mcap = std::fs::read(dir.join("run.mcap")).unwrap();
    assert_eq!(
        &mcap[..8],
        b"\x89MCAP0\r\n",
        "run.mcap lacks the MCAP magic"
    );
}

#[test]
fn two_physical_runs_with_one_seed_write_the_same_trajectory() {
    // A slip, so the dynamics decide where the box lands: still byte for byte the same.
    let mut trajectories = Vec::new();
    for k in 0..2 {
        let dir = scratch(&format!("run-ur5-determinism-{k}"));
        let out = agimus_to(
            "run",
            "examples/ur5-pick-place/task.yaml",
            &dir,
            &["-q", "--seed", "3", "--inject", "slip:3"],
        );
        assert!(out.status.code().is_some(), "{}", text(&out.stderr));
        let report: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap();
        assert_eq!(report["execution"]["world"], "physical");
        trajectories.push(std::fs::read(dir.join("trajectory.csv")).unwrap());
    }
    assert!(!trajectories[0].is_empty());
    assert!(
        trajectories[0] == trajectories[1],
        "trajectory.csv differs between two runs of seed 3"
    );
}

#[test]
fn run_rejects_an_unknown_fault_with_exit_2() {
    let dir = scratch("run-bad-fault");
    let out = agimus_to(
        "run",
        "examples/ur5-pick-place/task.yaml",
        &dir,
        &["--inject", "earthquake:3", "-q"],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("earthquake"));
}

#[test]
fn commands_reading_a_task_reject_a_missing_file_with_exit_2() {
    for cmd in ["check", "compile", "plan", "run"] {
        let dir = scratch(&format!("missing-{cmd}"));
        let mut args = vec![cmd, "examples/no-such-task.yaml"];
        let d = dir.to_str().unwrap().to_owned();
        if cmd != "check" {
            args.extend(["-o", &d]);
        }
        let out = agimus(&args);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {}", text(&out.stderr));
    }
}

#[test]
fn compile_prune_auto_records_its_evidence_in_the_artifact() {
    let dir = scratch("compile-prune");
    let out = agimus_to(
        "compile",
        "examples/ur5-pick-place/task.yaml",
        &dir,
        &["--prune", "auto", "--prune-tries", "20", "--format", "json"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["pruning"]["tries_per_state"], 20);
    let artifact: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("artifact.json")).unwrap()).unwrap();
    assert_eq!(artifact["pruning"], summary["pruning"]);
    assert_eq!(artifact["pruning"]["states"][0]["verdict"], "feasible");
}

#[test]
fn run_with_an_unreachable_goal_fails_with_a_report_and_exits_1() {
    let dir = scratch("run-unreachable");
    let task = unreachable_ur5(&dir);
    let out_dir = dir.join("out");
    let out = agimus_to(
        "run",
        &task,
        &out_dir,
        &[
            "--plan-budget",
            "3",
            "--max-replans",
            "0",
            "-q",
            "--format",
            "json",
        ],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["success"], false);
    assert!(
        report["stopped"]
            .as_str()
            .is_some_and(|s| s.contains("no plan")),
        "{report}"
    );
    // What was written up to the failure is kept and valid.
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("report.json")).unwrap())
            .unwrap();
    assert_eq!(saved["success"], false);
    assert!(out_dir.join("report.html").exists() && out_dir.join("run.mcap").exists());
}
