//! HPP's benchmark suite (`benches/hpp-suite/`) planned as `agimus plan` plans it (the task's
//! planner settings, release build): per problem and seed, the search time, nodes and the
//! plan's segment count; per problem, solved / median / max search time and the median
//! segment count, printed as a table at the end.
//!
//! Run: `cargo bench --bench hpp_suite` (20 seeds, 60 s per seed). For a quick look:
//! `AGIMUS_SUITE_PROBLEMS=ur3-spheres,pr2-manipulation-two-hand`, `AGIMUS_SUITE_SEEDS=5`,
//! `AGIMUS_SUITE_BUDGET_S=20`, `AGIMUS_SUITE_MAX_ITERATIONS=N` (default: the task's, as the
//! CLI); `AGIMUS_SUITE_VERBOSE=1` also prints each seed's per-transition counts.
//!
//! Models: the PyPI packages (`example-robot-data`, `hpp-environments`; their `share` folder
//! found by `python3` or given as `AGIMUS_PYPI_SHARE`) and `../shared/hpp-suite`, as
//! `benches/hpp-suite/README.md` says. Reference (HPP 9.0.2 here, no path optimiser, 60 s,
//! seeds 1–10): pr2-manipulation-two-hand median 3.32 s, ur3-spheres 7.08 s,
//! baxter-manipulation-boxes 2.92 s (3.02 s with the box x bound widened to 1.2), all 10/10;
//! construction-set: HPP's published mean 30.7 s. Measured with this bench (idle, 2 cores,
//! 20 seeds, 60 s): pr2-manipulation-two-hand 20/20, median 0.15 s; ur3-spheres 20/20,
//! 0.67 s; baxter-manipulation-boxes 20/20, 0.86 s; construction-set 20/20, 0.51 s.
//! ("iterations" are Manipulation-RRT's: a path the state-sequence walk finds takes none.)

use std::path::Path;
use std::time::Duration;

use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::planner::{plan_artifact, PlanFailure, PlannerSettings};

#[allow(dead_code)] // the example loaders serve the other benches
mod common;
#[path = "../compiler/tests/pypi_models/mod.rs"]
mod pypi_models;

use common::{env_var_number, load_task, median};

/// Every problem of `benches/hpp-suite/`.
const PROBLEMS: &str =
    "ur3-spheres,baxter-manipulation-boxes,pr2-manipulation-two-hand,construction-set";

/// One problem's figures over the seeds.
struct Row {
    name: String,
    seeds: u64,
    solved: usize,
    search_s: Vec<f64>,
    segments: Vec<f64>,
    nodes: Vec<f64>,
    /// Why the problem could not be planned at all, when it could not.
    unplannable: Option<String>,
}

fn main() {
    let seeds: u64 = env_var_number("AGIMUS_SUITE_SEEDS", 20);
    let budget: f64 = env_var_number("AGIMUS_SUITE_BUDGET_S", 60.0);
    let verbose = env_var_number("AGIMUS_SUITE_VERBOSE", 0u32) > 0;
    let max_iterations: Option<usize> = std::env::var("AGIMUS_SUITE_MAX_ITERATIONS")
        .ok()
        .and_then(|s| s.parse().ok());
    let Some(share) = pypi_models::share() else {
        return;
    };
    let options = pypi_models::options(&share);
    let problems = std::env::var("AGIMUS_SUITE_PROBLEMS").unwrap_or_else(|_| PROBLEMS.to_owned());
    let suite = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/hpp-suite");
    let mut rows = Vec::new();
    for name in problems.split(',').filter(|s| !s.is_empty()) {
        let mut row = Row {
            name: name.to_owned(),
            seeds,
            solved: 0,
            search_s: Vec::new(),
            segments: Vec::new(),
            nodes: Vec::new(),
            unplannable: None,
        };
        let Some((artifact, model)) =
            load_task(name, &suite.join(name).join("task.yaml"), &options)
        else {
            row.unplannable = Some("the task does not load".to_owned());
            rows.push(row);
            continue;
        };
        let graph = ConstraintGraph::from_artifact(&artifact).expect("graph");
        let mut settings = PlannerSettings::for_artifact(&artifact.planner);
        settings.time_budget = Duration::from_secs_f64(budget);
        if let Some(n) = max_iterations {
            settings.max_iterations = n;
        }
        for seed in 0..seeds {
            match plan_artifact(&model, &graph, &artifact, &settings, seed) {
                Ok(r) => {
                    row.solved += 1;
                    row.search_s.push(r.search_time.as_secs_f64());
                    row.segments.push(r.plan.segments.len() as f64);
                    row.nodes.push(r.diagnostics.nodes as f64);
                    println!(
                        "{name} seed {seed}: solved in {:.2} s ({} iterations, {} nodes), {} segments",
                        r.search_time.as_secs_f64(),
                        r.diagnostics.iterations,
                        r.diagnostics.nodes,
                        r.plan.segments.len(),
                    );
                    if verbose {
                        println!("{}", r.diagnostics);
                    }
                }
                Err(PlanFailure::NotFound { diagnostics: d }) => {
                    println!(
                        "{name} seed {seed}: not solved ({:?} after {:.2} s, {} iterations, {} nodes, {} components, {} states reached)",
                        d.stop_reason,
                        d.elapsed_ms / 1e3,
                        d.iterations,
                        d.nodes,
                        d.components,
                        d.states_reached.len(),
                    );
                    if verbose {
                        println!("{d}");
                    }
                }
                Err(e) => {
                    println!("{name}: cannot be planned: {e}");
                    row.unplannable = Some(e.to_string());
                    break;
                }
            }
        }
        rows.push(row);
    }
    println!();
    println!("budget {budget} s per seed, seeds 0..{seeds}; search time in s");
    println!(
        "{:<28} {:>8} {:>8} {:>8} {:>9} {:>7}",
        "problem", "solved", "median", "max", "segments", "nodes"
    );
    for mut row in rows {
        if let Some(why) = &row.unplannable {
            println!("{:<28} cannot be planned: {why}", row.name);
            continue;
        }
        let solved = format!("{}/{}", row.solved, row.seeds);
        if row.solved == 0 {
            println!(
                "{:<28} {solved:>8} {:>8} {:>8} {:>9} {:>7}",
                row.name, "-", "-", "-", "-"
            );
            continue;
        }
        let max = row.search_s.iter().copied().fold(0.0, f64::max);
        println!(
            "{:<28} {solved:>8} {:>8.2} {:>8.2} {:>9.0} {:>7.0}",
            row.name,
            median(&mut row.search_s),
            max,
            median(&mut row.segments),
            median(&mut row.nodes),
        );
    }
}
