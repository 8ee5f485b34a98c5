//! Regression tests of the defects a hostile and a careless user found: each reproduces
//! from a bundled example and checks the fixed behaviour end to end through the binary
//! (exit status, message, files left behind).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod cli_common;

use cli_common::{agimus, agimus_in, agimus_to, edited_ur5, root, text};

fn scratch(name: &str) -> PathBuf {
    cli_common::scratch_in("hardening", name)
}

fn code(out: &Output) -> Option<i32> {
    out.status.code()
}

const UR5: &str = "examples/ur5-pick-place/task.yaml";

/// Checks `task` and expects a refusal (exit 2) naming `what`, with a place and a hint.
fn refused(task: &Path, what: &str) {
    let out = agimus(&["check", task.to_str().unwrap(), "--format", "json"]);
    assert_eq!(code(&out), Some(2), "{}", text(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let diags = report["diagnostics"].as_array().unwrap();
    let d = diags
        .iter()
        .find(|d| d["message"].as_str().unwrap_or("").contains(what))
        .unwrap_or_else(|| panic!("no diagnostic says `{what}`: {report:#}"));
    assert!(d["line"].is_u64() && d["column"].is_u64(), "{d:#}");
    assert!(d["help"].as_str().is_some_and(|h| !h.is_empty()), "{d:#}");
}

#[test]
fn bad_time_budgets_are_refused_before_anything_is_written() {
    let dir = scratch("budget");
    std::fs::write(dir.join("artifact.json"), "keep me").unwrap();
    let out_dir = dir.to_str().unwrap();
    for budget in ["-1", "nan", "inf", "1e300", "0"] {
        let flag = format!("--budget={budget}");
        let out = agimus(&["plan", UR5, "-o", out_dir, &flag]);
        assert_eq!(code(&out), Some(2), "{budget}: {}", text(&out.stderr));
        assert!(!text(&out.stderr).contains("panicked"));
        let out = agimus(&["plan", UR5, "-o", out_dir, "--budget", budget]);
        assert_eq!(code(&out), Some(2), "{budget}");
        assert!(
            !text(&out.stderr).contains("-- -1"),
            "{}",
            text(&out.stderr)
        );
        let out = agimus(&["run", UR5, "-o", out_dir, "--plan-budget", budget]);
        assert_eq!(code(&out), Some(2), "{budget}");
    }
    for value in ["nan", "-0.1", "inf"] {
        let out = agimus(&["run", UR5, "-o", out_dir, "--start-offset", value]);
        assert_eq!(code(&out), Some(2), "{value}");
    }
    let out = agimus(&[
        "compile",
        UR5,
        "-o",
        out_dir,
        "--prune",
        "auto",
        "--prune-tries",
        "0",
    ]);
    assert_eq!(code(&out), Some(2));
    assert_eq!(
        std::fs::read_to_string(dir.join("artifact.json")).unwrap(),
        "keep me"
    );
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_agimus"))
        .args(["check", UR5])
        .current_dir(root())
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(code(&out), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("cannot write to standard output"));
}

#[test]
fn explain_grasps_must_be_gripper_equals_handle() {
    for (value, says) in [
        ("a=b=c", "is not GRIPPER=HANDLE"),
        ("ur5/gripper=", "is not GRIPPER=HANDLE"),
        ("ur5/gripper=box/handl", "did you mean `box/handle`"),
        ("ur5/grip=box/handle", "no gripper named"),
    ] {
        let out = agimus(&["explain", UR5, "--grasps", value]);
        assert_eq!(code(&out), Some(2), "{value}");
        assert!(
            text(&out.stderr).contains(says),
            "{value}: {}",
            text(&out.stderr)
        );
    }
}

#[test]
fn a_long_urdf_chain_builds_without_recursion() {
    let dir = scratch("chain");
    let n = 6000;
    let mut urdf = String::from("<robot name=\"c\">");
    for i in 0..n {
        urdf.push_str(&format!("<link name=\"l{i}\"/>"));
    }
    for i in 0..n - 1 {
        urdf.push_str(&format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{i}\"/><child link=\"l{}\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>",
            i + 1
        ));
    }
    urdf.push_str("</robot>");
    std::fs::write(dir.join("chain.urdf"), urdf).unwrap();
    let out = agimus_in(&dir, &["model", "chain.urdf", "--format", "json"]);
    assert_eq!(code(&out), Some(0), "{}", text(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["nq"], n - 1);
}

#[cfg(unix)]
#[test]
fn special_files_as_models_are_refused_at_once() {
    let dir = scratch("special");
    let fifo = dir.join("pipe.urdf");
    let made = Command::new("mkfifo").arg(&fifo).status();
    let fifo_ok = made.map(|s| s.success()).unwrap_or(false);
    assert!(
        fifo_ok || std::env::var_os("CI").is_none(),
        "mkfifo is needed"
    );
    for (name, urdf) in [("zero", "/dev/zero"), ("fifo", "pipe.urdf"), ("dir", "/")] {
        if name == "fifo" && !fifo_ok {
            continue;
        }
        let task = dir.join(format!("{name}.yaml"));
        std::fs::write(
            &task,
            format!("version: 1\nrobots:\n  r: {{urdf: {urdf}}}\n"),
        )
        .unwrap();
        let started = Instant::now();
        let out = agimus_in(&dir, &["check", task.to_str().unwrap()]);
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "{name} blocked"
        );
        assert_eq!(code(&out), Some(2), "{name}");
        assert!(
            text(&out.stderr).contains("not a regular file"),
            "{name}: {}",
            text(&out.stderr)
        );
    }
}

/// An edit of a task file's text.
type Edit = Box<dyn Fn(&str) -> String>;

#[test]
fn accepted_then_failing_inputs_are_refused_by_check() {
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "infinite-bounds",
            Box::new(|t| {
                t.replace(
                    "[[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]]",
                    "[[0.2, .inf], [-0.6, 0.6], [-0.1, 1.0]]",
                )
            }),
            "translation bounds must be finite",
        ),
        (
            "long-xyz",
            Box::new(|t| {
                t.replace(
                    "{xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}",
                    "{xyz: [0.5, -0.2, 0.0201, 7], quat_xyzw: [0, 0, 0, 1]}",
                )
            }),
            "found 4 elements",
        ),
        (
            "long-quaternion",
            Box::new(|t| {
                t.replace(
                    "{xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}",
                    "{xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1, 0]}",
                )
            }),
            "found 5 elements",
        ),
        (
            "zero-mask",
            Box::new(|t| {
                t.replace(
                    "        clearance: 0.05\n",
                    "        clearance: 0.05\n        mask: [0, 0, 0, 0, 0, 0]\n",
                )
            }),
            "mask of zeros",
        ),
        (
            "rules-refuse-free",
            Box::new(|t| {
                t.replace("environment:\n", "rules:\n  - {grasps: {\"ur5/gripper\": \"box/handle\"}, allow: true}\nenvironment:\n")
            }),
            "no rule applies to the initial state `free` (no gripper holds anything)",
        ),
        (
            "clockwise-contact",
            Box::new(|t| {
                t.replace(
                "[[-0.02, -0.02, -0.02], [-0.02, 0.02, -0.02], [0.02, 0.02, -0.02], [0.02, -0.02, -0.02]]",
                "[[0.02, -0.02, -0.02], [0.02, 0.02, -0.02], [-0.02, 0.02, -0.02], [-0.02, -0.02, -0.02]]",
            )
            }),
            "clockwise",
        ),
        (
            "missing-initial-pose",
            Box::new(|t| {
                t.replace(
                    "      box: {xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}   # pose A\n",
                    "      {}\n",
                )
            }),
            "gives no pose of object `box`",
        ),
        (
            "start-outside-bounds",
            Box::new(|t| {
                t.replace(
                    "{xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}   # pose A",
                    "{xyz: [0.95, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}",
                )
            }),
            "outside its translation bounds",
        ),
        (
            "control-character-name",
            Box::new(|t| t.replace("name: ur5-pick-place", "name: \"ur5\\e[31m\"")),
            "control character",
        ),
    ];
    for (name, edit, says) in cases {
        let dir = scratch(&format!("refused-{name}"));
        let task = edited_ur5(&dir, edit);
        refused(&task, says);
    }
}

#[test]
fn models_with_bad_numbers_are_refused_by_check() {
    let dir = scratch("bad-urdf");
    let task = edited_ur5(&dir, |t| {
        t.replace("name: ur5-pick-place", "name: bad-urdf")
    });
    let box_urdf = dir.join("models/box.urdf");
    let urdf = std::fs::read_to_string(&box_urdf).unwrap();
    std::fs::write(
        &box_urdf,
        urdf.replace(
            "<box size=\"0.04 0.04 0.04\"/></geometry>\n    </collision>",
            "<box size=\"0.04 nan 0.04\"/></geometry>\n    </collision>",
        ),
    )
    .unwrap();
    refused(&task, "invalid number");
    let srdf = dir.join("models/ur5.srdf");
    let text0 = std::fs::read_to_string(&srdf).unwrap();
    std::fs::write(&box_urdf, urdf).unwrap();
    if text0.contains("clearance=\"") {
        let at = text0.find("clearance=\"").unwrap() + "clearance=\"".len();
        let end = at + text0[at..].find('"').unwrap();
        let bad = format!("{}-0.5{}", &text0[..at], &text0[end..]);
        std::fs::write(&srdf, bad).unwrap();
        refused(&task, "a clearance is a distance >= 0");
    }
}

#[test]
fn a_huge_quaternion_normalises_to_a_unit_one() {
    let dir = scratch("quat");
    let task = edited_ur5(&dir, |t| {
        t.replace(
            "{xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1]}   # pose A",
            "{xyz: [0.5, -0.2, 0.0201], quat_xyzw: [0, 0, 0, 1e200]}",
        )
    });
    let out = agimus(&[
        "compile",
        task.to_str().unwrap(),
        "-o",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(code(&out), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("1e200"), "{}", text(&out.stderr));
    let artifact = std::fs::read_to_string(dir.join("out/artifact.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&artifact).unwrap();
    let found = doc.to_string();
    assert!(
        !found.contains("[0.0,0.0,0.0,0.0]"),
        "a zero quaternion was written"
    );
}

#[test]
fn odd_files_say_where_they_are_broken() {
    let dir = scratch("odd-files");
    std::fs::write(dir.join("latin1.yaml"), b"version: 1\nname: caf\xe9\n").unwrap();
    let out = agimus_in(&dir, &["check", "latin1.yaml", "--format", "json"]);
    assert_eq!(code(&out), Some(2));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let d = &report["diagnostics"][0];
    assert!(
        d["message"].as_str().unwrap().contains("not UTF-8"),
        "{d:#}"
    );
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(2), Some(10))
    );
    std::fs::write(dir.join("nul.yaml"), b"version: 1\nname: x\0\nrobots: {}\n").unwrap();
    let out = agimus_in(&dir, &["check", "nul.yaml"]);
    assert_eq!(code(&out), Some(2));
    assert!(
        text(&out.stderr).contains("U+0000"),
        "{}",
        text(&out.stderr)
    );
    // A byte-order mark is fine, and `.YAML` is a task file.
    let task = std::fs::read(root().join(UR5)).unwrap();
    let ex = root().join("examples/ur5-pick-place");
    let with_bom = [b"\xEF\xBB\xBF".as_slice(), &task].concat();
    std::fs::write(ex.join("bom-test.YAML"), &with_bom).unwrap();
    let out = agimus(&["check", "examples/ur5-pick-place/bom-test.YAML"]);
    let _ = std::fs::remove_file(ex.join("bom-test.YAML"));
    assert_eq!(code(&out), Some(0), "{}", text(&out.stderr));
}

#[test]
fn an_output_directory_holds_one_run() {
    let dir = scratch("one-run");
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    for stale in [
        "plan.json",
        "plan.1.json",
        "plan.2.json",
        "report.json",
        "trajectory.csv",
    ] {
        std::fs::write(out_dir.join(stale), "stale").unwrap();
    }
    std::fs::write(out_dir.join("notes.txt"), "mine").unwrap();
    let victim = dir.join("victim");
    std::fs::write(&victim, "precious").unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&victim, out_dir.join("graph.dot")).unwrap();
    let out = agimus(&["compile", UR5, "-o", out_dir.to_str().unwrap()]);
    assert_eq!(code(&out), Some(0), "{}", text(&out.stderr));
    let mut left: Vec<String> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(
        left,
        ["artifact.json", "graph.dot", "graph.svg", "notes.txt"]
    );
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    // A second writer is refused while the lock is held (here: by this test's process).
    std::fs::write(
        out_dir.join(".agimus.lock"),
        format!("{}\n", std::process::id()),
    )
    .unwrap();
    let out = agimus(&["compile", UR5, "-o", out_dir.to_str().unwrap()]);
    assert_eq!(code(&out), Some(2));
    assert!(
        text(&out.stderr).contains("being written by another agimus"),
        "{}",
        text(&out.stderr)
    );
    std::fs::remove_file(out_dir.join(".agimus.lock")).unwrap();
}

#[test]
fn a_goal_the_start_meets_plans_no_motion() {
    let dir = scratch("goal-at-start");
    let task = edited_ur5(&dir, |t| {
        let at = t.find("  goal:").unwrap();
        format!("{}  goal: {{}}\n", &t[..at])
    });
    let out_dir = dir.join("out");
    let out = agimus_to("plan", &task, &out_dir, &["-q"]);
    assert_eq!(code(&out), Some(0), "{}", text(&out.stderr));
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("plan.json")).unwrap()).unwrap();
    assert_eq!(
        plan["segments"].as_array().map(Vec::len),
        Some(0),
        "{plan:#}"
    );
}

#[cfg(unix)]
#[test]
fn signals_stop_a_run_and_finish_its_outputs() {
    for (signal, status) in [(libc::SIGINT, 130), (libc::SIGTERM, 143)] {
        let dir = scratch(&format!("signal-{signal}"));
        let out_dir = dir.join("out");
        let child = Command::new(env!("CARGO_BIN_EXE_agimus"))
            .args(["run", "examples/talos-box-flip/task.yaml", "-q", "-o"])
            .arg(&out_dir)
            .current_dir(root())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Once the artifact is written the run is under way.
        let started = Instant::now();
        while !out_dir.join("artifact.json").exists()
            && started.elapsed() < Duration::from_secs(120)
        {
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        // SAFETY: sending a signal to our own child process.
        let _ = unsafe { libc::kill(child.id() as libc::pid_t, signal) };
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(status), "{}", text(&out.stderr));
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("report.json")).unwrap())
                .unwrap();
        assert_eq!(report["success"], false);
        let stopped = report["stopped"].as_str().unwrap();
        assert!(
            stopped.starts_with("stopped by signal at t = "),
            "{stopped}"
        );
        let html = std::fs::read_to_string(out_dir.join("report.html")).unwrap();
        assert!(html.contains("stopped by signal"));
        let mcap = std::fs::read(out_dir.join("run.mcap")).unwrap();
        assert!(mcap.ends_with(b"\x89MCAP0\r\n"), "run.mcap has its footer");
        let csv = std::fs::read_to_string(out_dir.join("trajectory.csv")).unwrap();
        let columns = csv.lines().next().unwrap().split(',').count();
        assert!(csv.ends_with('\n'));
        assert!(csv.lines().all(|l| l.split(',').count() >= columns - 1));
    }
}

#[test]
fn a_model_with_a_mimic_joint_runs() {
    let dir = scratch("mimic");
    let task = edited_ur5(&dir, |t| {
        t.replace("name: ur5-pick-place", "name: ur5-mimic")
    });
    let urdf_path = dir.join("models/ur5.urdf");
    let urdf = std::fs::read_to_string(&urdf_path).unwrap();
    let fingers = r#"  <link name="finger_a"/>
  <link name="finger_b"/>
  <joint name="finger_a_joint" type="prismatic"><parent link="tool0"/><child link="finger_a"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="10"/></joint>
  <joint name="finger_b_joint" type="prismatic"><parent link="tool0"/><child link="finger_b"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="10"/><mimic joint="finger_a_joint"/></joint>
</robot>"#;
    std::fs::write(&urdf_path, urdf.replace("</robot>", fingers)).unwrap();
    let out_dir = dir.join("out");
    let out = agimus(&[
        "run",
        task.to_str().unwrap(),
        "-q",
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(code(&out), Some(0), "{}", text(&out.stderr));
}
