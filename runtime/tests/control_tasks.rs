//! Every task's Jacobian against central finite differences on the configuration manifold
//! (Talos with a free-flyer root, UR5), and the feed-forward of moving references against the
//! time derivative of the error.

#[path = "control_fixture.rs"]
mod fixture;

use agimus_runtime::control::{
    CenterOfMassTask, PostureTask, RelativePoseTask, SupportPolygon, Task, TaskOutput,
    TranslationAlongAxisTask,
};
use agimus_runtime::math::{exp6, Se3};
use agimus_runtime::model::{forward_kinematics, Data, Model};
use nalgebra::{Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const EPS: f64 = 1e-6;

fn check_jacobian(task: &mut Task, model: &Model, q: &[f64], what: &str) {
    let mut data = Data::new(model);
    let (_, j, _) = task.evaluate_owned(model, &mut data, q);
    let fd = fixture::finite_difference_jacobian(task, model, &mut data, q, EPS);
    let err = (&j - &fd).amax();
    assert!(err < 1e-6, "{what}: |J - J_fd| = {err:e}");
    assert!(
        j.amax() > 1e-3,
        "{what}: the Jacobian is not trivially zero"
    );
}

fn talos_setup(seed: u64) -> (Model, Vec<f64>, ChaCha8Rng) {
    let model = fixture::talos();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let q0 = fixture::talos_half_sitting(&model);
    let q = fixture::perturbed(&model, &q0, &mut rng, 0.3);
    (model, q, rng)
}

#[test]
fn frame_pose_jacobian_matches_finite_differences() {
    let (model, q, mut rng) = talos_setup(1);
    let nv = model.nv();
    assert_eq!(nv, 38);
    let rh = model.frame_id("talos/right_gripper").unwrap();
    for mask in [[true; 6], [true, false, true, false, true, true]] {
        let mut t = RelativePoseTask::new(rh, None, mask, nv);
        let r = fixture::se3(
            [rng.random_range(-0.5..0.5), 0.3, 1.0],
            [0.3, -0.4, rng.random_range(-1.0..1.0)],
        );
        t.set_reference(r, Vector6::zeros());
        check_jacobian(&mut Task::RelativePose(t), &model, &q, "frame pose");
    }
}

#[test]
fn relative_pose_jacobian_matches_finite_differences() {
    let (model, q, _) = talos_setup(2);
    let nv = model.nv();
    let lh = model.frame_id("talos/left_gripper").unwrap();
    let rh = model.frame_id("talos/right_gripper").unwrap();
    let mut t = RelativePoseTask::new(rh, Some(lh), [true; 6], nv);
    t.set_reference(
        fixture::se3([0.1, -0.2, 0.05], [0.5, 0.2, -0.7]),
        Vector6::zeros(),
    );
    check_jacobian(&mut Task::RelativePose(t), &model, &q, "relative pose");
}

#[test]
fn foot_placement_jacobian_matches_finite_differences() {
    let (model, q, _) = talos_setup(3);
    let nv = model.nv();
    let lf = model.frame_id("talos/left_sole_link").unwrap();
    let mut t = RelativePoseTask::new(lf, None, [true; 6], nv);
    t.set_reference(
        fixture::se3([0.0, 0.1, 0.0], [0.0, 0.0, 0.0]),
        Vector6::zeros(),
    );
    check_jacobian(&mut Task::RelativePose(t), &model, &q, "foot placement");
}

#[test]
fn center_of_mass_jacobian_matches_finite_differences() {
    let (model, q, _) = talos_setup(4);
    let nv = model.nv();
    let body = model.body_id("talos");
    for mask in [[true, true, false], [true, true, true]] {
        let mut t = CenterOfMassTask::new(body, mask, nv);
        t.set_reference(Vector3::new(0.01, -0.02, 0.9), Vector3::zeros());
        check_jacobian(&mut Task::CenterOfMass(t), &model, &q, "centre of mass");
    }
}

#[test]
fn center_of_mass_task_in_a_stack_equals_the_model_functions() {
    // `Task::evaluate` reads the kinematics the tick computed once (no forward kinematics of
    // its own): bit for bit what the task's own evaluation, which runs forward kinematics,
    // gives, for the body of Talos and for the whole model.
    let (model, q, mut rng) = talos_setup(6);
    let nv = model.nv();
    let q_other = fixture::perturbed(&model, &q, &mut rng, 0.3);
    for body in [model.body_id("talos"), None] {
        let mut t = CenterOfMassTask::new(body, [true, true, true], nv);
        t.set_reference(Vector3::new(0.01, -0.02, 0.9), Vector3::zeros());
        let mut data = Data::new(&model);
        let (mut e, mut ff) = ([0.0; 3], [0.0; 3]);
        let mut j = nalgebra::DMatrix::zeros(3, nv);
        forward_kinematics(&model, &mut data, &q_other);
        t.evaluate(
            &model,
            &mut data,
            &q,
            &mut TaskOutput {
                error: &mut e,
                jacobian: j.rows_mut(0, 3),
                feedforward: &mut ff,
            },
        );
        let (mut e2, mut ff2) = ([0.0; 3], [0.0; 3]);
        let mut j2 = nalgebra::DMatrix::zeros(3, nv);
        forward_kinematics(&model, &mut data, &q);
        let mut task = Task::CenterOfMass(t.clone());
        task.evaluate(
            &model,
            &mut data,
            &q,
            &mut TaskOutput {
                error: &mut e2,
                jacobian: j2.rows_mut(0, 3),
                feedforward: &mut ff2,
            },
        );
        assert_eq!(e, e2, "{body:?}");
        assert_eq!(ff, ff2, "{body:?}");
        assert_eq!(j, j2, "{body:?}");
        let c = match body {
            Some(b) => agimus_runtime::model::jacobian_body_center_of_mass(
                &model, &mut data, &q, b, &mut j2,
            ),
            None => agimus_runtime::model::jacobian_center_of_mass(&model, &mut data, &q, &mut j2),
        };
        assert_eq!(j, j2, "{body:?}");
        assert_eq!(e[0], c.x - 0.01, "{body:?}");
    }
}

#[test]
fn posture_jacobian_matches_finite_differences_including_the_free_flyer() {
    let (model, q, mut rng) = talos_setup(5);
    let all: Vec<_> = (0..model.joints().len())
        .map(agimus_runtime::model::JointId::new)
        .collect();
    let mut t = PostureTask::new(&model, &all);
    assert_eq!(t.dim(), 38);
    let q_ref = fixture::perturbed(&model, &q, &mut rng, 0.5);
    t.set_reference(&q_ref, &vec![0.0; model.nv()]);
    check_jacobian(&mut Task::Posture(t), &model, &q, "posture");
    // Gripper: the finger joint only.
    let g = fixture::joints(&model, "talos", &["gripper_left_joint"]);
    let mut t = PostureTask::new(&model, &g);
    assert_eq!(t.dim(), 1);
    t.set_reference(&q_ref, &vec![0.0; model.nv()]);
    check_jacobian(&mut Task::Posture(t), &model, &q, "gripper");
}

/// The posture task writes its rows joint by joint (a block for the free-flyer, a 1 per scalar
/// joint, the reference derivative only where the reference moves): its Jacobian against
/// finite differences and the dense `ddifference_dq1`, and its feed-forward against the time
/// derivative of the error and the dense `ddifference_dq0`, with a static and a moving
/// reference, on every joint including the free-flyer.
#[test]
fn posture_rows_match_dense_derivatives_with_static_and_moving_reference() {
    use agimus_runtime::model::configuration::{
        ddifference_dq0, ddifference_dq1, difference, integrate,
    };
    let (model, q, mut rng) = talos_setup(9);
    let nv = model.nv();
    let all: Vec<_> = (0..model.joints().len())
        .map(agimus_runtime::model::JointId::new)
        .collect();
    let q_ref = fixture::perturbed(&model, &q, &mut rng, 0.5);
    let moving: Vec<f64> = (0..nv).map(|k| 0.02 * (k as f64 - 17.0)).collect();
    let mut d1 = nalgebra::DMatrix::zeros(nv, nv);
    let mut d0 = nalgebra::DMatrix::zeros(nv, nv);
    ddifference_dq1(&model, &q_ref, &q, &mut d1);
    ddifference_dq0(&model, &q_ref, &q, &mut d0);
    let mut data = Data::new(&model);
    for v_ref in [vec![0.0; nv], moving] {
        let mut t = PostureTask::new(&model, &all);
        assert_eq!(t.dim(), nv);
        t.set_reference(&q_ref, &v_ref);
        let (e0, j, ff) = Task::Posture(t.clone()).evaluate_owned(&model, &mut data, &q);
        assert!((&j - &d1).amax() < 1e-15);
        let dense_ff = -(&d0 * nalgebra::DVector::from_column_slice(&v_ref));
        assert!((&ff - &dense_ff).amax() < 1e-15);
        check_jacobian(&mut Task::Posture(t.clone()), &model, &q, "posture");
        // de/dt at fixed q while the reference moves: −(feed-forward).
        let dt = 1e-6;
        let step: Vec<f64> = v_ref.iter().map(|x| x * dt).collect();
        let mut q_ref1 = vec![0.0; model.nq()];
        integrate(&model, &q_ref, &step, &mut q_ref1);
        let mut e1 = vec![0.0; nv];
        difference(&model, &q_ref1, &q, &mut e1);
        for k in 0..nv {
            let de_dt = (e1[k] - e0[k]) / dt;
            assert!(
                (de_dt + ff[k]).abs() < 1e-5,
                "row {k}: {de_dt} vs {}",
                ff[k]
            );
        }
    }
}

#[test]
fn translation_along_axis_jacobian_matches_finite_differences() {
    let (model, q, _) = talos_setup(6);
    let nv = model.nv();
    let rh = model.frame_id("talos/right_gripper").unwrap();
    let mut t = TranslationAlongAxisTask::new(
        rh,
        Vector3::new(0.2, -0.1, 1.0),
        Vector3::new(0.3, -0.2, 0.8),
        nv,
    );
    t.set_reference(0.05, 0.0);
    assert!((t.axis().norm() - 1.0).abs() < 1e-15);
    check_jacobian(&mut Task::TranslationAlongAxis(t), &model, &q, "lift");
}

#[test]
fn ur5_pose_jacobian_matches_finite_differences() {
    let model = fixture::ur5();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let q = fixture::perturbed(&model, &fixture::ur5_nominal(&model), &mut rng, 0.4);
    let g = model.frame_id("ur5/gripper").unwrap();
    let mut t = RelativePoseTask::new(g, None, [true; 6], model.nv());
    t.set_reference(
        fixture::se3([0.4, 0.1, 0.3], [3.0, 0.1, 0.2]),
        Vector6::zeros(),
    );
    check_jacobian(&mut Task::RelativePose(t), &model, &q, "ur5 pose");
}

/// d e / dt at fixed q for a reference moving at ν: −(feed-forward), by finite differences.
#[test]
fn feed_forward_compensates_the_moving_reference() {
    let (model, q, _) = talos_setup(8);
    let nv = model.nv();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let rh = model.frame_id("talos/right_gripper").unwrap();
    let x_ref = fixture::se3([0.3, -0.3, 1.0], [0.2, 0.1, 0.4]);
    let nu = Vector6::new(0.1, -0.05, 0.2, 0.3, -0.2, 0.1);
    let dt = 1e-6;
    let mut t = RelativePoseTask::new(rh, None, [true; 6], nv);
    t.set_reference(x_ref, nu);
    let mut task = Task::RelativePose(t.clone());
    let (e0, _, ff) = task.evaluate_owned(&model, &mut data, &q);
    let mut t1 = t.clone();
    t1.set_reference(x_ref * exp6(&(nu * dt)), nu);
    let mut task1 = Task::RelativePose(t1);
    let (e1, _, _) = task1.evaluate_owned(&model, &mut data, &q);
    let de_dt = (e1 - e0) / dt;
    let mismatch = (de_dt + &ff).amax();
    assert!(mismatch < 1e-5, "{mismatch}");

    // Posture: a reference moving at v* ⇒ de/dt = −v* on scalar joints, feed-forward = v*.
    let all = fixture::actuated_joints(&model, "talos");
    let mut p = PostureTask::new(&model, &all);
    let v_ref: Vec<f64> = (0..nv).map(|k| 0.01 * k as f64).collect();
    p.set_reference(&q, &v_ref);
    let (_, _, ff) = Task::Posture(p.clone()).evaluate_owned(&model, &mut data, &q);
    for (k, &r) in p.rows().iter().enumerate() {
        assert!((ff[k] - v_ref[r]).abs() < 1e-12);
    }
    let _ = Se3::identity();
}

#[test]
fn center_of_mass_reference_is_kept_inside_the_support() {
    let model = fixture::talos();
    let support =
        SupportPolygon::from_points(&[[-0.1, -0.2], [0.1, -0.2], [0.1, 0.2], [-0.1, 0.2]], 0.02)
            .unwrap();
    let mut t = CenterOfMassTask::new(model.body_id("talos"), [true, true, false], model.nv());
    t.set_support(Some(support.clone()));
    t.set_reference(Vector3::new(0.5, 0.0, 0.9), Vector3::new(0.1, 0.0, 0.0));
    let r = t.reference();
    assert!(support.contains([r.x, r.y]));
    assert!((r.x - 0.08).abs() < 1e-9 && r.y.abs() < 1e-12);
    t.set_reference(Vector3::new(0.0, 0.05, 0.9), Vector3::zeros());
    assert_eq!(t.reference(), Vector3::new(0.0, 0.05, 0.9));
}
