//! A hostile user's corpus, made fresh by this test: seeded mutations of the bundled
//! examples (task files, URDFs, artifacts, command-line values, odd paths) run through the
//! `agimus` binary. Every command must end by itself within its deadline with status 0, 1
//! or 2 — no panic (101), no abort or crash (a signal), no hang — and an invalid input must
//! say why on stderr. The count of each outcome is printed (`cargo test -- --nocapture`).
//!
//! The corpus is reproducible: one seed, a small xorshift generator, the mutations in a
//! fixed order.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Seed of the corpus.
const SEED: u64 = 0x5eed_c0ff_ee17;
/// Mutated task files per example.
const TASK_MUTANTS: usize = 60;
/// Longest a command may take (debug build, a busy machine).
const DEADLINE: Duration = Duration::from_secs(60);

/// xorshift64*: enough randomness for choosing mutations, reproducible everywhere.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// How a command ended.
#[derive(Debug, PartialEq, Eq)]
enum Outcome {
    Status(i32),
    Panic,
    Signal(i32),
    Hang,
}

struct Run {
    outcome: Outcome,
    stderr: String,
    /// What it printed on stdout (`--format json` diagnostics go there).
    stdout: String,
}

fn agimus(args: &[&str], dir: &Path) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_agimus"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the agimus binary starts");
    let read_all = |mut stream: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut text = Vec::new();
            let _ = stream.read_to_end(&mut text);
            String::from_utf8_lossy(&text).into_owned()
        })
    };
    let out_reader = read_all(Box::new(child.stdout.take().expect("piped stdout")));
    let reader = read_all(Box::new(child.stderr.take().expect("piped stderr")));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break Some(status);
        }
        if start.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let stderr = reader.join().unwrap_or_default();
    let stdout = out_reader.join().unwrap_or_default();
    let outcome = match status {
        None => Outcome::Hang,
        Some(s) => match s.code() {
            Some(101) => Outcome::Panic,
            Some(c) => Outcome::Status(c),
            None => {
                #[cfg(unix)]
                let signal = std::os::unix::process::ExitStatusExt::signal(&s).unwrap_or(0);
                #[cfg(not(unix))]
                let signal = 0;
                Outcome::Signal(signal)
            }
        },
    };
    Run {
        outcome,
        stderr,
        stdout,
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("mutation")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

/// Copies an example's models into `dir/models`.
fn copy_models(example: &Path, dir: &Path) {
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    for entry in std::fs::read_dir(example.join("models")).unwrap() {
        let entry = entry.unwrap();
        if entry.path().is_file() {
            std::fs::copy(entry.path(), models.join(entry.file_name())).unwrap();
        }
    }
}

/// Hostile replacements of a number.
const NUMBERS: &[&str] = &[
    "nan",
    ".nan",
    "-1",
    "1e300",
    "-1e300",
    ".inf",
    "-.inf",
    "0",
    "1e-320",
    "99999999999999999999",
    "0x7fffffffffffffff",
    "\"1\"",
    "[]",
    "{}",
    "~",
    "true",
];

/// Hostile bytes to insert.
const BYTES: &[&[u8]] = &[
    b"\0",
    b"\xff\xfe",
    b"\x1b[31m",
    b"\t",
    b"\xEF\xBB\xBF",
    b"&a [1, *a]",
    b"*nope",
    b"!!binary",
    b"---\n",
    b"? [a]\n: b\n",
    b"\"\\u0000\"",
    b"{",
    b"]",
    b"\r",
];

/// One mutation of a task file's text.
fn mutate(text: &str, rng: &mut Rng) -> Vec<u8> {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let n = lines.len().max(1);
    match rng.below(9) {
        0 => {
            let _ = lines.remove(rng.below(n).min(lines.len() - 1));
        }
        1 => {
            let i = rng.below(n).min(lines.len() - 1);
            let line = lines[i].clone();
            lines.insert(i, line);
        }
        2 => {
            let (i, j) = (rng.below(n) % lines.len(), rng.below(n) % lines.len());
            lines.swap(i, j);
        }
        3 => {
            // A number replaced by a hostile value.
            let i = rng.below(n) % lines.len();
            let line = &lines[i];
            let starts: Vec<usize> = line
                .char_indices()
                .filter(|&(k, c)| {
                    (c.is_ascii_digit() || c == '-')
                        && line[..k]
                            .chars()
                            .last()
                            .is_none_or(|p| matches!(p, ' ' | '[' | ','))
                })
                .map(|(k, _)| k)
                .collect();
            if let Some(&s) = starts.get(rng.below(starts.len().max(1))) {
                let end = line[s..]
                    .find([',', ']', '}', ' '])
                    .map_or(line.len(), |e| s + e);
                let mut l = line.clone();
                let value: &&str = rng.pick(NUMBERS);
                l.replace_range(s..end, value);
                lines[i] = l;
            }
        }
        4 => {
            let i = rng.below(n) % lines.len();
            let indent = " ".repeat(rng.below(5));
            lines[i] = format!("{indent}{}", lines[i].trim_start());
        }
        5 => {
            // A key's first letter changed (a typo).
            let i = rng.below(n) % lines.len();
            if let Some(k) = lines[i].find(|c: char| c.is_ascii_alphabetic()) {
                let mut l = lines[i].clone();
                l.replace_range(k..k + 1, "q");
                lines[i] = l;
            }
        }
        6 => {
            // Truncated somewhere.
            let mut bytes = text.as_bytes().to_vec();
            bytes.truncate(rng.below(bytes.len()));
            return bytes;
        }
        7 => {
            let mut bytes = text.as_bytes().to_vec();
            let at = rng.below(bytes.len());
            let insert = rng.pick(BYTES);
            let _ = bytes.splice(at..at, insert.iter().copied());
            return bytes;
        }
        _ => {
            // Two mutations.
            let once = String::from_utf8_lossy(&mutate(text, rng)).into_owned();
            return mutate(&once, rng);
        }
    }
    (lines.join("\n") + "\n").into_bytes()
}

/// Hand-made hostile task files (resource bounds).
fn hostile_tasks() -> Vec<(&'static str, Vec<u8>)> {
    let bomb = {
        let mut t = String::from("version: 1\na0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for i in 1..10 {
            let p = i - 1;
            t.push_str(&format!(
                "a{i}: &a{i} [*a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}]\n"
            ));
        }
        t.into_bytes()
    };
    let deep = format!(
        "version: 1\nname: {}{}\n",
        "[".repeat(5000),
        "]".repeat(5000)
    )
    .into_bytes();
    let long_line = {
        let mut t = String::from("version: 1\nname: x\nrobots: {r: {urdf: r.urdf, q: [");
        for i in 0..100_000 {
            t.push_str(&format!("{i}, "));
        }
        t.push_str("0]}}\n");
        t.into_bytes()
    };
    let many_keys = {
        let mut t = String::from("version: 1\nname: x\n");
        for i in 0..20_000 {
            t.push_str(&format!("unknown_{i}: {i}\n"));
        }
        t.into_bytes()
    };
    vec![
        ("alias-bomb", bomb),
        ("deep-nesting", deep),
        ("long-line", long_line),
        ("many-unknown-keys", many_keys),
        ("empty", Vec::new()),
        ("nul", b"version: 1\0name: x\n".to_vec()),
        ("not-utf8", b"version: 1\nname: \xc3\x28\n".to_vec()),
    ]
}

/// Tally of outcomes.
#[derive(Default, Debug)]
struct Tally {
    runs: usize,
    ok: usize,
    failed: usize,
    invalid: usize,
    bad: Vec<String>,
}

impl Tally {
    fn record(&mut self, what: &str, run: &Run) {
        self.runs += 1;
        match &run.outcome {
            Outcome::Status(0) => self.ok += 1,
            Outcome::Status(1) => self.failed += 1,
            Outcome::Status(2) => {
                self.invalid += 1;
                if run.stderr.trim().is_empty() && !run.stdout.contains("\"help\"") {
                    self.bad.push(format!("{what}: exit 2 without a message"));
                }
            }
            other => self.bad.push(format!(
                "{what}: {other:?}\n{}",
                run.stderr.lines().take(8).collect::<Vec<_>>().join("\n")
            )),
        }
        if run.stderr.contains("panicked") {
            self.bad.push(format!("{what}: a panic message on stderr"));
        }
    }
}

#[test]
fn a_fresh_mutation_corpus_ends_cleanly() {
    let mut rng = Rng(SEED);
    let mut tally = Tally::default();
    for ex in ["ur5-pick-place", "talos-box-flip", "dual-arm-handover"] {
        let src = example(ex);
        let dir = scratch(ex);
        copy_models(&src, &dir);
        let task = std::fs::read_to_string(src.join("task.yaml")).unwrap();
        for k in 0..TASK_MUTANTS {
            let name = format!("mutant-{k}.yaml");
            std::fs::write(dir.join(&name), mutate(&task, &mut rng)).unwrap();
            let what = format!("{ex}/{name}");
            let run = agimus(&["check", &name], &dir);
            tally.record(&format!("check {what}"), &run);
            let run = agimus(&["check", &name, "--format", "json"], &dir);
            tally.record(&format!("check --format json {what}"), &run);
        }
    }
    let dir = scratch("hostile");
    for (name, bytes) in hostile_tasks() {
        let file = format!("{name}.yaml");
        std::fs::write(dir.join(&file), bytes).unwrap();
        let run = agimus(&["check", &file], &dir);
        assert_eq!(run.outcome, Outcome::Status(2), "{name}: {}", run.stderr);
        tally.record(&format!("check {name}"), &run);
    }
    // Special files and odd paths as inputs.
    for input in [
        "/dev/zero",
        "/dev/null",
        "/",
        "does-not-exist.yaml",
        "/proc/self/status",
    ] {
        let run = agimus(&["check", input], &dir);
        tally.record(&format!("check {input}"), &run);
        let run = agimus(&["plan", input, "-o", "out-special"], &dir);
        tally.record(&format!("plan {input}"), &run);
    }
    // Hostile command-line values.
    let ur5 = example("ur5-pick-place").join("task.yaml");
    let ur5 = ur5.to_str().unwrap();
    for args in [
        vec!["plan", ur5, "-o", "o1", "--budget", "-1"],
        vec!["plan", ur5, "-o", "o1", "--budget", "nan"],
        vec!["plan", ur5, "-o", "o1", "--budget", "inf"],
        vec!["plan", ur5, "-o", "o1", "--budget=1e300"],
        vec!["plan", ur5, "-o", "o1", "--max-iterations", "0"],
        vec!["run", ur5, "-o", "o2", "--plan-budget", "-5"],
        vec!["run", ur5, "-o", "o2", "--start-offset", "nan"],
        vec!["run", ur5, "-o", "o2", "--inject", "slip:nan"],
        vec!["run", ur5, "-o", "o2", "--inject", "calibration:-1"],
        vec![
            "compile",
            ur5,
            "-o",
            "o3",
            "--prune",
            "auto",
            "--prune-tries",
            "0",
        ],
        vec!["explain", ur5, "--grasps", "a=b=c"],
        vec!["explain", ur5, "--grasps", "ur5/gripper="],
        vec!["explain", ur5, "--grasps", "ur5/gripper=box/handl"],
        vec!["model", ur5, "--fk", "nowhere"],
    ] {
        let run = agimus(&args, &dir);
        assert_eq!(run.outcome, Outcome::Status(2), "{args:?}: {}", run.stderr);
        tally.record(&args.join(" "), &run);
    }
    // Mutated artifacts: compile the UR5 example, then edit its JSON.
    let run = agimus(&["compile", ur5, "-o", "compiled"], &dir);
    assert_eq!(run.outcome, Outcome::Status(0), "{}", run.stderr);
    let artifact = std::fs::read_to_string(dir.join("compiled/artifact.json")).unwrap();
    for k in 0..12 {
        let mutant = mutate(&artifact, &mut rng);
        let adir = dir.join(format!("artifact-{k}"));
        std::fs::create_dir_all(&adir).unwrap();
        std::fs::write(adir.join("artifact.json"), mutant).unwrap();
        let a = adir.to_str().unwrap();
        let run = agimus(&["plan", a, "-o", a, "--budget", "2", "-q"], &dir);
        tally.record(&format!("plan artifact-{k}"), &run);
    }
    println!(
        "mutation corpus (seed {SEED:#x}): {} commands: {} succeeded, {} failed (exit 1), {} refused as invalid (exit 2), {} panics/aborts/hangs",
        tally.runs,
        tally.ok,
        tally.failed,
        tally.invalid,
        tally.bad.len()
    );
    assert!(tally.bad.is_empty(), "{}", tally.bad.join("\n\n"));
}
