//! The simulated world: manifold integration, attach, carry, release, settle, fall, and
//! the calibration, slip and miss-grasp faults.

mod exec_support;

use agimus_runtime::exec::{
    FaultSet, GripperCommand, ObjectStatus, SimWorld, WorldEventKind, WorldSettings,
};
use agimus_runtime::math::{exp3, Se3};
use exec_support::*;
use nalgebra::Vector3;

const CLOSE: GripperCommand = GripperCommand::Close { speed: 2.0 };
const OPEN: GripperCommand = GripperCommand::Open { speed: 2.0 };

fn world(q0: &[f64], faults: &[&str]) -> SimWorld {
    SimWorld::new(
        Box::new(Gantry::new()),
        scene(),
        q0,
        WorldSettings::default(),
        FaultSet::parse(faults).unwrap(),
        7,
    )
    .unwrap()
}

fn run(w: &mut SimWorld, v: &[f64], cmd: GripperCommand, steps: usize) {
    for _ in 0..steps {
        w.step(v, &[cmd]);
    }
}

/// v of the mechanism: robot twist (body frame), finger, box.
fn robot_v(linear: [f64; 3], angular: [f64; 3]) -> Vec<f64> {
    let mut v = vec![0.0; 13];
    v[..3].copy_from_slice(&linear);
    v[3..6].copy_from_slice(&angular);
    v
}

#[test]
fn free_flyer_integration_follows_the_exponential() {
    let x_wo = box_on_table(0.5, 0.0, 0.0);
    let x_wg0 = Se3::from_translation(Vector3::new(0.3, 0.1, 0.4));
    let mut w = world(&config(&x_wg0, 0.0, &x_wo), &[]);
    // Constant body twist for 1 s: pure rotation about the body z axis at 0.5 rad/s,
    // plus a body-frame linear velocity: the exact result is X0 · exp(twist).
    let v = robot_v([0.0, 0.0, 0.0], [0.0, 0.0, 0.5]);
    run(&mut w, &v, GripperCommand::Hold, 1000);
    let g = w.gripper_pose(0);
    let expected = exp3(&Vector3::new(0.0, 0.0, 0.5));
    assert!((g.rotation - expected).norm() < 1e-9);
    assert!((g.translation - x_wg0.translation).norm() < 1e-12);
    // Quaternion stays unit.
    let q = w.q();
    let n: f64 = (3..7).map(|i| q[i] * q[i]).sum::<f64>().sqrt();
    assert!((n - 1.0).abs() < 1e-12);
    // The box did not move (objects are not actuated even if v says so).
    assert!((w.object_pose(0).translation - x_wo.translation).norm() < 1e-12);
}

#[test]
fn grasp_carry_release_settle() {
    let x_wo = box_on_table(0.5, 0.1, 0.3);
    let mut w = world(&config(&gripper_at_handle(&x_wo, 0.0), 0.0, &x_wo), &[]);
    assert!(matches!(
        w.object_status(0),
        ObjectStatus::Resting {
            support: 0,
            face: 0
        }
    ));
    // Close: contact at closure 0.6 after 0.3 s, then the force rises.
    run(&mut w, &[0.0; 13], CLOSE, 400);
    assert_eq!(w.held_handle(0), Some(0));
    assert!((w.gripper_closure(0) - 0.6).abs() < 1e-12);
    assert!(
        (w.q()[7] - 0.4 * 0.04).abs() < 1e-12,
        "finger follows the closure"
    );
    assert!(w.gripper_force(0) > 10.0);
    assert!(matches!(
        w.object_status(0),
        ObjectStatus::Held { gripper: 0 }
    ));
    // Lift 10 cm along world z: the gripper's x axis points down (-z), so body x = -0.1.
    run(
        &mut w,
        &robot_v([-0.1, 0.0, 0.0], [0.0; 3]),
        GripperCommand::Hold,
        1000,
    );
    let lifted = w.object_pose(0);
    assert!(
        (lifted.translation.z - (HALF + 0.1)).abs() < 1e-9,
        "{}",
        lifted.translation.z
    );
    // Open: the squeeze goes first, then the contact breaks and the box drops 10 cm and
    // settles flat on the table where it was, yaw kept.
    run(&mut w, &[0.0; 13], OPEN, 500);
    assert_eq!(w.held_handle(0), None);
    assert_eq!(w.gripper_force(0), 0.0);
    let settled = w.object_pose(0);
    assert!((settled.translation - x_wo.translation).norm() < 1e-9);
    assert!((settled.rotation - x_wo.rotation).norm() < 1e-9);
    let kinds: Vec<_> = w.events().iter().map(|e| &e.kind).collect();
    assert!(matches!(kinds[0], WorldEventKind::Grasped { .. }));
    assert!(matches!(kinds[1], WorldEventKind::Released { .. }));
    assert!(
        matches!(kinds[2], WorldEventKind::Settled { drop_m, .. } if (drop_m - 0.1).abs() < 1e-9)
    );
}

#[test]
fn released_off_the_table_falls() {
    // Box held outside the table (x = 1.3): released, it falls to the floor.
    let x_wo = Se3::from_translation(Vector3::new(1.3, 0.0, 0.3));
    let w = world(&config(&gripper_at_handle(&x_wo, 0.0), 0.0, &x_wo), &[]);
    assert_eq!(
        w.object_status(0),
        ObjectStatus::Fallen,
        "nothing under it at start"
    );
    // Nothing to hold any more once fallen.
    let x_wo = box_on_table(0.9, 0.0, 0.0);
    let mut w = world(&config(&gripper_at_handle(&x_wo, 0.0), 0.0, &x_wo), &[]);
    run(&mut w, &[0.0; 13], CLOSE, 400);
    // Carry it 0.5 m along world +x (gripper x = -world z, so body y/z span the horizontal:
    // with R_y(90°) the body z axis is world +x).
    run(
        &mut w,
        &robot_v([-0.05, 0.0, 0.5], [0.0; 3]),
        GripperCommand::Hold,
        1000,
    );
    assert!(w.object_pose(0).translation.x > 1.3);
    run(&mut w, &[0.0; 13], OPEN, 500);
    assert_eq!(w.object_status(0), ObjectStatus::Fallen);
    assert!(w.object_pose(0).translation.z.abs() < 1e-12);
    assert!(w
        .events()
        .iter()
        .any(|e| matches!(e.kind, WorldEventKind::Fell { .. })));
}

#[test]
fn grasp_out_of_tolerance_closes_on_nothing() {
    let x_wo = box_on_table(0.5, 0.0, 0.0);
    // 2 cm beside the handle: more than the 1 cm tolerance.
    let x_wg = gripper_at_handle(&x_wo, 0.0) * Se3::from_translation(Vector3::new(0.0, 0.02, 0.0));
    let mut w = world(&config(&x_wg, 0.0, &x_wo), &[]);
    run(&mut w, &[0.0; 13], CLOSE, 600);
    assert_eq!(w.held_handle(0), None);
    assert_eq!(w.gripper_closure(0), 1.0);
    assert!(w
        .events()
        .iter()
        .any(|e| matches!(e.kind, WorldEventKind::ClosedOnNothing { .. })));
}

#[test]
fn calibration_offset_moves_the_true_gripper() {
    let x_wo = box_on_table(0.5, 0.0, 0.0);
    let x_wg = gripper_at_handle(&x_wo, 0.0);
    let mut w = world(&config(&x_wg, 0.0, &x_wo), &["calibration:0.02"]);
    let c = w.calibration_offset(0);
    assert!((c.translation.norm() - 0.02).abs() < 1e-12);
    let truth = w.gripper_pose(0);
    assert!(((truth.translation - x_wg.translation).norm() - 0.02).abs() < 1e-12);
    // The model says the gripper is on the handle; the true gripper misses it.
    run(&mut w, &[0.0; 13], CLOSE, 600);
    assert_eq!(w.held_handle(0), None);
}

#[test]
fn slip_drops_the_object_halfway_through_the_segment() {
    let x_wo = box_on_table(0.5, 0.0, 0.0);
    let mut w = world(
        &config(&gripper_at_handle(&x_wo, 0.0), 0.0, &x_wo),
        &["slip:1"],
    );
    w.begin_segment(0, 0.4);
    run(&mut w, &[0.0; 13], CLOSE, 400);
    assert_eq!(w.held_handle(0), Some(0));
    w.begin_segment(1, 1.0);
    // Lift at 0.1 m/s: it slips at 0.5 s, 5 cm up, and settles back on the table.
    run(
        &mut w,
        &robot_v([-0.1, 0.0, 0.0], [0.0; 3]),
        GripperCommand::Hold,
        499,
    );
    assert_eq!(w.held_handle(0), Some(0));
    run(
        &mut w,
        &robot_v([-0.1, 0.0, 0.0], [0.0; 3]),
        GripperCommand::Hold,
        501,
    );
    assert_eq!(w.held_handle(0), None);
    assert!(matches!(w.object_status(0), ObjectStatus::Resting { .. }));
    assert!((w.object_pose(0).translation.z - HALF).abs() < 1e-12);
    assert!(w.gripper_pose(0).translation.z > HALF + 0.09);
    let slipped = w
        .events()
        .iter()
        .find(|e| matches!(e.kind, WorldEventKind::Slipped { .. }));
    assert!((slipped.unwrap().t_s - (0.4 + 0.5)).abs() < 2e-3);
}

#[test]
fn miss_grasp_fault_closes_on_nothing_in_that_segment_only() {
    let x_wo = box_on_table(0.5, 0.0, 0.0);
    let mut w = world(
        &config(&gripper_at_handle(&x_wo, 0.0), 0.0, &x_wo),
        &["miss-grasp:0"],
    );
    w.begin_segment(0, 1.0);
    run(&mut w, &[0.0; 13], CLOSE, 600);
    assert_eq!(w.held_handle(0), None);
    w.begin_segment(1, 1.0);
    run(&mut w, &[0.0; 13], OPEN, 600);
    run(&mut w, &[0.0; 13], CLOSE, 400);
    assert_eq!(w.held_handle(0), Some(0));
}
