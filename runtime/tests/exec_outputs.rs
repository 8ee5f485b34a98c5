//! Output writers: a gantry run with a slip writes plan.json, trajectory.csv, run.mcap,
//! report.json and report.html; the MCAP file is read back with the mcap crate (schemas,
//! message counts), the CSV has consistent rows, the HTML is well-formed XML (and loads in
//! headless Chromium without console errors; skipped without /usr/bin/chromium, except
//! under `CI=true`), and an
//! interrupted run leaves valid files and a page saying where it stopped.

mod exec_support;

use std::collections::BTreeMap;
use std::path::PathBuf;

use agimus_runtime::exec::output::{
    RecorderOptions, RunRecorder, TOPIC_CONTROLLER, TOPIC_EVENTS, TOPIC_JOINTS, TOPIC_TF,
};
use agimus_runtime::exec::{ExecObserver, SupervisorSettings, TickRecord};
use agimus_runtime::math::Se3;
use agimus_runtime::planner::Plan;
use exec_support::graph::*;
use exec_support::*;

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("agimus-exec-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn options() -> RecorderOptions {
    let mut names: Vec<String> = ["x", "y", "z", "qx", "qy", "qz", "qw"]
        .iter()
        .map(|s| format!("robot/root_joint/{s}"))
        .collect();
    names.push("robot/finger".into());
    names.extend(
        ["x", "y", "z", "qx", "qy", "qz", "qw"]
            .iter()
            .map(|s| format!("box/root_joint/{s}")),
    );
    let states = graph()
        .states()
        .map(|(_, s)| (s.name.clone(), s.is_waypoint))
        .collect();
    let mut options =
        RecorderOptions::new("gantry pick-and-place", names, vec![0, 1, 2, 7], states);
    options.task_names = task_names();
    options
}

/// Every task name of the gantry's controllers, first seen first.
fn task_names() -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for t in artifact()
        .controllers
        .iter()
        .flat_map(|c| c.levels.iter().flatten())
    {
        if !names.contains(&t.name) {
            names.push(t.name.clone());
        }
    }
    names
}

fn channel_counts(bytes: &[u8]) -> BTreeMap<String, usize> {
    let mut counts = BTreeMap::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap();
        let encodings = (
            m.channel.message_encoding.as_str(),
            schema.encoding.as_str(),
        );
        match schema.name.as_str() {
            "sensor_msgs/msg/JointState" | "tf2_msgs/msg/TFMessage" => {
                assert_eq!(encodings, ("cdr", "ros2msg"));
                assert_eq!(m.data[..4], [0, 1, 0, 0], "CDR little-endian header");
            }
            "foxglove.Log" => assert_eq!(encodings, ("protobuf", "protobuf")),
            other => panic!("unexpected schema {other}"),
        }
        *counts.entry(m.channel.topic.clone()).or_insert(0) += 1;
    }
    counts
}

#[test]
fn a_run_writes_every_output() {
    let dir = out_dir("full");
    let mut rec = RunRecorder::create(&dir, options()).unwrap();
    let (report, _) = run_gantry(
        &box_on_table(0.5, -0.2, 0.0),
        &default_goal(),
        &["slip:4"],
        3,
        SupervisorSettings::default(),
        &mut rec,
    );
    assert!(rec.take_error().is_none());
    drop(rec);
    assert!(report.success);
    let ticks = (report.simulated_time_s * 1000.0).round() as usize;

    // plan.json: the latest plan, and one file per attempt.
    let plan = Plan::from_json(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    assert!(!plan.segments.is_empty());
    assert!(dir.join("plan.0.json").exists() && dir.join("plan.1.json").exists());

    // MCAP: joint states and transforms at 100 Hz (no model: no scene); one switch per segment.
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary written");
    let topics: Vec<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    for t in [TOPIC_JOINTS, TOPIC_TF, TOPIC_CONTROLLER, TOPIC_EVENTS] {
        assert!(topics.contains(&t), "{t} missing from {topics:?}");
    }
    let counts = channel_counts(&bytes);
    let expected = ticks.div_ceil(10);
    assert!(
        counts[TOPIC_JOINTS].abs_diff(expected) <= 1,
        "{} vs {expected}",
        counts[TOPIC_JOINTS]
    );
    assert_eq!(counts[TOPIC_TF], counts[TOPIC_JOINTS]);
    assert_eq!(counts[TOPIC_CONTROLLER], report.segments_executed);
    assert!(
        counts[TOPIC_EVENTS] >= 5,
        "estimates, grasps, slip, failure, settles"
    );
    let stats = summary.stats.unwrap();
    assert_eq!(stats.message_count as usize, counts.values().sum::<usize>());

    // CSV: header + one row every 10 ticks, all rows the same width, a numeric column per
    // task (empty when the active controller has no such task).
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let tasks = task_names();
    assert_eq!(header.len(), 3 + 15 + tasks.len());
    assert_eq!(header[0], "time_s");
    assert_eq!(header[18], format!("error:{}", tasks[0]));
    let rows: Vec<&str> = lines.collect();
    assert!(rows.len().abs_diff(expected) <= 1);
    for r in &rows {
        let fields: Vec<&str> = r.split(',').collect();
        assert_eq!(fields.len(), header.len(), "{r}");
        let errors = &fields[18..];
        assert!(errors.iter().any(|e| !e.is_empty()), "{r}");
        for e in errors.iter().filter(|e| !e.is_empty()) {
            let _: f64 = e.parse().unwrap_or_else(|_| panic!("{e} in {r}"));
        }
    }
    let last_t: f64 = rows
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(last_t <= report.simulated_time_s + 1e-9);

    // report.json round-trips the report's figures.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["success"], true);
    assert_eq!(json["replans"], 1);
    assert_eq!(json["failures"][0]["kind"], "object_dropped");

    // report.html: well-formed, self-contained, with plots and the graph.
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    check_html(&html);
    assert!(html.contains("SUCCESS") && html.contains("ObjectDropped"));
    chromium_check(&dir.join("report.html"));
    if std::env::var_os("AGIMUS_KEEP_TEST_OUTPUT").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}

fn check_html(html: &str) {
    let doc = roxmltree::Document::parse_with_options(
        html,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .expect("report.html is well-formed XML");
    let svgs = doc.descendants().filter(|n| n.has_tag_name("svg")).count();
    assert!(svgs >= 4, "plots and graph: {svgs} svg elements");
    for n in doc.descendants() {
        for a in n.attributes() {
            assert!(
                !a.value().starts_with("http://") || a.name() == "xmlns",
                "external resource {}",
                a.value()
            );
        }
        // Scripts are inline: nothing is fetched.
        assert!(!n.has_tag_name("link") && !n.has_tag_name("img"));
        if n.has_tag_name("script") {
            assert!(n.attribute("src").is_none(), "an external script");
        }
    }
}

fn chromium_check(path: &std::path::Path) {
    let chromium = std::path::Path::new("/usr/bin/chromium");
    if !chromium.exists() {
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "CI=true and /usr/bin/chromium is absent: the headless browser check cannot run"
        );
        println!("note: /usr/bin/chromium absent, headless browser check skipped");
        return;
    }
    let out = std::process::Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-logging=stderr",
            "--v=0",
            "--dump-dom",
        ])
        .arg(format!("file://{}", path.display()))
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    assert!(dom.contains("agimus run"), "the DOM was rendered");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains("CONSOLE(") && !stderr.contains("Uncaught"),
        "console errors: {stderr}"
    );
}

#[test]
fn an_interrupted_run_leaves_valid_files_and_says_where_it_stopped() {
    let dir = out_dir("interrupted");
    {
        let mut rec = RunRecorder::create(&dir, options()).unwrap();
        let q = vec![0.0; 15];
        let objects = [Se3::identity()];
        let names = ["box".to_string()];
        let task_names = ["posture".to_string()];
        for k in 0..50 {
            rec.on_tick(&TickRecord {
                t_s: k as f64 * 1e-3,
                segment: 0,
                controller: "Loop | f",
                q: &q,
                task_errors: &[1e-3],
                task_errors_by_unit: &[[1e-3, f64::NAN]],
                task_names: &task_names,
                objects: &objects,
                object_names: &names,
                forces: &[0.0],
            });
        }
        // Dropped without on_finish: the run was interrupted.
    }
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    assert!(mcap::Summary::read(&bytes).unwrap().is_some());
    assert_eq!(channel_counts(&bytes)[TOPIC_JOINTS], 5);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 5);
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    check_html(&html);
    assert!(html.contains("INTERRUPTED") && html.contains("interrupted at t = 0.049 s"));
    let _ = std::fs::remove_dir_all(&dir);
}
