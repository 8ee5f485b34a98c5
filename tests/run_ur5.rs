//! End to end: the UR5 pick-and-place runs in the simulated world from seeded noisy starts;
//! it succeeds with the box within 1 cm and 2° of its goal, and survives a 2 cm calibration
//! offset (detected at pregrasp and corrected), a slip and a missed grasp (both re-planned).

mod run_common;

use run_common::*;

#[test]
fn ur5_succeeds_from_a_noisy_start() {
    let report = run("ur5-pick-place", &[], 1, None);
    println!("{}", report.summary());
    assert_success(&report);
    assert_eq!(report.exit_code(), 0);
}

#[test]
fn ur5_recovers_from_a_2_cm_calibration_offset() {
    let report = run("ur5-pick-place", &["calibration:0.02"], 1, None);
    assert_success(&report);
    assert!(
        !report.calibrations.is_empty(),
        "the offset was never detected: {}",
        report.summary()
    );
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
