//! End-to-end planning of examples/dual-arm-handover and examples/talos-box-flip.

mod plan_common;

use std::time::Duration;

use agimus_runtime::planner::{plan_artifact, PlanFailure, PlannerSettings};
use plan_common::{check_plan, example};

fn solve(name: &str, seed: u64, budget: Duration) {
    let ex = example(name);
    let s = PlannerSettings {
        time_budget: budget,
        max_iterations: usize::MAX,
        ..PlannerSettings::default()
    };
    let report = match plan_artifact(&ex.model, &ex.graph, &ex.artifact, &s, seed) {
        Ok(r) => r,
        Err(PlanFailure::NotFound { diagnostics }) => panic!("{name}: not solved\n{diagnostics}"),
        Err(e) => panic!("{name}: {e:?}"),
    };
    eprintln!("{}", report.diagnostics);
    for seg in &report.plan.segments {
        eprintln!(
            "{} [{:.3}, {:.3}]",
            seg.transition, seg.start_time_s, seg.end_time_s
        );
    }
    check_plan(&ex, &report.plan, &s);
}

#[test]
fn dual_arm_handover_plan_is_a_valid_walk_on_its_leaves() {
    solve("dual-arm-handover", 1, Duration::from_secs(60));
}

#[test]
fn talos_box_flip_plan_is_a_valid_walk_on_its_leaves() {
    solve("talos-box-flip", 1, Duration::from_secs(60));
}
