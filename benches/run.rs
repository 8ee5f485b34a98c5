//! `agimus run` benchmark over 20 seeds per example (seeded noisy starts: the resting
//! objects moved up to 1 cm and 0.1 rad, encoder and marker noise): success rate, the final
//! object error, and the median wall time per stage (estimation, planning, execution, whole
//! run; simulated time excluded since the simulation runs faster than real time).
//!
//! Run: `cargo bench --bench run` (optionally `AGIMUS_BENCH_EXAMPLES=ur5-pick-place`,
//! `AGIMUS_BENCH_SEEDS=20`). Targets: UR5 20/20 and the whole run under 1 s; Talos box flip
//! at least 19/20.

use std::sync::Arc;

use agimus_runtime::exec::system::{run_artifact, RunOptions};
use agimus_runtime::exec::NoObserver;

mod common;

use common::{env_number, examples, load_example, median};

fn main() {
    let seeds: u64 = env_number("SEEDS", 20);
    for name in &examples() {
        let name = name.as_str();
        let Some((artifact, model)) = load_example(name) else {
            continue;
        };
        let model = Arc::new(model);
        let (mut est, mut plan, mut exec, mut total) = (vec![], vec![], vec![], vec![]);
        let (mut solved, mut replans, mut worst_m, mut worst_deg) = (0, 0, 0.0f64, 0.0f64);
        for seed in 0..seeds {
            let options = RunOptions {
                seed,
                start_offset_m: 0.01,
                start_yaw_rad: 0.1,
                ..RunOptions::default()
            };
            let report = match run_artifact(&artifact, model.clone(), &options, &mut NoObserver) {
                Ok(r) => r,
                Err(e) => {
                    println!("{name} seed {seed}: cannot start: {e}");
                    continue;
                }
            };
            println!("{name} seed {seed}: {}", report.summary());
            if report.success {
                solved += 1;
                for e in &report.final_errors {
                    worst_m = worst_m.max(e.position_m);
                    worst_deg = worst_deg.max(e.rotation_deg);
                }
            }
            replans += report.replans;
            est.push(report.timings.estimation_s);
            plan.push(report.timings.planning_s);
            exec.push(report.timings.execution_s);
            total.push(report.timings.total_s);
        }
        println!(
            "{name}: {solved}/{seeds} succeeded, {replans} re-plans in all, worst final error {:.4} m / {:.2} deg; median wall: estimation {:.4} s, planning {:.3} s, execution {:.3} s, whole run {:.3} s",
            worst_m,
            worst_deg,
            median(&mut est),
            median(&mut plan),
            median(&mut exec),
            median(&mut total)
        );
    }
}
