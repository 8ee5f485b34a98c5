//! `agimus run` benchmark: every example × fault over 20 seeds, as `agimus run --seed S
//! --inject F` runs them (seeded start perturbation of 1 cm / 0.1 rad, sensor noise), printed
//! as a table: successes, median re-plans, median wall time of the whole run and of its
//! execution stage, the medians of each run's controller tick time (median and p99, µs) and
//! of its dynamics step (median, µs; the physical world, the default).
//!
//! Run: `cargo bench --bench run` (optionally `AGIMUS_BENCH_EXAMPLES=ur5-pick-place`,
//! `AGIMUS_BENCH_FAULTS=none,slip:3`, `AGIMUS_BENCH_SEEDS=20`, `AGIMUS_BENCH_VERBOSE=1` for a
//! line per run, `AGIMUS_BENCH_WORLD=kinematic` for the kinematic world). Targets: see the README's execution section.

use std::sync::Arc;

use agimus_runtime::exec::system::{run_artifact, RunOptions, WorldKind};
use agimus_runtime::exec::{FaultSet, NoObserver};

mod common;

use common::{env_number, examples, load_example, median, EXAMPLES};

const FAULTS: &str = "none,calibration:0.02,noise:0.005,bias:0.01,slip:3,miss-grasp:1";

fn main() {
    let seeds: u64 = env_number("SEEDS", 20);
    let verbose = env_number("VERBOSE", 0u32) > 0;
    let faults: Vec<String> = std::env::var("AGIMUS_BENCH_FAULTS")
        .unwrap_or_else(|_| FAULTS.to_owned())
        .split(',')
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect();
    let world_kind = match std::env::var("AGIMUS_BENCH_WORLD").as_deref() {
        Ok("kinematic") => WorldKind::Kinematic,
        _ => WorldKind::Physical,
    };
    let mut table = Vec::new();
    for name in &examples(EXAMPLES) {
        let name = name.as_str();
        let Some((artifact, model)) = load_example(name) else {
            continue;
        };
        let model = Arc::new(model);
        for fault in &faults {
            let set = if fault == "none" {
                FaultSet::default()
            } else {
                match FaultSet::parse(std::slice::from_ref(fault)) {
                    Ok(s) => s,
                    Err(e) => {
                        println!("{fault}: {e}");
                        continue;
                    }
                }
            };
            let (mut solved, mut replans, mut wall) = (0, vec![], vec![]);
            let (mut tick_median, mut tick_p99) = (vec![], vec![]);
            let (mut execution, mut physics) = (vec![], vec![]);
            let mut failed = Vec::new();
            for seed in 0..seeds {
                let options = RunOptions {
                    seed,
                    faults: set.clone(),
                    start_offset_m: 0.01,
                    start_yaw_rad: 0.1,
                    world_kind,
                    ..RunOptions::default()
                };
                let report = match run_artifact(&artifact, model.clone(), &options, &mut NoObserver)
                {
                    Ok(r) => r,
                    Err(e) => {
                        println!("{name} {fault} seed {seed}: cannot start: {e}");
                        failed.push(seed);
                        continue;
                    }
                };
                if verbose {
                    println!("{name} {fault} seed {seed}: {}", report.summary());
                }
                if report.success {
                    solved += 1;
                } else {
                    failed.push(seed);
                }
                replans.push(report.replans as f64);
                wall.push(report.timings.total_s);
                execution.push(report.timings.execution_s);
                if let Some(t) = &report.execution.physics_step_us {
                    physics.push(t.median);
                }
                if let Some(t) = &report.execution.statistics.tick_time_us {
                    tick_median.push(t.median);
                    tick_p99.push(t.p99);
                }
            }
            let row = format!(
                "| {name} | {fault} | {solved}/{seeds} | {:.0} | {:.3} s | {:.3} s | {:.1} / {:.1} µs | {} | {} |",
                median(&mut replans),
                median(&mut wall),
                median(&mut execution),
                median(&mut tick_median),
                median(&mut tick_p99),
                if physics.is_empty() {
                    "—".to_owned()
                } else {
                    format!("{:.1} µs", median(&mut physics))
                },
                if failed.is_empty() {
                    "—".to_owned()
                } else {
                    failed
                        .iter()
                        .map(u64::to_string)
                        .collect::<Vec<_>>()
                        .join(" ")
                }
            );
            println!("{row}");
            table.push(row);
        }
    }
    println!();
    println!("| example | fault | succeeded | median re-plans | median wall | median execution | tick median / p99 | dynamics step median | failed seeds |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for row in &table {
        println!("{row}");
    }
}
