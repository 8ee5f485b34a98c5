//! End-to-end planning of examples/ur5-pick-place (the problem HPP was given).

mod plan_common;

use std::time::Duration;

use agimus_runtime::planner::{plan, plan_artifact, PlannerSettings};
use plan_common::{check_plan, example};

fn settings() -> PlannerSettings {
    PlannerSettings {
        time_budget: Duration::from_secs(60),
        ..PlannerSettings::default()
    }
}

#[test]
fn ur5_pick_and_place_plan_is_a_valid_walk_on_its_leaves() {
    let ex = example("ur5-pick-place");
    let s = settings();
    let report = match plan_artifact(&ex.model, &ex.graph, &ex.artifact, &s, 1) {
        Ok(r) => r,
        Err(e) => panic!(
            "{e}\n{}",
            match &e {
                agimus_runtime::planner::PlanFailure::NotFound { diagnostics } =>
                    diagnostics.to_string(),
                _ => String::new(),
            }
        ),
    };
    eprintln!("{}", report.diagnostics);
    eprintln!(
        "search {:?}, shortcut {:?} ({} -> {}), timing {:?}",
        report.search_time,
        report.shortcut_time,
        report.shortcut.length_before,
        report.shortcut.length_after,
        report.timing_time
    );
    for seg in &report.plan.segments {
        eprintln!(
            "{} [{:.3}, {:.3}] {} samples",
            seg.transition,
            seg.start_time_s,
            seg.end_time_s,
            seg.samples.len()
        );
    }
    check_plan(&ex, &report.plan, &s);
    let last = report.plan.segments.last().unwrap();
    assert_eq!(last.to_state, "free");
}

#[test]
fn ur5_same_seed_gives_the_same_plan_byte_for_byte() {
    let ex = example("ur5-pick-place");
    let s = settings();
    let a = plan(&ex.model, &ex.graph, &ex.artifact, &s, 11)
        .unwrap()
        .to_json();
    let b = plan(&ex.model, &ex.graph, &ex.artifact, &s, 11)
        .unwrap()
        .to_json();
    assert_eq!(a, b);
}
