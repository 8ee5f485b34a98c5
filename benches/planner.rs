//! Planner benchmark over 20 seeds per example: success rate, median planning time (search),
//! median random-shortcut time, roadmap nodes, path lengths before/after the shortcut, and
//! the plan's length in graph states against the graph's shortest state sequence.
//!
//! Run: `cargo bench --bench planner` (optionally `AGIMUS_BENCH_EXAMPLES=ur5-pick-place`,
//! `AGIMUS_BENCH_SEEDS=20`, `AGIMUS_BENCH_BUDGET_S=60`, `AGIMUS_BENCH_GUIDANCE=0` for plain
//! Manipulation-RRT). `ur5-pick-place/hpp-benchmark` is the UR5 problem exactly as HPP's
//! benchmark states it (one handle), the one to compare with HPP 9.0.2 (20 seeds here: 20/20
//! solved, planning median 51.6 ms, 11 roadmap nodes, shortcut median 38.8 ms);
//! `ur5-pick-place` is the example's cube with a handle and a contact per face (25 states).

use std::time::Duration;

use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::planner::{plan_artifact, PlannerSettings};

mod common;

use common::{env_number, examples, load_example, median, EXAMPLES};

fn main() {
    let seeds: u64 = env_number("SEEDS", 20);
    let budget: f64 = env_number("BUDGET_S", 60.0);
    for name in &examples(&format!("ur5-pick-place/hpp-benchmark,{EXAMPLES}")) {
        let name = name.as_str();
        let Some((artifact, model)) = load_example(name) else {
            continue;
        };
        let graph = ConstraintGraph::from_artifact(&artifact).expect("graph");
        let settings = PlannerSettings {
            time_budget: Duration::from_secs_f64(budget),
            max_iterations: usize::MAX,
            state_guidance: env_number("GUIDANCE", PlannerSettings::default().state_guidance),
            ..PlannerSettings::default()
        };
        let (mut plan_ms, mut short_ms, mut nodes) = (Vec::new(), Vec::new(), Vec::new());
        let (mut before, mut after) = (Vec::new(), Vec::new());
        let mut lengthened = 0;
        // States passed through beyond the start, and the fewest any plan could.
        let (mut steps, mut shortest) = (Vec::new(), 0.0);
        let mut solved = 0;
        for seed in 0..seeds {
            match plan_artifact(&model, &graph, &artifact, &settings, seed) {
                Ok(r) => {
                    solved += 1;
                    plan_ms.push(r.search_time.as_secs_f64() * 1e3);
                    short_ms.push(r.shortcut_time.as_secs_f64() * 1e3);
                    nodes.push(r.diagnostics.nodes as f64);
                    before.push(r.shortcut.length_before);
                    after.push(r.shortcut.length_after);
                    let statistics = &r.plan.statistics;
                    steps.push(statistics.state_sequence.len().saturating_sub(1) as f64);
                    shortest = statistics.shortest_state_sequence.len().saturating_sub(1) as f64;
                    if r.shortcut.length_after > r.shortcut.length_before {
                        lengthened += 1;
                    }
                    println!(
                        "{name} seed {seed}: solved in {:.1} ms ({} nodes), shortcut {:.1} ms, length {:.3} -> {:.3}, states {}",
                        r.search_time.as_secs_f64() * 1e3,
                        r.diagnostics.nodes,
                        r.shortcut_time.as_secs_f64() * 1e3,
                        r.shortcut.length_before,
                        r.shortcut.length_after,
                        statistics.state_sequence.join(" > ")
                    );
                }
                Err(e) => println!("{name} seed {seed}: not solved: {e}"),
            }
        }
        let (pmin, pmax) = (
            plan_ms.iter().copied().fold(f64::INFINITY, f64::min),
            plan_ms.iter().copied().fold(0.0, f64::max),
        );
        println!(
            "{name}: {solved}/{seeds} solved; planning median {:.1} ms (min {:.1}, max {:.1}); nodes median {:.0}; shortcut median {:.1} ms; length median {:.3} -> {:.3}; longer after shortcut in {lengthened}/{solved}; state changes median {:.1} (max {:.0}), shortest {shortest:.0}",
            median(&mut plan_ms),
            pmin,
            pmax,
            median(&mut nodes),
            median(&mut short_ms),
            median(&mut before),
            median(&mut after),
            median(&mut steps),
            steps.iter().copied().fold(0.0, f64::max),
        );
    }
}
