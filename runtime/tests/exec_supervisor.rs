//! The supervisor on the gantry (with a posture-tracking test double as executor): nominal
//! run, calibration offset corrected at pregrasp or after a failed approach, slip detected
//! after the next mode change and recovered, missed grasp recovered, and an impossible goal
//! reported as a failure.

mod exec_support;

use agimus_runtime::exec::{FailureKind, NoObserver, ObjectStatus, RunReport, SupervisorSettings};
use exec_support::graph::*;
use exec_support::*;

fn start() -> agimus_runtime::math::Se3 {
    box_on_table(0.5, -0.2, 0.0)
}

/// The run reached its goal (else its summary and failures are shown).
fn assert_succeeded(report: &RunReport) {
    assert!(
        report.success,
        "{}\n{:#?}",
        report.summary(),
        report.failures
    );
}

/// The first calibration correction the run estimated is a translation of 2 cm, within 3 mm.
fn assert_2cm_correction(report: &RunReport) {
    let c = &report.calibrations[0].translation;
    let norm = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    assert!((norm - 0.02).abs() < 0.003, "estimated correction {norm}");
}

#[test]
fn nominal_run_reaches_the_goal() {
    let (report, world) = run_gantry_quiet(&start(), &default_goal(), &[], 1);
    assert_succeeded(&report);
    assert_eq!(report.exit_code(), 0);
    assert_eq!(report.replans, 0);
    assert!(report.failures.is_empty());
    assert_eq!(report.segments_executed, 9);
    let e = &report.final_errors[0];
    assert!(e.position_m < 0.01 && e.rotation_deg < 2.0, "{e:?}");
    assert!(matches!(
        world.object_status(0),
        ObjectStatus::Resting { .. }
    ));
    assert_eq!(
        report.visited_states.first().map(String::as_str),
        Some(FREE)
    );
    assert!(report.visited_states.iter().any(|s| s == GRASP));
    assert_eq!(report.visited_states.last().map(String::as_str), Some(FREE));
    assert!(report.timings.total_s > 0.0 && report.simulated_time_s > 5.0);
}

#[test]
fn calibration_offset_beyond_the_capture_range_is_corrected_at_pregrasp() {
    // The test double does not servo: with a capture range under the 2 cm offset, the
    // pregrasp check corrects the calibration and re-plans before the approach.
    let settings = SupervisorSettings {
        pregrasp_capture_m: 0.005,
        ..SupervisorSettings::default()
    };
    let (report, _) = run_gantry(
        &start(),
        &default_goal(),
        &["calibration:0.02"],
        2,
        settings,
        &mut NoObserver,
    );
    assert_succeeded(&report);
    assert_eq!(report.calibrations.len(), 1);
    assert_eq!(report.failures[0].kind, FailureKind::CalibrationMismatch);
    assert!(report.failures[0].recovered);
    assert_eq!(report.replans, 1);
    assert_2cm_correction(&report);
    let e = &report.final_errors[0];
    assert!(e.position_m < 0.01 && e.rotation_deg < 2.0, "{e:?}");
}

#[test]
fn a_failed_approach_corrects_the_calibration_and_replans() {
    // Inside the capture range the pregrasp check lets the approach go; without a servo the
    // grasp misses, the contact times out, and the supervisor corrects the gripper's
    // calibration from its marker before re-planning.
    let (report, _) = run_gantry_quiet(&start(), &default_goal(), &["calibration:0.02"], 2);
    assert_succeeded(&report);
    assert_eq!(report.failures[0].kind, FailureKind::ControllerFailed);
    assert_eq!(report.failures[0].segment, Some(1));
    assert!(report.failures[0].recovered);
    assert_eq!(report.calibrations.len(), 1);
    assert_2cm_correction(&report);
    assert_eq!(report.replans, 1);
}

#[test]
fn a_slip_stops_its_segment_at_once_and_is_recovered() {
    // Segment 4 is the transit holding the box; it slips halfway and lands on the table:
    // the world reports it, the supervisor stops the segment there and re-plans.
    let (report, world) = run_gantry_quiet(&start(), &default_goal(), &["slip:4"], 3);
    assert_succeeded(&report);
    let f = &report.failures[0];
    assert_eq!(f.kind, FailureKind::ObjectDropped);
    assert_eq!(f.segment, Some(4), "detected in the segment it happened in");
    assert!(f.recovered);
    assert_eq!(report.replans, 1);
    assert!(world
        .events()
        .iter()
        .any(|e| matches!(e.kind, agimus_runtime::exec::WorldEventKind::Slipped { .. })));
    let e = &report.final_errors[0];
    assert!(e.position_m < 0.01 && e.rotation_deg < 2.0, "{e:?}");
}

#[test]
fn missed_grasp_is_recovered_by_replanning() {
    let (report, _) = run_gantry_quiet(&start(), &default_goal(), &["miss-grasp:1"], 4);
    assert_succeeded(&report);
    assert_eq!(report.failures[0].kind, FailureKind::ControllerFailed);
    assert_eq!(report.failures[0].segment, Some(1));
    assert!(report.failures[0].reason.contains("no contact"));
}

#[test]
fn impossible_goal_ends_with_a_failure_report() {
    let goal = box_on_table(1.5, 0.0, 0.0);
    let (report, _) = run_gantry_quiet(&start(), &goal, &[], 5);
    assert!(!report.success);
    assert_eq!(report.exit_code(), 1);
    assert_eq!(report.failures.len(), 1);
    assert_eq!(report.failures[0].kind, FailureKind::PlanningFailed);
    assert!(report.stopped.as_deref().unwrap().contains("no plan"));
    assert_eq!(report.segments_executed, 0);
}
