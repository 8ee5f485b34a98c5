//! The physical simulated world on the UR5 example (rapier): a dropped box settles flat, a
//! box past the table's edge tips off and falls, a held box follows the hand through a 10 s
//! carry, a robot link sweeping through a box pushes it, a slipped box lands on whatever face
//! physics gives and is picked up from there, and runs are bit-reproducible.

mod run_common;

use agimus_runtime::exec::system::{run_artifact, sim_world, ModelKinematics, RunOptions};
use agimus_runtime::exec::{
    ExecObserver, FailureKind, FaultSet, GripperCommand, ObjectStatus, PhysicsSettings, Scene,
    SimWorld, WorldEvent, WorldEventKind,
};
use agimus_runtime::math::{log3, Se3};
use agimus_runtime::planner::initial_configuration;
use nalgebra::Vector3;
use run_common::*;

/// The UR5 example's physical world at its initial configuration.
fn ur5_world(physics: PhysicsSettings) -> SimWorld {
    let (artifact, model) = example("ur5-pick-place");
    let q0 = initial_configuration(&model, &artifact).expect("initial configuration");
    let mut kin = ModelKinematics::new(model.clone());
    let scene = Scene::from_artifact(&artifact, &mut kin, &q0).expect("scene");
    let options = RunOptions {
        physics,
        ..RunOptions::default()
    };
    let world = sim_world(&artifact, &model, &kin, &scene, &q0, &options).expect("world");
    assert!(world.is_physical());
    world
}

/// Steps `world` for `seconds` with robot velocity `v(t)` and grippers holding.
fn step_for(world: &mut SimWorld, seconds: f64, mut v: impl FnMut(f64, &mut [f64])) {
    let nv = world.kinematics().layout().nv();
    let mut vel = vec![0.0; nv];
    let hold = vec![GripperCommand::Hold; world.scene().grippers.len()];
    let t0 = world.time();
    let dt = world.settings().dt_s;
    while world.time() - t0 < seconds - 0.5 * dt {
        v(world.time() - t0, &mut vel);
        world.step(&vel, &hold);
    }
}

fn still(world: &mut SimWorld, seconds: f64) {
    step_for(world, seconds, |_, v| v.fill(0.0));
}

fn tilt_deg(x: &Se3) -> f64 {
    (x.rotation * Vector3::z())
        .z
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

#[test]
fn a_box_released_5_mm_above_the_table_settles_flat_and_stays() {
    let mut world = ur5_world(PhysicsSettings::default());
    let drop = Se3::from_translation(Vector3::new(0.5, -0.2, 0.02 + 0.005));
    world.drop_object(0, &drop);
    still(&mut world, 0.5);
    let settled = world.object_pose(0);
    assert!(
        matches!(world.object_status(0), ObjectStatus::Resting { .. }),
        "after 0.5 s: {:?}",
        world.object_status(0)
    );
    assert!(
        (settled.translation.z - 0.02).abs() < 1e-3,
        "centre at z = {} m",
        settled.translation.z
    );
    assert!(
        tilt_deg(&settled) < 0.5,
        "tilted {} deg",
        tilt_deg(&settled)
    );
    still(&mut world, 2.0);
    let drift = (world.object_pose(0).translation - settled.translation).norm();
    assert!(drift < 1e-3, "drifted {drift} m after settling");
    assert!(world
        .events()
        .iter()
        .any(|e| matches!(&e.kind, WorldEventKind::Settled { face, .. } if face == "box/bottom")));
}

#[test]
fn a_box_released_past_the_table_edge_tips_off_and_the_fall_is_a_failure() {
    let mut world = ur5_world(PhysicsSettings::default());
    // The table top spans x in [0.25, 0.85]: the box centre 1.5 cm past its edge.
    let drop = Se3::from_translation(Vector3::new(0.235, -0.2, 0.0205));
    world.drop_object(0, &drop);
    still(&mut world, 3.0);
    assert_eq!(world.object_status(0), ObjectStatus::Fallen);
    assert!(
        world.object_pose(0).translation.z < -0.01,
        "not below the table top"
    );
    let fell = world
        .events()
        .iter()
        .find(|e| matches!(e.kind, WorldEventKind::Fell { .. }))
        .expect("a fall event");
    assert!(fell.kind.is_failure());
}

#[test]
fn a_held_box_follows_the_hand_through_a_10_s_carry() {
    let mut world = ur5_world(PhysicsSettings::default());
    // The box in the gripper, at its handle, grasped at once.
    let x_wg = world.gripper_pose(0);
    let x_oh = world.scene().handles[0].x_oh;
    world.drop_object(0, &(x_wg * x_oh.inverse()));
    let nv = world.kinematics().layout().nv();
    world.step(&vec![0.0; nv], &[GripperCommand::Close { speed: 1e3 }]);
    assert_eq!(world.held_handle(0), Some(0));
    let x_go = world.gripper_pose(0).inverse_mul(&world.object_pose(0));
    let mut max_slip: f64 = 0.0;
    let mut max_turn: f64 = 0.0;
    let nv = world.kinematics().layout().nv();
    let mut vel = vec![0.0; nv];
    let dt = world.settings().dt_s;
    let close = [GripperCommand::Close { speed: 0.5 }];
    while world.time() < 10.0 {
        let t = world.time();
        // Lift (shoulder), swing (pan) and turn the wrist, smoothly.
        let s = (std::f64::consts::TAU * t / 10.0).sin();
        vel[0] = 0.3 * s;
        vel[1] = -0.15 * s;
        vel[5] = 0.4 * s;
        world.step(&vel, &close);
        let now = world.gripper_pose(0).inverse_mul(&world.object_pose(0));
        max_slip = max_slip.max((now.translation - x_go.translation).norm());
        max_turn = max_turn.max(log3(&(x_go.rotation.transpose() * now.rotation)).norm());
        assert!(dt > 0.0);
    }
    assert_eq!(world.held_handle(0), Some(0), "the grasp broke");
    assert!(max_slip < 5e-4, "the box slipped {max_slip} m in the hand");
    assert!(max_turn < 0.01, "the box turned {max_turn} rad in the hand");
}

#[test]
fn a_robot_link_swept_through_a_box_pushes_it() {
    // No gravity: the box waits in the air where the forearm will pass.
    let mut world = ur5_world(PhysicsSettings {
        gravity_mps2: 0.0,
        ..PhysicsSettings::default()
    });
    let kin = world.kinematics();
    let elbow = kin.frame_index("ur5/forearm_link").expect("forearm frame");
    let wrist = kin.frame_index("ur5/wrist_1_link").expect("wrist frame");
    let q = world.q().as_slice().to_vec();
    let kin = world.kinematics();
    let mid = (kin.frame_placement(&q, elbow).translation
        + kin.frame_placement(&q, wrist).translation)
        / 2.0;
    // Half way along a 1.2 rad turn of the base.
    let turn = agimus_runtime::math::exp3(&Vector3::new(0.0, 0.0, 0.6));
    println!("forearm middle at {mid:?}");
    let start = Se3::from_translation(turn * mid);
    world.drop_object(0, &start);
    still(&mut world, 0.05);
    let idle = (world.object_pose(0).translation - start.translation).norm();
    assert!(idle < 1e-6, "the box moved {idle} m before the sweep");
    step_for(&mut world, 2.0, |_, v| {
        v.fill(0.0);
        v[0] = 0.6;
    });
    let moved = (world.object_pose(0).translation - start.translation).norm();
    assert!(moved > 0.02, "the box moved only {moved} m");
}

/// Collects the world events of a run.
#[derive(Default)]
struct Events(Vec<WorldEvent>);

impl ExecObserver for Events {
    fn on_world_event(&mut self, event: &WorldEvent) {
        self.0.push(event.clone());
    }
}

#[test]
fn a_slipped_box_lands_on_a_face_and_is_picked_up_from_there() {
    // Seed 7: the box slips from the carry (segment 4), tumbles and lands on a side face;
    // it is picked up by that face's handle, turned over on the table and placed at its
    // goal.
    let (artifact, model) = example("ur5-pick-place");
    let mut events = Events::default();
    let report = run_with(&artifact, model, &["slip:4"], 7, &mut events);
    assert_success(&report);
    assert!(report.replans >= 1, "{}", report.summary());
    assert!(report
        .failures
        .iter()
        .any(|f| f.kind == FailureKind::ObjectDropped && f.recovered));
    let slipped = events
        .0
        .iter()
        .position(|e| matches!(e.kind, WorldEventKind::Slipped { .. }))
        .expect("a slip");
    let face = events.0[slipped..]
        .iter()
        .find_map(|e| match &e.kind {
            WorldEventKind::Settled { face, .. } => Some(face.clone()),
            _ => None,
        })
        .expect("the box settled after the slip");
    assert_ne!(face, "box/bottom", "it landed upright");
}

#[test]
fn two_runs_with_the_same_seed_are_identical() {
    let (artifact, model) = example("ur5-pick-place");
    let options = RunOptions {
        seed: 3,
        faults: FaultSet::parse(&["slip:3"]).unwrap(),
        start_offset_m: 0.01,
        start_yaw_rad: 0.1,
        ..RunOptions::default()
    };
    let mut a = Events::default();
    let mut b = Events::default();
    let ra = run_artifact(&artifact, model.clone(), &options, &mut a).expect("run");
    let rb = run_artifact(&artifact, model, &options, &mut b).expect("run");
    assert_eq!(a.0, b.0);
    assert_eq!(ra.simulated_time_s.to_bits(), rb.simulated_time_s.to_bits());
    assert_eq!(ra.final_errors, rb.final_errors);
}
