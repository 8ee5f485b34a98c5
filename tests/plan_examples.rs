//! End-to-end planning of examples/dual-arm-handover and examples/talos-box-flip.

mod plan_common;

use std::time::Duration;

use agimus_runtime::planner::{plan_artifact, Plan, PlanFailure, PlannerSettings};
use plan_common::{check_plan, example};

fn solve(name: &str, seed: u64, budget: Duration) -> Plan {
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
    report.plan
}

#[test]
fn dual_arm_handover_plan_is_a_valid_walk_on_its_leaves() {
    solve("dual-arm-handover", 1, Duration::from_secs(60));
}

/// On seed 6 the search puts the bar down on the table between the two arms' grasps; the
/// pass after it hands the bar over instead: from the first grasp to the last release, some
/// gripper holds the bar in every state of the plan.
#[test]
fn the_dual_arm_plan_hands_the_bar_over_where_the_search_put_it_down() {
    let plan = solve("dual-arm-handover", 6, Duration::from_secs(60));
    let ex = example("dual-arm-handover");
    let held: Vec<usize> = (plan.segments.iter())
        .map(|s| {
            ex.graph
                .state(ex.graph.state_by_name(&s.to_state).expect("a state"))
        })
        .filter(|s| !s.is_waypoint)
        .map(|s| s.grasps.iter().flatten().count())
        .collect();
    let first = held.iter().position(|&g| g > 0).expect("a grasp");
    let last = held.iter().rposition(|&g| g > 0).expect("a grasp");
    assert!(held[first..=last].iter().all(|&g| g > 0), "{held:?}");
    assert!(held.contains(&2), "no state with both grasps: {held:?}");
}

#[test]
fn talos_box_flip_plan_is_a_valid_walk_on_its_leaves() {
    solve("talos-box-flip", 1, Duration::from_secs(60));
}
