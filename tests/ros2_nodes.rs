//! `agimus serve` and `agimus sim-robot` as separate processes over DDS on the loopback
//! interface: the UR5 example end to end; a silent robot (its process frozen) stops the
//! controller (zero velocity, a reported failure) within a bounded time; and a peer that is
//! not ours (`tests/python/ros2_peer.py` on Cyclone DDS's Python binding, the standard ROS 2
//! type names) plays the robot, receiving our commands and decoding them; an action client
//! that is not ours (`tests/python/ros2_action_client.py`, Cyclone DDS's service framing)
//! sends `serve --goals` goals: one executed, one refused, one canceled while a fourth is
//! turned away.
//!
//! Every test uses its own DDS domain (derived from the process id, so that concurrent runs
//! of this file on one machine do not meet) and only 127.0.0.1; every wait is bounded.
//! Python is `$AGIMUS_PYTHON`, else `python3`; without the `cyclonedds` module the peer test
//! says so, and fails under `CI=true`.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

mod cli_common;

use cli_common::{root, scratch_in, text};

/// The tests of two or more nodes run one at a time: each node keeps a core busy, and a
/// starved robot node would trip the 100 ms watchdog.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

/// A DDS domain of its own for test `k` (0..6) of this process (valid ids are < 233).
fn domain(k: u32) -> String {
    (1 + (std::process::id() % 38) * 6 + k).to_string()
}

/// Cyclone DDS on the loopback interface only, unicast discovery.
const CYCLONE_LOOPBACK: &str = "<CycloneDDS><Domain id=\"any\"><General><Interfaces>\
    <NetworkInterface address=\"127.0.0.1\"/></Interfaces>\
    <AllowMulticast>false</AllowMulticast></General>\
    <Discovery><Peers><Peer address=\"127.0.0.1\"/></Peers>\
    <ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>\
    </Discovery></Domain></CycloneDDS>";

/// `$AGIMUS_PYTHON` (else `python3`) running `tests/python/<script>` on `config`, Cyclone
/// DDS on loopback; `None` (the test says why, and fails under `CI=true`) when Python or
/// its `cyclonedds` module is missing.
fn python_peer(script: &str, config: &Path, name: &'static str) -> Option<Node> {
    let python = std::env::var("AGIMUS_PYTHON").unwrap_or_else(|_| "python3".into());
    let skip = |why: String| {
        assert!(std::env::var("CI").map_or(true, |v| v != "true"), "{why}");
        eprintln!("skipped: {why}");
    };
    let hint = "pip install cyclonedds==11.0.1 (or set AGIMUS_PYTHON)";
    let ok = Command::new(&python)
        .args(["-c", "import cyclonedds"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
    match ok {
        Ok(s) if s.success() => {}
        Ok(_) => {
            skip(format!("`{python}` has no cyclonedds module: {hint}"));
            return None;
        }
        Err(e) => {
            skip(format!("`{python}` cannot be started ({e}): {hint}"));
            return None;
        }
    }
    let child = Command::new(&python)
        .arg(root().join("tests/python").join(script))
        .arg(config)
        .env("CYCLONEDDS_URI", CYCLONE_LOOPBACK)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {name}: {e}"));
    Some(Node { child, name })
}

/// A child process killed when dropped (a failed assertion leaves nothing running).
struct Node {
    child: Child,
    name: &'static str,
}

impl Node {
    fn spawn(name: &'static str, args: &[&str]) -> Node {
        let child = Command::new(env!("CARGO_BIN_EXE_agimus"))
            .args(args)
            .env("NO_COLOR", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {name}: {e}"));
        Node { child, name }
    }

    /// Waits at most `limit` for the process to end; its status, stdout and stderr.
    fn wait(&mut self, limit: Duration) -> (ExitStatus, String, String) {
        let end = Instant::now() + limit;
        loop {
            if let Some(status) = self.child.try_wait().expect("try_wait") {
                let mut out = Vec::new();
                let mut err = Vec::new();
                let _ = self
                    .child
                    .stdout
                    .take()
                    .map(|mut s| s.read_to_end(&mut out));
                let _ = self
                    .child
                    .stderr
                    .take()
                    .map(|mut s| s.read_to_end(&mut err));
                return (status, text(&out), text(&err));
            }
            if Instant::now() > end {
                let _ = self.child.kill();
                let _ = self.child.wait();
                let mut err = Vec::new();
                let _ = self
                    .child
                    .stderr
                    .take()
                    .map(|mut s| s.read_to_end(&mut err));
                panic!(
                    "{} did not end within {limit:?}; stderr:\n{}",
                    self.name,
                    text(&err)
                );
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn signal(&self, signal: i32) {
        // SAFETY: kill(2) on the id of a child this test started and has not reaped.
        let r = unsafe { libc::kill(self.child.id() as libc::pid_t, signal) };
        assert_eq!(r, 0, "cannot signal {}", self.name);
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

fn ur5_task() -> PathBuf {
    root().join("examples/ur5-pick-place/task.yaml")
}

/// The node `name` (`agimus COMMAND`) run as `agimus COMMAND TASK -o OUT --loopback
/// --domain-id DOMAIN FLAGS…`.
fn loopback_node(
    name: &'static str,
    task: &Path,
    out: &Path,
    domain: &str,
    flags: &[&str],
) -> Node {
    let command = name.strip_prefix("agimus ").expect("an agimus command");
    let mut args = vec![
        command,
        task.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--loopback",
        "--domain-id",
        domain,
    ];
    args.extend_from_slice(flags);
    Node::spawn(name, &args)
}

/// `agimus sim-robot TASK -o DIR/sim` on loopback and `domain` (at most 900 s), then `extra`.
fn sim_robot_on(task: &Path, dir: &Path, domain: &str, extra: &[&str]) -> Node {
    let flags = [&["--max-duration", "900", "--format", "json"][..], extra].concat();
    loopback_node("agimus sim-robot", task, &dir.join("sim"), domain, &flags)
}

fn sim_robot(dir: &Path, domain: &str, extra: &[&str]) -> Node {
    sim_robot_on(&ur5_task(), dir, domain, extra)
}

/// `agimus serve TASK -o DIR/serve` on loopback and `domain`, then `extra`.
fn serve_on(task: &Path, dir: &Path, domain: &str, extra: &[&str]) -> Node {
    loopback_node("agimus serve", task, &dir.join("serve"), domain, extra)
}

fn serve(dir: &Path, domain: &str) -> Node {
    serve_on(&ur5_task(), dir, domain, &[])
}

/// The example's deployment file with `line` appended, written into `dir`.
fn example_deployment_with(dir: &Path, line: &str) -> String {
    let example =
        std::fs::read_to_string(root().join("examples/ur5-pick-place/task.deployment.yaml"))
            .unwrap();
    let path = dir.join("test.deployment.yaml");
    std::fs::write(&path, format!("{example}{line}\n")).unwrap();
    path.to_str().unwrap().to_string()
}

fn report(dir: &Path) -> serde_json::Value {
    let path = dir.join("serve/report.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).expect("report.json is JSON")
}

/// Waits for `node` (serve) to end, stops `robot`; asserts that the task succeeded over
/// the middleware: serve's report and the robot's summary.
fn succeeded(mut node: Node, mut robot: Node, dir: &Path) -> (serde_json::Value, String) {
    let (status, out, err) = node.wait(Duration::from_secs(900));
    robot.signal(libc::SIGTERM);
    let (_, robot_out, robot_err) = robot.wait(Duration::from_secs(30));
    assert!(
        status.success(),
        "serve failed ({status}):\n{out}\n{err}\nsim-robot:\n{robot_err}\n{robot_out}"
    );
    let r = report(dir);
    assert_eq!(r["success"], true, "{out}");
    assert_eq!(r["execution"]["world"], "ros2");
    (r, robot_out)
}

/// The summary sim-robot prints at its end (`--format json`).
fn summary(stdout: &str) -> serde_json::Value {
    let line = stdout.lines().last().unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| panic!("summary `{line}`: {e}"))
}

#[test]
fn the_ur5_example_succeeds_over_dds_between_two_processes() {
    let _serial = one_at_a_time();
    let dir = scratch_in("ros2-nodes", "ur5");
    let domain = domain(0);
    let robot = sim_robot(&dir, &domain, &[]);
    let node = serve(&dir, &domain);
    let (r, robot_out) = succeeded(node, robot, &dir);
    let s = summary(&robot_out);
    assert!(s["commands"].as_u64().unwrap() > 1000, "{s}");
    eprintln!("sim-robot: {s}");
    // The held box stays in the hand as planned: the tracker's markers are compared with
    // the arm where it was when they were read (compared with the arm where it had moved
    // since, a carry drifted by 2.5 cm; simulated in one process, 0.6 cm).
    for seg in r["execution"]["segments"].as_array().unwrap() {
        for task in seg["tasks"].as_array().unwrap() {
            let name = task["task"].as_str().unwrap();
            let error = task["max_error"].as_f64().unwrap();
            if name.contains(" holds ") {
                assert!(error < 0.015, "{}: {name} {error} m", seg["transition"]);
            }
        }
    }
}

#[test]
fn the_talos_example_succeeds_over_dds_with_its_base_on_tf() {
    let _serial = one_at_a_time();
    let dir = scratch_in("ros2-nodes", "talos");
    let domain = domain(5);
    let task = root().join("examples/talos-box-flip/task.yaml");
    let robot = sim_robot_on(&task, &dir, &domain, &[]);
    let node = serve_on(&task, &dir, &domain, &[]);
    let (r, robot_out) = succeeded(node, robot, &dir);
    // The base, carried by the legs in the robot node and estimated from its tf, kept the
    // feet where they stood.
    let drift = r["execution"]["max_foot_drift_m"].as_f64().unwrap();
    assert!(drift < 0.01, "feet drifted {drift} m");
    let s = summary(&robot_out);
    assert!(s["commands"].as_u64().unwrap() > 10_000, "{s}");
}

#[test]
fn the_ur5_example_succeeds_with_position_commands_and_a_pose_stamped_box() {
    let _serial = one_at_a_time();
    let dir = scratch_in("ros2-nodes", "position");
    let domain = domain(4);
    // Positions on the command topic; the box from a PoseStamped topic of its own.
    let file = example_deployment_with(
        &dir,
        "command_interface: position\npose_topics: {box: /box_tracker/pose}",
    );
    let robot = sim_robot(&dir, &domain, &["--deployment", &file]);
    let node = serve_on(&ur5_task(), &dir, &domain, &["--deployment", &file]);
    let (_, robot_out) = succeeded(node, robot, &dir);
    // The last command holds the arm where it ended: the start posture of the example.
    let s = summary(&robot_out);
    let last: Vec<f64> = (s["last_command"].as_array().unwrap().iter())
        .map(|v| v.as_f64().unwrap())
        .collect();
    let h = std::f64::consts::FRAC_PI_2;
    let start = [0.0, -h, h, -h, -h, 0.0];
    for (q, q0) in last.iter().zip(start) {
        assert!((q - q0).abs() < 0.05, "{last:?}");
    }
}

#[test]
fn a_silent_robot_stops_the_controller_with_zero_velocity_and_a_failure() {
    let _serial = one_at_a_time();
    let dir = scratch_in("ros2-nodes", "silent");
    let domain = domain(1);
    // The robot's joint states stop 1 s into the motion; it still takes commands.
    let mut robot = sim_robot(&dir, &domain, &["--silent-after", "1"]);
    let mut node = serve(&dir, &domain);
    let (status, out, err) = node.wait(Duration::from_secs(600));
    std::thread::sleep(Duration::from_millis(500));
    robot.signal(libc::SIGTERM);
    let (_, robot_out, robot_err) = robot.wait(Duration::from_secs(30));
    assert_eq!(
        status.code(),
        Some(1),
        "serve must fail:\n{out}\n{err}\n{robot_err}"
    );
    assert!(
        err.contains("the robot stopped answering"),
        "the failure is reported:\n{err}"
    );
    let r = report(&dir);
    let lost: Vec<&serde_json::Value> = (r["failures"].as_array().unwrap().iter())
        .filter(|f| f["kind"] == "robot_lost")
        .collect();
    assert_eq!(lost.len(), 1, "{r}");
    // Detected within the watchdog's 100 ms of silence plus a few control periods.
    let reason = lost[0]["reason"].as_str().unwrap();
    let heard = reason
        .split("nothing heard for ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("no silence in `{reason}`"));
    assert!((0.1..0.5).contains(&heard), "{reason}");
    let s = summary(&robot_out);
    // The last command the robot received is a zero velocity, nothing moves afterwards.
    let last = s["last_command"].as_array().expect("a last command");
    assert_eq!(last.len(), 6, "{s}");
    assert!(last.iter().all(|v| v.as_f64() == Some(0.0)), "{s}");
}

#[test]
fn a_cyclone_dds_peer_receives_our_commands_and_feeds_our_estimator() {
    let _serial = one_at_a_time();
    let dir = scratch_in("ros2-nodes", "cyclone");
    let domain = domain(2);
    // The peer plays the robot with the driver's joint names (the example's deployment).
    let joints = [
        ("shoulder_pan_joint", 0.0),
        ("shoulder_lift_joint", -std::f64::consts::FRAC_PI_2),
        ("elbow_joint", std::f64::consts::FRAC_PI_2),
        ("wrist_1_joint", -std::f64::consts::FRAC_PI_2),
        ("wrist_2_joint", -std::f64::consts::FRAC_PI_2),
        ("wrist_3_joint", 0.0),
    ];
    let config = serde_json::json!({
        "domain_id": domain.parse::<u32>().unwrap(),
        "joints": joints,
        "command_joints": joints.iter().map(|j| j.0).collect::<Vec<_>>(),
        "joint_states": "/joint_states",
        "tf": "/tf",
        "command": "/forward_velocity_controller/commands",
        "events": "agimus/events",
        "world_frame": "world",
        "frames": {"box": [0.5, -0.2, 0.0201, 0.0, 0.0, 0.0, 1.0]},
        "period_s": 0.002,
        "seconds": 25.0,
    });
    let config_path = dir.join("peer.json");
    std::fs::write(&config_path, config.to_string()).unwrap();
    let Some(mut peer) = python_peer("ros2_peer.py", &config_path, "the Cyclone DDS peer") else {
        return;
    };
    let mut node = serve(&dir, &domain);
    let (peer_status, peer_out, peer_err) = peer.wait(Duration::from_secs(120));
    assert!(peer_status.success(), "the peer failed:\n{peer_err}");
    // The peer has gone silent: serve stops on its watchdog (or never saw it: a failure too).
    let (status, out, err) = node.wait(Duration::from_secs(120));
    assert_eq!(
        status.code(),
        Some(1),
        "serve must fail once the peer is gone:\n{out}\n{err}"
    );
    let got: serde_json::Value = serde_json::from_str(peer_out.trim()).expect("peer JSON");
    assert!(
        got["commands"].as_u64().unwrap() > 0,
        "no command decoded: {got}\n{err}"
    );
    assert_eq!(got["lengths"], serde_json::json!([6]), "{got}");
    assert_eq!(got["labels"], serde_json::json!(["velocity"]), "{got}");
    assert_eq!(got["finite"], true, "{got}");
    assert!(
        (got["events"].as_array().unwrap().iter()).any(|e| e == "stage"),
        "our std_msgs/String events decode: {got}"
    );
    assert!(err.contains("the robot stopped answering"), "{err}");
}

#[test]
fn a_cyclone_dds_action_client_has_goals_executed_refused_and_canceled() {
    let _serial = one_at_a_time();
    let dir = scratch_in("ros2-nodes", "goals");
    let domain = domain(3);
    // The example's deployment, for peers on Cyclone DDS (its service framing).
    let deployment = example_deployment_with(&dir, "rmw_implementation: rmw_cyclonedds_cpp");
    let config = serde_json::json!({
        "domain_id": domain.parse::<u32>().unwrap(),
        "action": "/agimus/execute_task",
        "discovery_s": 60.0,
        "goal_timeout_s": 300.0,
        "goals": [
            {},
            {"joints": [["ur5/elbow", 1.0]]},
            {"poses": [["box", [0.5, -0.2, 0.0201, 0.0, 0.0, 0.0, 1.0]]], "cancel_at_transition": true},
        ],
    });
    let config_path = dir.join("client.json");
    std::fs::write(&config_path, config.to_string()).unwrap();
    let mut robot = sim_robot(&dir, &domain, &[]);
    let out = dir.join("serve");
    let mut node = serve_on(
        &ur5_task(),
        &dir,
        &domain,
        &[
            "--deployment",
            &deployment,
            "--goals",
            "--max-goals",
            "3",
            "--format",
            "json",
        ],
    );
    let Some(mut client) = python_peer("ros2_action_client.py", &config_path, "the action client")
    else {
        return;
    };
    let (client_status, client_out, client_err) = client.wait(Duration::from_secs(600));
    let (status, out_text, err) = node.wait(Duration::from_secs(60));
    robot.signal(libc::SIGTERM);
    let (_, robot_out, _) = robot.wait(Duration::from_secs(30));
    assert!(
        client_status.success(),
        "the client failed:\n{client_err}\nserve:\n{err}"
    );
    let got: serde_json::Value = serde_json::from_str(client_out.trim()).expect("client JSON");
    let goals = got["goals"].as_array().unwrap();
    assert_eq!(goals.len(), 3, "{got}");
    // The task's own goal: executed, its feedback following the plan.
    let g = &goals[0];
    assert_eq!(g["accepted"], true, "{g}");
    assert_eq!(g["status"], "succeeded", "{g}\n{err}");
    let states = g["result"]["visited_states"].as_array().unwrap();
    assert_eq!(states.first().unwrap(), "free", "{g}");
    assert!(
        states.iter().any(|s| s == "ur5/gripper grasps box/handle"),
        "{g}"
    );
    let feedback = g["feedback"].as_array().unwrap();
    let stages: Vec<&str> = feedback.iter().map(|f| f[0].as_str().unwrap()).collect();
    for stage in ["estimation", "planning", "execution", "goal_check"] {
        assert!(stages.contains(&stage), "no {stage} feedback: {g}");
    }
    let fed: Vec<&serde_json::Value> = (feedback.iter())
        .map(|f| &f[3])
        .filter(|t| t != &"")
        .collect();
    let mut seen: Vec<&serde_json::Value> = Vec::new();
    for t in fed {
        if seen.last() != Some(&t) {
            seen.push(t);
        }
    }
    let transitions: Vec<&serde_json::Value> = g["result"]["transitions"]
        .as_array()
        .unwrap()
        .iter()
        .collect();
    assert_eq!(
        seen, transitions,
        "the feedback names every transition executed: {g}"
    );
    // A goal the task cannot have: refused with the closest name.
    let g = &goals[1];
    assert_eq!(g["status"], "aborted", "{g}");
    let message = g["result"]["message"].as_str().unwrap();
    assert!(message.contains("unknown joint `ur5/elbow`"), "{message}");
    assert!(message.contains("ur5/elbow_joint"), "{message}");
    // Canceled once executing; a goal sent meanwhile is turned away.
    let g = &goals[2];
    assert_eq!(g["status"], "canceled", "{g}");
    assert_eq!(g["cancel_return_code"], 0, "{g}");
    assert_eq!(g["second_goal_accepted"], false, "{g}");
    let message = g["result"]["message"].as_str().unwrap();
    assert!(
        message.starts_with("canceled by its client at t = "),
        "{message}"
    );
    // serve: one JSON line per goal; two of three did not succeed.
    assert_eq!(status.code(), Some(1), "{out_text}\n{err}");
    let lines: Vec<serde_json::Value> = (out_text.lines())
        .map(|l| serde_json::from_str(l).expect("a JSON line per goal"))
        .collect();
    let ends: Vec<&str> = lines.iter().map(|l| l["end"].as_str().unwrap()).collect();
    assert_eq!(ends, ["succeeded", "aborted", "canceled"], "{out_text}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("goal-1/report.json")).unwrap())
            .unwrap();
    assert_eq!(report["success"], true);
    assert!(!out.join("goal-2").exists(), "a refused goal writes no run");
    assert!(out.join("goal-3/report.json").is_file());
    // The robot was left still.
    let s = summary(&robot_out);
    let last = s["last_command"].as_array().unwrap();
    assert!(last.iter().all(|v| v.as_f64() == Some(0.0)), "{s}");
}

/// `agimus sim-robot` on the UR5 example with deployment file `file`: its exit status and
/// stderr (it stops on the file, before any node is made).
fn sim_robot_with(file: &Path, dir: &Path) -> (Option<i32>, String) {
    let task = ur5_task();
    let out = dir.join("out");
    let mut node = Node::spawn(
        "agimus sim-robot",
        &[
            "sim-robot",
            task.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--deployment",
            file.to_str().unwrap(),
            "--loopback",
        ],
    );
    let (status, _, err) = node.wait(Duration::from_secs(300));
    (status.code(), err)
}

#[test]
fn a_bad_deployment_file_is_reported_with_its_places() {
    let dir = scratch_in("ros2-nodes", "bad-deployment");
    let bad = dir.join("bad.deployment.yaml");
    std::fs::write(
        &bad,
        "version: 1\njoints:\n  ur5/shoulder_pan_jiont: shoulder_pan_joint\ntopics:\n  joint_state: /joint_states\n  velocity_command: /bad//name\nwatchdog_ms: fast\n",
    )
    .unwrap();
    let (status, err) = sim_robot_with(&bad, &dir);
    assert_eq!(status, Some(2), "{err}");
    // The types first: the unknown key with the closest known one, the type error.
    assert!(err.contains("joint_state"), "{err}");
    assert!(err.contains("joint_states"), "{err}");
    assert!(err.contains("watchdog_ms"), "{err}");
    assert!(
        err.contains("bad.deployment.yaml:5:"),
        "line and column of the key:\n{err}"
    );
    // Fixed, the names are checked against the model and ROS 2's rules.
    std::fs::write(
        &bad,
        "version: 1\njoints:\n  ur5/shoulder_pan_jiont: shoulder_pan_joint\ntopics:\n  velocity_command: /bad//name\n",
    )
    .unwrap();
    let (status, err) = sim_robot_with(&bad, &dir);
    assert_eq!(status, Some(2), "{err}");
    assert!(err.contains("bad.deployment.yaml:3:"), "{err}");
    assert!(
        err.contains("ur5/shoulder_pan_joint"),
        "the closest joint:\n{err}"
    );
    assert!(err.contains("bad.deployment.yaml:5:"), "{err}");
    assert!(err.contains("/bad//name"), "{err}");
}
