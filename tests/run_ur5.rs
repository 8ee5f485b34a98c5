//! End to end: the UR5 pick-and-place runs in the simulated world from seeded noisy starts,
//! every segment executed by its compiled stack of tasks; it succeeds with the box within
//! 1 cm and 2° of its goal, absorbs a 2 cm calibration offset by its visual servo (no
//! re-plan, the gripper within 2 mm of the handle when it closes), and survives a slip and
//! a missed grasp (both re-planned).

mod run_common;

use agimus_runtime::exec::NoObserver;
use run_common::*;

#[test]
fn ur5_succeeds_from_a_noisy_start() {
    let (artifact, model) = example("ur5-pick-place");
    let mut watch = HeldObjectWatch::new(&artifact, model.clone());
    let report = run_with(&artifact, model, &[], 1, &mut watch);
    println!("{}", report.summary());
    assert_success(&report);
    assert_eq!(report.exit_code(), 0);
    assert_executed_by_the_compiled_stacks(&artifact, &report);
    // The physical grip is compliant: the box sags 0.25 mm in the hand, and more while the
    // hand sets it down on the table.
    assert!(
        watch.max_slip_m < 2e-3,
        "the box moved {} m in the hand",
        watch.max_slip_m
    );
}

#[test]
fn ur5_absorbs_a_2_cm_calibration_offset_by_its_servo() {
    let (artifact, model) = example("ur5-pick-place");
    for seed in 0..5 {
        let report = run_with(
            &artifact,
            model.clone(),
            &["calibration:0.02"],
            seed,
            &mut NoObserver,
        );
        assert_success(&report);
        assert_eq!(report.replans, 0, "seed {seed}: {}", report.summary());
        assert!(report.calibrations.is_empty(), "seed {seed}");
        assert!(!report.grasps.is_empty(), "seed {seed}: no grasp");
        for g in &report.grasps {
            assert!(
                g.error_m < 2e-3,
                "seed {seed}: `{}` closed {} m from `{}`",
                g.gripper,
                g.error_m,
                g.handle
            );
        }
    }
}

#[test]
fn ur5_recovers_from_a_slip_by_re_planning() {
    // Segment 2 lifts the box off the table: it slips upright and lands back on the table.
    // (Later, in transit, the hand may carry it tilted: a box that lands on a side the task
    // declares no contact for has fallen, and no state of the graph can describe it.)
    let report = run("ur5-pick-place", &["slip:2"], 1, None);
    assert_success(&report);
    assert!(report.replans >= 1, "{}", report.summary());
    assert!(report.failures.iter().any(|f| f.recovered));
}

#[test]
fn ur5_recovers_from_a_missed_grasp() {
    let report = run("ur5-pick-place", &["miss-grasp:1"], 1, None);
    assert_success(&report);
    assert!(report.replans >= 1, "{}", report.summary());
    assert!(report.faults_without_effect.is_empty());
}

#[test]
fn a_fault_aimed_at_a_segment_that_holds_nothing_is_reported_without_effect() {
    // Segment 0 approaches the box: nothing is held yet, so nothing can slip.
    let report = run("ur5-pick-place", &["slip:0"], 1, None);
    assert_success(&report);
    assert_eq!(report.replans, 0);
    assert_eq!(report.faults_without_effect, vec!["slip:0".to_string()]);
}
