//! End-to-end planning of examples/dual-arm-handover and examples/talos-box-flip.

mod plan_common;

use std::time::Duration;

use agimus_runtime::graph::StateId;

use agimus_runtime::planner::{plan_artifact, Plan, PlanFailure, PlanReport, PlannerSettings};
use plan_common::{check_plan, example};

fn solve(name: &str, seed: u64, budget: Duration) -> Plan {
    solve_on(
        name,
        seed,
        budget,
        PlannerSettings::default().search_threads,
    )
    .plan
}

/// [`solve`] with the search on `threads` threads; the whole report.
fn solve_on(name: &str, seed: u64, budget: Duration, threads: usize) -> PlanReport {
    let ex = example(name);
    let s = PlannerSettings {
        time_budget: budget,
        max_iterations: usize::MAX,
        search_threads: threads,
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
    report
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
    let ex = example("dual-arm-handover");
    let report = solve_on("dual-arm-handover", 6, Duration::from_secs(60), 1);
    // The grasps held in each non-waypoint state a sequence of transitions enters.
    let held = |to: &mut dyn Iterator<Item = StateId>| -> Vec<usize> {
        to.map(|s| ex.graph.state(s))
            .filter(|s| !s.is_waypoint)
            .map(|s| s.grasps.iter().flatten().count())
            .collect()
    };
    let raw =
        held(&mut (report.raw_path.pieces.iter()).map(|p| ex.graph.transition(p.transition).to));
    let planned = held(
        &mut (report.plan.segments.iter())
            .map(|s| ex.graph.state_by_name(&s.to_state).expect("a state")),
    );
    let handed_over = |held: &[usize]| {
        let first = held.iter().position(|&g| g > 0).expect("a grasp");
        let last = held.iter().rposition(|&g| g > 0).expect("a grasp");
        held[first..=last].iter().all(|&g| g > 0) && held.contains(&2)
    };
    assert!(!handed_over(&raw), "the search already hands over: {raw:?}");
    assert!(handed_over(&planned), "{planned:?}");
}

#[test]
fn talos_box_flip_plan_is_a_valid_walk_on_its_leaves() {
    solve("talos-box-flip", 1, Duration::from_secs(60));
}

/// The search's threads change its speed, never its plan: the real contexts answer alike
/// whichever thread works out which extension.
#[test]
fn the_plan_is_the_same_on_one_thread_and_on_three() {
    for (name, seed) in [("dual-arm-handover", 2), ("talos-box-flip", 3)] {
        let one = solve_on(name, seed, Duration::from_secs(60), 1);
        let three = solve_on(name, seed, Duration::from_secs(60), 3);
        assert_eq!(
            one.plan.to_json(),
            three.plan.to_json(),
            "{name} seed {seed}"
        );
    }
}
