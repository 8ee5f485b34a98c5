//! `agimus run --live` on loopback: the UR5 example served over Foxglove's WebSocket
//! protocol (`foxglove.sdk.v1`) while it executes. A client (the tests' own, on
//! `std::net`) connects once the URL is printed, subscribes to `/joint_states`, `/scene`
//! and `/controller`, and receives: the scene, latched although it was written before the
//! client came; joint states in CDR with names, at increasing times, paced no faster than
//! `--live-speed`; the controller switches. The run then succeeds and writes its files.
//! Every wait is bounded (reads time out; the run is killed on a panic).

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

mod cli_common;
#[path = "support/websocket.rs"]
mod websocket;

use cli_common::{root, scratch_in};
use websocket::{Message, WebSocket};

/// Kills the run if the test panics.
struct Run(Child);

impl Drop for Run {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The joint names of a `sensor_msgs/msg/JointState` in CDR (little endian, with its
/// 4-byte encapsulation header): header stamp, frame id, then the name sequence.
fn joint_state_names(cdr: &[u8]) -> Vec<String> {
    let body = &cdr[4..];
    let mut at = 8; // stamp: sec (int32), nanosec (uint32)
    let u32_at = |at: usize| u32::from_le_bytes(body[at..at + 4].try_into().unwrap()) as usize;
    let string_at = |at: &mut usize| {
        *at = at.next_multiple_of(4);
        let n = u32_at(*at);
        let s = String::from_utf8(body[*at + 4..*at + 4 + n - 1].to_vec()).unwrap();
        *at += 4 + n;
        s
    };
    let _frame_id = string_at(&mut at);
    at = at.next_multiple_of(4);
    let count = u32_at(at);
    at += 4;
    (0..count).map(|_| string_at(&mut at)).collect()
}

#[test]
fn a_live_viewer_receives_the_run_as_it_executes() {
    let dir = scratch_in("run-live", "ur5");
    let out_dir = dir.join("out");
    let speed = 20.0;
    let child = Command::new(env!("CARGO_BIN_EXE_agimus"))
        .current_dir(root())
        .args([
            "run",
            "--quiet",
            "--seed",
            "2",
            "--live",
            "--live-port",
            "0",
        ])
        .args(["--live-wait", "--live-speed", &speed.to_string()])
        .arg(root().join("examples/ur5-pick-place/task.yaml"))
        .arg("-o")
        .arg(&out_dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("agimus starts");
    let mut run = Run(child);
    let mut stderr = BufReader::new(run.0.stderr.take().unwrap());
    let port: u16 = loop {
        let mut line = String::new();
        let n = stderr.read_line(&mut line).expect("stderr readable");
        assert!(n > 0, "agimus ended without serving the run");
        if let Some(rest) = line.split("ws://127.0.0.1:").nth(1) {
            let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
            break digits.parse().expect("a port in the URL");
        }
    };
    // The rest of stderr is drained so that the run never blocks on a full pipe.
    let drain = std::thread::spawn(move || {
        let mut rest = String::new();
        while stderr.read_line(&mut rest).is_ok_and(|n| n > 0) {}
        rest
    });

    let mut ws = WebSocket::connect(port, "/", Some("foxglove.sdk.v1"), Duration::from_secs(60));
    let mut channels: BTreeMap<String, u64> = BTreeMap::new();
    while !channels.contains_key("/joint_states") {
        let Message::Text(text) = ws.receive() else {
            continue;
        };
        let message: Value = serde_json::from_str(&text).expect("protocol JSON");
        if message["op"] == "advertise" {
            for c in message["channels"].as_array().expect("channels") {
                let topic = c["topic"].as_str().unwrap().to_string();
                channels.insert(topic, c["id"].as_u64().unwrap());
            }
        }
    }
    for topic in ["/scene", "/controller", "/tf"] {
        assert!(
            channels.contains_key(topic),
            "{topic} advertised: {channels:?}"
        );
    }
    let subscriptions: Vec<(u32, &str)> =
        vec![(1, "/joint_states"), (2, "/scene"), (3, "/controller")];
    let subscribe: Vec<Value> = (subscriptions.iter())
        .map(|(id, topic)| json!({"id": id, "channelId": channels[*topic]}))
        .collect();
    ws.send_text(&json!({"op": "subscribe", "subscriptions": subscribe}).to_string());

    let deadline = Instant::now() + Duration::from_secs(300);
    let mut joint_states: Vec<(u64, Instant, Vec<String>)> = Vec::new();
    let (mut scenes, mut switches) = (0, 0);
    loop {
        assert!(
            Instant::now() < deadline,
            "the run did not end within 300 s"
        );
        let bytes = match ws.receive() {
            Message::Binary(b) => b,
            Message::Text(_) => continue,
            Message::Close => break,
        };
        // opcode 1: message data = subscription id (u32), log time (u64 ns), payload.
        if bytes[0] != 1 {
            continue;
        }
        let subscription = u32::from_le_bytes(bytes[1..5].try_into().unwrap());
        let log_time = u64::from_le_bytes(bytes[5..13].try_into().unwrap());
        match subscription {
            1 => joint_states.push((log_time, Instant::now(), joint_state_names(&bytes[13..]))),
            2 => scenes += 1,
            3 => switches += 1,
            other => panic!("a message for subscription {other}"),
        }
    }
    let status = run.0.wait().expect("agimus ends");
    let stderr = drain.join().unwrap();
    assert!(status.success(), "agimus run --live failed: {stderr}");

    assert_eq!(
        scenes, 1,
        "the scene, written before the client came, is latched"
    );
    assert!(switches >= 2, "controller switches received: {switches}");
    assert!(
        joint_states.len() >= 100,
        "joint states received: {}",
        joint_states.len()
    );
    let plan: Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("plan.json")).unwrap()).unwrap();
    let q_names: Vec<&str> = (plan["q_names"].as_array().unwrap().iter())
        .map(|n| n.as_str().unwrap())
        .collect();
    let names = &joint_states[0].2;
    assert!(names.len() >= 6, "the UR5's joints named: {names:?}");
    assert!(
        names.iter().all(|n| q_names.contains(&n.as_str())),
        "JointState names {names:?} are coordinates of the plan {q_names:?}"
    );
    assert!(
        joint_states.windows(2).all(|w| w[0].0 <= w[1].0),
        "log times increase"
    );
    // Paced: the received span of simulated time took at least its share of wall time.
    let (first, last) = (&joint_states[0], joint_states.last().unwrap());
    let simulated_s = (last.0 - first.0) as f64 * 1e-9;
    let wall_s = last.1.duration_since(first.1).as_secs_f64();
    assert!(simulated_s > 1.0, "simulated span {simulated_s} s");
    assert!(
        wall_s >= 0.8 * simulated_s / speed,
        "{simulated_s} s simulated in {wall_s} s of wall time at speed {speed}"
    );
    println!(
        "live: {} joint states over {simulated_s:.2} s simulated, {wall_s:.2} s wall (speed {speed})",
        joint_states.len()
    );
    for file in ["run.mcap", "report.html", "trajectory.csv"] {
        assert!(out_dir.join(file).exists(), "{file} written");
    }
}

#[test]
fn a_live_port_in_use_is_a_clear_error() {
    let dir = scratch_in("run-live", "port-in-use");
    let holder = std::net::TcpListener::bind(("127.0.0.1", 0)).expect("a free port");
    let port = holder.local_addr().unwrap().port().to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_agimus"))
        .current_dir(root())
        .args(["run", "--quiet", "--live", "--live-port", &port])
        .arg(root().join("examples/ur5-pick-place/task.yaml"))
        .arg("-o")
        .arg(dir.join("out"))
        .output()
        .expect("agimus runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("cannot serve the run live on 127.0.0.1:{port}"))
            && stderr.contains("--live-port"),
        "{stderr}"
    );
}
