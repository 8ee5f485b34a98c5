//! State estimation: a noisy, biased box pose is projected onto the table (z = table top +
//! half height, flat), the held state is recognised from the grip force and the
//! gripper-handle distance, a fallen box matches no state, and the end-effector marker
//! recovers a calibration offset; a scene whose grippers or handles are not the graph's is
//! refused.

mod exec_support;

use agimus_runtime::exec::{
    ClosedFormProjector, Estimator, EstimatorSettings, ExecError, FaultSet, GripperCommand,
    MarkerSensor, SensorSettings, SimWorld, WorldSettings,
};
use agimus_runtime::math::Se3;
use exec_support::graph::*;
use exec_support::*;
use nalgebra::Vector3;

fn setup(
    q0: &[f64],
    faults: &[&str],
    seed: u64,
) -> (SimWorld, MarkerSensor, Estimator, ClosedFormProjector) {
    let faults = FaultSet::parse(faults).unwrap();
    let world = SimWorld::new(
        Box::new(Gantry::new()),
        scene(),
        q0,
        WorldSettings::default(),
        faults.clone(),
        seed,
    )
    .unwrap();
    let sensor = MarkerSensor::new(SensorSettings::with_faults(&faults), seed);
    let est = Estimator::new(
        Box::new(Gantry::new()),
        scene(),
        graph(),
        EstimatorSettings::default(),
    )
    .unwrap();
    let proj = ClosedFormProjector::new(Box::new(Gantry::new()), scene(), graph()).unwrap();
    (world, sensor, est, proj)
}

fn away() -> Se3 {
    Se3::from_rpy(
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
        Vector3::new(0.2, 0.0, 0.4),
    )
}

#[test]
fn noisy_box_is_projected_onto_the_table() {
    let x_wo = box_on_table(0.6, 0.1, 0.4);
    for seed in 0..5 {
        let (mut world, mut sensor, mut est, mut proj) = setup(
            &config(&away(), 0.0, &x_wo),
            &["noise:0.003", "bias:0.005"],
            seed,
        );
        let m = sensor.measure(&mut world);
        let measured = m.objects[0];
        // The measurement is off the table plane (noise + bias).
        assert!((measured.translation.z - HALF).abs() > 1e-4);
        let e = est.estimate(&m, &mut proj).unwrap();
        assert_eq!(e.state, FREE);
        assert!(e.projection.converged);
        let box_z = e.q[10];
        assert!((box_z - (0.0 + HALF)).abs() < 1e-12, "box z {box_z}");
        // Flat: the box z axis is the table normal.
        let x = Se3::from_quaternion_xyzw([e.q[11], e.q[12], e.q[13], e.q[14]], Vector3::zeros());
        assert!((x.rotation.column(2) - Vector3::z()).norm() < 1e-9);
        // x, y kept from the measurement; the correction is what the projection moved.
        assert!((e.q[8] - measured.translation.x).abs() < 2e-3);
        let c = &e.corrections[0];
        assert_eq!(c.body, "box");
        assert!(c.translation_m >= (measured.translation.z - HALF).abs() - 1e-9);
        assert!(c.translation_m < 0.02 && c.rotation_rad < 0.05);
        // Within the noise + bias of the truth.
        assert!((e.q[8] - x_wo.translation.x).abs() < 0.01);
    }
}

#[test]
fn held_box_is_recognised_and_put_in_the_hand() {
    let x_wo = box_on_table(0.5, 0.0, 0.0);
    let (mut world, mut sensor, mut est, mut proj) =
        setup(&config(&gripper_at_handle(&x_wo, 0.0), 0.0, &x_wo), &[], 1);
    for _ in 0..400 {
        world.step(&[0.0; 13], &[GripperCommand::Close { speed: 2.0 }]);
    }
    let mut v = [0.0; 13];
    v[0] = -0.1; // lift (the gripper x axis points down)
    for _ in 0..1000 {
        world.step(&v, &[GripperCommand::Hold]);
    }
    let m = sensor.measure(&mut world);
    let e = est.estimate(&m, &mut proj).unwrap();
    assert_eq!(e.state, GRASP);
    assert_eq!(e.grasps, vec![Some(0)]);
    // The projected box sits exactly on the believed gripper (full grasp).
    let x_wg = est.gripper_pose(e.q.as_slice(), 0);
    let x_wh = Se3::from_quaternion_xyzw(
        [e.q[11], e.q[12], e.q[13], e.q[14]],
        Vector3::new(e.q[8], e.q[9], e.q[10]),
    ) * x_oh();
    assert!((x_wg.translation - x_wh.translation).norm() < 1e-9);
    assert!((x_wg.rotation - x_wh.rotation).norm() < 1e-9);
}

#[test]
fn fallen_box_matches_no_state() {
    let x_wo = Se3::from_translation(Vector3::new(1.4, 0.0, 0.0));
    let (mut world, mut sensor, mut est, mut proj) = setup(&config(&away(), 0.0, &x_wo), &[], 2);
    let m = sensor.measure(&mut world);
    match est.estimate(&m, &mut proj) {
        Err(ExecError::NoMatchingState { reason }) => assert!(reason.contains("box"), "{reason}"),
        other => panic!("expected NoMatchingState, got {other:?}"),
    }
}

#[test]
fn end_effector_marker_recovers_the_calibration_offset() {
    let x_wo = box_on_table(0.5, 0.0, 0.0);
    let (mut world, mut sensor, mut est, _) =
        setup(&config(&away(), 0.0, &x_wo), &["calibration:0.02"], 3);
    let truth = world.calibration_offset(0);
    let m = sensor.measure(&mut world);
    let c = est.gripper_correction(&m, 0);
    assert!(
        (c.translation - truth.translation).norm() < 0.002,
        "{} vs {}",
        c.translation,
        truth.translation
    );
    est.apply_calibration("robot/gripper", &c);
    let believed = est.gripper_pose(m.encoders.as_slice(), 0);
    assert!((believed.translation - world.gripper_pose(0).translation).norm() < 0.002);
}

#[test]
fn a_scene_that_is_not_the_graphs_is_refused() {
    let mut renamed = scene();
    renamed.handles[0].name = "box/lid".into();
    let refused = |r: Result<(), ExecError>| match r {
        Err(e @ ExecError::GraphMismatch { .. }) => e.to_string(),
        other => panic!("expected a mismatch, got {other:?}"),
    };
    let e = refused(
        Estimator::new(
            Box::new(Gantry::new()),
            renamed.clone(),
            graph(),
            EstimatorSettings::default(),
        )
        .map(|_| ()),
    );
    assert!(
        e.contains("handles (box/lid)") && e.contains("(box/handle)"),
        "{e}"
    );
    refused(ClosedFormProjector::new(Box::new(Gantry::new()), renamed, graph()).map(|_| ()));
}
