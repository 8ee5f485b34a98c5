//! The outputs other tools read, read by tools that are not ours: `agimus run` on the UR5
//! example, then `tests/python/read_mcap.py` (the `mcap` package with CRCs checked,
//! `rosbags` with the standard ROS 2 Humble definitions, `mcap-ros2-support`,
//! `mcap-protobuf-support`) on run.mcap and `tests/python/validate_json.py` (`jsonschema`)
//! on its plans; `agimus plan --export joint-trajectory` on the dual-arm example.
//! Python is `$AGIMUS_PYTHON`, else `python3` on the PATH (`.ci/run` puts its virtual
//! environment there); without it or its modules the test says so, and fails under `CI=true`.

use std::path::Path;
use std::process::Command;

mod cli_common;

use cli_common::{agimus_to, root, scratch_in, text};

/// Runs `tests/python/<script>` on `args`; its stdout, or `None` when Python or a module is
/// missing (a failure under `CI=true`). Panics when the script refuses its input.
fn python(script: &str, args: &[&Path]) -> Option<Vec<u8>> {
    let python = std::env::var("AGIMUS_PYTHON").unwrap_or_else(|_| "python3".into());
    let missing = |why: String| {
        let why = format!(
            "{why}: pip install mcap==1.6.0 mcap-ros2-support==0.6.0 \
             mcap-protobuf-support==0.6.0 rosbags==0.11.9 jsonschema==4.26.0 \
             (or set AGIMUS_PYTHON)"
        );
        assert!(std::env::var("CI").map_or(true, |v| v != "true"), "{why}");
        eprintln!("skipped: {why}");
        None
    };
    let out = Command::new(&python)
        .arg(root().join("tests/python").join(script))
        .args(args)
        .output();
    let out = match out {
        Ok(out) => out,
        Err(e) => return missing(format!("`{python}` cannot be started ({e})")),
    };
    match out.status.code() {
        Some(0) => Some(out.stdout),
        Some(2) => missing(text(&out.stderr).trim().to_string()),
        _ => panic!("{script} refused {args:?}:\n{}", text(&out.stderr)),
    }
}

/// The documents are valid instances of `schemas/<schema>`.
fn validate(schema: &str, documents: &[&Path]) {
    let schema = root().join("schemas").join(schema);
    let args: Vec<&Path> = std::iter::once(schema.as_path())
        .chain(documents.iter().copied())
        .collect();
    let _ = python("validate_json.py", &args);
}

#[test]
fn the_run_log_is_read_by_ros2_and_foxglove_readers() {
    let dir = scratch_in("run-logs", "ur5");
    let out_dir = dir.join("out");
    let task = root().join("examples/ur5-pick-place/task.yaml");
    let out = agimus_to("run", &task, &out_dir, &["--quiet"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // The plans: compact, with the coordinate names, valid against their schema.
    let plan = std::fs::read_to_string(out_dir.join("plan.json")).unwrap();
    assert_eq!(plan.lines().count(), 1, "compact by default");
    let plan: serde_json::Value = serde_json::from_str(&plan).unwrap();
    let nq = plan["nq"].as_u64().unwrap() as usize;
    assert_eq!(plan["q_names"].as_array().map(Vec::len), Some(nq));
    assert_eq!(plan["q_names"][0], "ur5/shoulder_pan_joint");
    validate(
        "plan.schema.json",
        &[&out_dir.join("plan.json"), &out_dir.join("plan.0.json")],
    );
    // trajectory.csv: a numeric column per task.
    let csv = std::fs::read_to_string(out_dir.join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let first_task = 3 + nq;
    assert!(
        header[first_task..].iter().all(|h| h.starts_with("error:")),
        "{header:?}"
    );
    for row in csv.lines().skip(1) {
        let fields: Vec<&str> = row.split(',').collect();
        assert_eq!(fields.len(), header.len(), "{row}");
        let errors: Vec<f64> = (fields[first_task..].iter())
            .filter(|e| !e.is_empty())
            .map(|e| e.parse().unwrap())
            .collect();
        assert!(!errors.is_empty(), "{row}");
    }

    let Some(stdout) = python("read_mcap.py", &[&out_dir.join("run.mcap")]) else {
        return;
    };
    let found: serde_json::Value = serde_json::from_slice(&stdout).expect("the reader prints JSON");
    let strings = |key: &str| -> Vec<String> {
        found[key]
            .as_array()
            .unwrap_or_else(|| panic!("{key} in {found}"))
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect()
    };
    // Every scalar joint of the arm, by its qualified name, in every joint state.
    let joints = strings("joint_names");
    for j in ["shoulder_pan_joint", "elbow_joint", "wrist_3_joint"] {
        assert!(joints.contains(&format!("ur5/{j}")), "{j} in {joints:?}");
    }
    // The box and the arm's links move in /tf; the table does not.
    let moving = strings("moving_frames");
    assert!(moving.contains(&"box/base_link".to_string()), "{moving:?}");
    assert!(moving.iter().any(|f| f.starts_with("ur5/")), "{moving:?}");
    assert!(
        !moving.iter().any(|f| f.starts_with("table/")),
        "{moving:?}"
    );
    // The gripper and handle frames are placed once, the scene draws every body.
    let statics = strings("static_frames");
    assert!(statics.contains(&"ur5/gripper".to_string()), "{statics:?}");
    assert!(statics.contains(&"box/handle".to_string()), "{statics:?}");
    assert!(found["scene_primitives"].as_u64().unwrap() >= 3, "{found}");
    // One controller switch per executed segment, as Foxglove log lines.
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("report.json")).unwrap())
            .unwrap();
    let segments = report["segments_executed"].as_u64().unwrap();
    assert_eq!(found["counts"]["/controller"].as_u64(), Some(segments));
    let counts = &found["counts"];
    assert_eq!(counts["/joint_states"], counts["/tf"]);
    let logs = found["logs"].as_array().unwrap();
    assert!(
        logs.iter()
            .any(|l| l["topic"] == "/controller" && l["message"].as_str().unwrap().contains("ur5")),
        "{logs:?}"
    );
}

#[test]
fn a_plan_exports_one_joint_trajectory_per_robot() {
    let dir = scratch_in("run-logs", "export");
    let task = root().join("examples/dual-arm-handover/task.yaml");
    let out = agimus_to(
        "plan",
        &task,
        &dir,
        &[
            "--quiet",
            "--pretty",
            "--seed",
            "1",
            "--export",
            "joint-trajectory",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let plan = std::fs::read_to_string(dir.join("plan.json")).unwrap();
    assert!(plan.lines().count() > 1, "--pretty indents");
    let plan: serde_json::Value = serde_json::from_str(&plan).unwrap();
    let q_names: Vec<&str> = (plan["q_names"].as_array().unwrap().iter())
        .map(|v| v.as_str().unwrap())
        .collect();
    for robot in ["left_arm", "right_arm"] {
        let path = dir.join(format!("trajectory.{robot}.json"));
        let t: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let names: Vec<&str> = (t["joint_names"].as_array().unwrap().iter())
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(names.len(), 6, "{robot}: {names:?}");
        assert!(names.iter().all(|n| n.starts_with(&format!("{robot}/"))));
        let points = t["points"].as_array().unwrap();
        assert!(points.len() > 2);
        let mut last = -1.0;
        for p in points {
            assert_eq!(p["positions"].as_array().unwrap().len(), 6);
            assert_eq!(p["velocities"].as_array().unwrap().len(), 6);
            let d = &p["time_from_start"];
            let t = d["sec"].as_f64().unwrap() + d["nanosec"].as_f64().unwrap() * 1e-9;
            assert!(t > last, "times increase strictly");
            last = t;
        }
        // The first point is the plan's start configuration of those joints.
        let q0 = &plan["segments"][0]["samples"][0]["q"];
        for (k, n) in names.iter().enumerate() {
            let i = q_names.iter().position(|q| q == n).unwrap();
            assert_eq!(points[0]["positions"][k], q0[i], "{n}");
        }
    }
    validate("plan.schema.json", &[&dir.join("plan.json")]);
}
