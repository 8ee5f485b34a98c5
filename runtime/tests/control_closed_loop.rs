//! Closed-loop behaviour of controllers in a kinematic simulation (`q ← q ⊕ q̇ dt`,
//! dt = 1 ms): every task kind converges to its reference exponentially at its gain, joint
//! limits are never crossed, a near-singular arm keeps bounded velocities, the SoT_6 stack
//! holds its feet while the lower levels move, and switching keeps the velocity continuous.

#[path = "control_fixture.rs"]
mod fixture;

use agimus_runtime::control::{
    CenterOfMassTask, Controller, ControllerSettings, ControllerStatus, HierarchicalSolver,
    PostureTask, ReferenceSource, References, RelativePoseTask, StackProblem, StackSolverSettings,
    StackTask, Task, TranslationAlongAxisTask,
};
use agimus_runtime::model::{
    forward_kinematics, frame_jacobian, frame_placement, Data, Model, ReferenceFrame,
};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const DT: f64 = 1e-3;

fn settings() -> ControllerSettings {
    ControllerSettings {
        blend_window_s: 0.0,
        ..ControllerSettings::default()
    }
}

/// Runs `ticks` ticks from `q`, with fixed references at `q_ref`; returns the error norm of
/// task `watch` (stack order) at every tick (before the tick's motion) and the final q.
fn run(
    controller: &mut Controller,
    model: &Model,
    q: &mut Vec<f64>,
    q_ref: &[f64],
    ticks: usize,
    watch: usize,
    mut each: impl FnMut(&[f64], &DVector<f64>),
) -> Vec<f64> {
    let mut data = Data::new(model);
    let zeros = vec![0.0; model.nv()];
    let mut qdot = DVector::zeros(model.nv());
    let forces = vec![0.0; controller.grippers().len()];
    let mut norms = Vec::with_capacity(ticks);
    for k in 0..ticks {
        let refs = References {
            configuration: q_ref,
            velocity: &zeros,
            path_finished: false,
            contact_forces_n: &forces,
        };
        let _ = controller
            .step(model, &mut data, q, k as f64 * DT, &refs, DT, &mut qdot)
            .unwrap();
        norms.push(controller.error_norms().nth(watch).unwrap());
        each(q, &qdot);
        *q = fixture::integrated(model, q, (&qdot * DT).as_slice());
    }
    norms
}

/// ‖e(t)‖ ≈ ‖e0‖ exp(−λ t) at several times, within 2 %.
fn assert_exponential(norms: &[f64], gain: f64, what: &str) {
    let e0 = norms[0];
    assert!(e0 > 1e-3, "{what}: initial error {e0} too small to test");
    for &k in &[50usize, 100, 200, 400] {
        let expected = e0 * (-gain * k as f64 * DT).exp();
        let ratio = norms[k] / expected;
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "{what}: at t = {} s, |e| = {:e}, e0 exp(-λt) = {:e}",
            k as f64 * DT,
            norms[k],
            expected
        );
    }
}

fn single(
    model: &Model,
    name: &str,
    task: Task,
    gain: f64,
    reference: ReferenceSource,
) -> Controller {
    Controller::new(
        name,
        vec![vec![fixture::stack_task(name, task, gain, reference)]],
        vec![],
        vec![],
        vec![],
        model,
        settings(),
    )
    .unwrap()
}

/// Runs the controller of the one task `task` at `gain` for 401 ticks from `q0` (the
/// configuration reference), checks that the task's error decays as `exp(−gain t)` and
/// returns its error norms.
fn assert_single_converges(
    model: &Model,
    name: &str,
    task: Task,
    gain: f64,
    reference: ReferenceSource,
    q0: &[f64],
    what: &str,
) -> Vec<f64> {
    let mut c = single(model, name, task, gain, reference);
    let mut q = q0.to_vec();
    let norms = run(&mut c, model, &mut q, q0, 401, 0, |_, _| {});
    assert_exponential(&norms, gain, what);
    norms
}

#[test]
fn frame_pose_converges_exponentially() {
    let model = fixture::ur5();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let q0 = fixture::ur5_nominal(&model);
    let target_q = fixture::perturbed(&model, &q0, &mut rng, 0.15);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &target_q);
    let g = model.frame_id("ur5/gripper").unwrap();
    let x_target = frame_placement(&model, &mut data, g);
    let mut task = RelativePoseTask::new(g, None, [true; 6], model.nv());
    task.set_reference(x_target, Vector6::zeros());
    let gain = 5.0;
    assert_single_converges(
        &model,
        "pose",
        Task::RelativePose(task),
        gain,
        ReferenceSource::Fixed,
        &q0,
        "ur5 frame pose",
    );
}

#[test]
fn relative_pose_converges_exponentially() {
    let model = fixture::talos();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let q0 = fixture::talos_half_sitting(&model);
    let target_q = fixture::perturbed(&model, &q0, &mut rng, 0.1);
    let lh = model.frame_id("talos/left_gripper").unwrap();
    let rh = model.frame_id("talos/right_gripper").unwrap();
    let mut task = RelativePoseTask::new(rh, Some(lh), [true; 6], model.nv());
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &target_q);
    let x = task.placement(&model, &mut data);
    task.set_reference(x, Vector6::zeros());
    let gain = 4.0;
    assert_single_converges(
        &model,
        "rel",
        Task::RelativePose(task),
        gain,
        ReferenceSource::Fixed,
        &q0,
        "talos relative pose",
    );
}

#[test]
fn center_of_mass_converges_with_feet_fixed() {
    let model = fixture::talos();
    let q0 = fixture::talos_half_sitting(&model);
    let nv = model.nv();
    let lf = model.frame_id("talos/left_sole_link").unwrap();
    let rf = model.frame_id("talos/right_sole_link").unwrap();
    let mut data = Data::new(&model);
    let mut com = CenterOfMassTask::new(model.body_id("talos"), [true, true, false], nv);
    let c0 = com.compute(&model, &mut data, &q0);
    com.set_reference(c0 + Vector3::new(0.02, -0.015, 0.0), Vector3::zeros());
    let gain = 3.0;
    let feet = vec![
        fixture::stack_task(
            "lf",
            Task::RelativePose(RelativePoseTask::new(lf, None, [true; 6], nv)),
            10.0,
            ReferenceSource::SegmentStart,
        ),
        fixture::stack_task(
            "rf",
            Task::RelativePose(RelativePoseTask::new(rf, None, [true; 6], nv)),
            10.0,
            ReferenceSource::SegmentStart,
        ),
    ];
    let com_level = vec![fixture::stack_task(
        "com",
        Task::CenterOfMass(com),
        gain,
        ReferenceSource::Fixed,
    )];
    let mut c = Controller::new(
        "com",
        vec![feet, com_level],
        vec![],
        vec![],
        vec![],
        &model,
        settings(),
    )
    .unwrap();
    let mut q = q0.clone();
    let mut max_foot = 0.0f64;
    let mut foot_norms = vec![];
    let norms = run(&mut c, &model, &mut q, &q0, 401, 2, |_, _| {});
    for e in c.error_norms().take(2) {
        foot_norms.push(e);
        max_foot = max_foot.max(e);
    }
    assert_exponential(&norms, gain, "centre of mass");
    assert!(max_foot < 1e-6, "feet moved: {foot_norms:?}");
}

#[test]
fn posture_and_gripper_converge_exponentially() {
    let model = fixture::talos();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let q0 = fixture::talos_half_sitting(&model);
    let q_ref = fixture::inside_limits(
        &model,
        &fixture::perturbed(&model, &q0, &mut rng, 0.1),
        0.05,
    );
    let zeros = vec![0.0; model.nv()];
    let mut posture = PostureTask::new(&model, &fixture::actuated_joints(&model, "talos"));
    posture.set_reference(&q_ref, &zeros);
    let gain = 6.0;
    assert_single_converges(
        &model,
        "posture",
        Task::Posture(posture),
        gain,
        ReferenceSource::Fixed,
        &q0,
        "posture",
    );

    let g = fixture::joints(&model, "talos", &["gripper_left_joint"]);
    let mut finger = PostureTask::new(&model, &g);
    let mut target = q0.clone();
    let gj = model.joint(g[0]);
    // 0.1 rad at 6 /s stays under the finger velocity limit (1 rad/s).
    target[gj.idx_q] = -0.1;
    finger.set_reference(&target, &zeros);
    assert_single_converges(
        &model,
        "gripper",
        Task::Posture(finger),
        gain,
        ReferenceSource::Fixed,
        &q0,
        "gripper",
    );
}

#[test]
fn lift_along_a_normal_converges_exponentially() {
    let model = fixture::ur5();
    let q0 = fixture::ur5_nominal(&model);
    let g = model.frame_id("ur5/gripper").unwrap();
    let task = TranslationAlongAxisTask::new(g, Vector3::z(), Vector3::zeros(), model.nv());
    let gain = 5.0;
    let norms = assert_single_converges(
        &model,
        "lift",
        Task::TranslationAlongAxis(task),
        gain,
        ReferenceSource::Displacement { target_m: 0.05 },
        &q0,
        "lift",
    );
    assert!((norms[0] - 0.05).abs() < 1e-12);
}

#[test]
fn joint_limits_are_never_crossed() {
    let model = fixture::talos();
    let q0 = fixture::talos_half_sitting(&model);
    let zeros = vec![0.0; model.nv()];
    // A posture reference 0.5 rad beyond the limits of every actuated joint that has them.
    let mut q_ref = q0.clone();
    let mut limited = vec![];
    for (k, j) in model.joints().iter().enumerate() {
        if j.parent.is_none() || j.nq != 1 {
            continue;
        }
        let hi = model.upper_limits()[j.idx_q];
        let lo = model.lower_limits()[j.idx_q];
        if hi.is_finite() && lo.is_finite() {
            q_ref[j.idx_q] = if k % 2 == 0 { hi + 0.5 } else { lo - 0.5 };
            limited.push((j.idx_q, k % 2 == 0, lo, hi));
        }
    }
    assert!(limited.len() >= 30);
    let mut posture = PostureTask::new(&model, &fixture::actuated_joints(&model, "talos"));
    posture.set_reference(&q_ref, &zeros);
    let mut c = single(
        &model,
        "posture",
        Task::Posture(posture),
        20.0,
        ReferenceSource::Fixed,
    );
    let mut q = q0.clone();
    let mut worst = 0.0f64;
    let _ = run(&mut c, &model, &mut q, &q0, 3000, 0, |q, _| {
        for &(iq, _, lo, hi) in &limited {
            worst = worst.max(q[iq] - hi).max(lo - q[iq]);
        }
    });
    for &(iq, _, lo, hi) in &limited {
        worst = worst.max(q[iq] - hi).max(lo - q[iq]);
    }
    assert!(worst <= 1e-12, "a limit was crossed by {worst:e}");
    // And every joint ended close to the limit it was pushed to.
    for &(iq, up, lo, hi) in &limited {
        let target = if up { hi } else { lo };
        assert!(
            (q[iq] - target).abs() < 1e-2,
            "joint q[{iq}] = {} far from {target}",
            q[iq]
        );
    }
}

#[test]
fn near_singular_arm_stays_bounded() {
    // The UR5 with its elbow straightening: its 6 × 6 tool Jacobian loses rank at elbow = 0.
    // For a desired twist of 0.1 along the direction being lost (the Jacobian's last left
    // singular vector), the damped solver keeps |q̇| bounded and continuous, where the
    // undamped one grows as 0.1 / σ_min.
    let model = fixture::ur5();
    let g = model.frame_id("ur5/gripper").unwrap();
    let mut data = Data::new(&model);
    let mut j6 = DMatrix::zeros(6, model.nv());
    let dims = [6];
    let mut problem = StackProblem::new(&dims, model.nv());
    let mut damped = HierarchicalSolver::new(&dims, model.nv(), StackSolverSettings::default());
    let mut undamped = HierarchicalSolver::new(&dims, model.nv(), StackSolverSettings::undamped());
    let mut qdot = DVector::zeros(model.nv());
    let mut previous: Option<f64> = None;
    let mut previous_dir: Option<DVector<f64>> = None;
    let mut max_damped = 0.0f64;
    let mut max_undamped = 0.0f64;
    let mut min_sigma = f64::INFINITY;
    let elbow = model
        .joint(model.joint_id("ur5/elbow_joint").unwrap())
        .idx_q;
    for k in 0..400 {
        let mut q = fixture::ur5_nominal(&model);
        q[elbow] = 0.2 * (1.0 - k as f64 / 400.0);
        forward_kinematics(&model, &mut data, &q);
        frame_jacobian(
            &model,
            &mut data,
            g,
            ReferenceFrame::LocalWorldAligned,
            &mut j6,
        );
        let svd = j6.clone().svd(true, false);
        let (imin, smin) =
            svd.singular_values
                .iter()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |acc, (i, &s)| if s < acc.1 { (i, s) } else { acc },
                );
        min_sigma = min_sigma.min(smin);
        let mut dir = svd.u.unwrap().column(imin).into_owned();
        if let Some(p) = &previous_dir {
            if dir.dot(p) < 0.0 {
                dir = -dir;
            }
        }
        problem.levels[0].jacobian.copy_from(&j6);
        problem.levels[0].desired.copy_from(&(&dir * 0.1));
        previous_dir = Some(dir);
        let _ = damped.solve(&problem, &mut qdot).unwrap();
        let n = qdot.norm();
        assert!(n.is_finite());
        max_damped = max_damped.max(n);
        if let Some(p) = previous {
            assert!((n - p).abs() < 0.5, "jump at step {k}: {p} -> {n}");
        }
        previous = Some(n);
        let _ = undamped.solve(&problem, &mut qdot).unwrap();
        max_undamped = max_undamped.max(qdot.norm());
    }
    assert!(
        min_sigma < 1e-3,
        "the sweep does not approach the singularity: {min_sigma}"
    );
    let bound = 0.1 / StackSolverSettings::default().max_damping;
    assert!(max_damped <= bound, "damped max |q̇| = {max_damped}");
    assert!(
        max_undamped > 10.0 * max_damped,
        "undamped max |q̇| = {max_undamped}, damped {max_damped}"
    );
}

#[test]
fn sot6_holds_the_feet_and_tracks_the_lower_levels() {
    let model = fixture::talos();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let q0 = fixture::talos_half_sitting(&model);
    // A reference configuration with arms and gripper moved (the root and legs too: the
    // balance level must refuse whatever moves the feet).
    let q_ref = fixture::inside_limits(
        &model,
        &fixture::perturbed(&model, &q0, &mut rng, 0.1),
        0.05,
    );
    let mut c = fixture::talos_sot6(&model, settings());
    let mut q = q0.clone();
    let posture = run(&mut c, &model, &mut q, &q_ref, 1500, 5, |_, _| {});
    let norms: Vec<f64> = c.error_norms().collect();
    assert!(norms[1] < 1e-6 && norms[2] < 1e-6, "feet errors {norms:?}");
    assert!(norms[3] < 1e-3, "relative hand pose not tracked: {norms:?}");
    assert!(norms[4] < 1e-3, "gripper not tracked: {norms:?}");
    assert!(posture[1499] < posture[0], "posture error did not decrease");
    assert_eq!(c.solver().level_rank(0), 14);
}

#[test]
fn switching_controllers_keeps_the_velocity_continuous() {
    let model = fixture::ur5();
    let q0 = fixture::ur5_nominal(&model);
    let nv = model.nv();
    let zeros = vec![0.0; nv];
    let g = model.frame_id("ur5/gripper").unwrap();
    let mut data = Data::new(&model);
    // First controller: lift at 5 /s toward +5 cm, run 100 ticks.
    let lift = TranslationAlongAxisTask::new(g, Vector3::z(), Vector3::zeros(), nv);
    let mut first = Controller::new(
        "lift",
        vec![vec![fixture::stack_task(
            "lift",
            Task::TranslationAlongAxis(lift),
            5.0,
            ReferenceSource::Displacement { target_m: 0.05 },
        )]],
        vec![],
        vec![],
        vec![],
        &model,
        ControllerSettings::default(),
    )
    .unwrap();
    let mut q = q0.clone();
    let mut qdot = DVector::zeros(nv);
    let refs = References {
        configuration: &q0,
        velocity: &zeros,
        path_finished: false,
        contact_forces_n: &[],
    };
    first.start(&model, &mut data, &q, 0.0, &zeros).unwrap();
    for k in 0..100 {
        let _ = first
            .step(&model, &mut data, &q, k as f64 * DT, &refs, DT, &mut qdot)
            .unwrap();
        q = fixture::integrated(&model, &q, (&qdot * DT).as_slice());
    }
    let last = qdot.clone();
    assert!(last.norm() > 0.05);
    // Second controller: a posture back to q0 (a very different velocity).
    let mut posture = PostureTask::new(&model, &fixture::actuated_joints(&model, "ur5"));
    posture.set_reference(
        &fixture::integrated(&model, &q0, &[0.3, -0.2, 0.1, 0.2, -0.3, 0.1]),
        &zeros,
    );
    let mut second = Controller::new(
        "posture",
        vec![vec![fixture::stack_task(
            "posture",
            Task::Posture(posture),
            10.0,
            ReferenceSource::Fixed,
        )]],
        vec![],
        vec![],
        vec![],
        &model,
        ControllerSettings::default(),
    )
    .unwrap();
    let t0 = 0.1;
    second
        .start(&model, &mut data, &q, t0, last.as_slice())
        .unwrap();
    let mut previous = last.clone();
    let mut max_jump = 0.0f64;
    let mut final_qdot = previous.clone();
    for k in 0..100 {
        let report = second
            .step(
                &model,
                &mut data,
                &q,
                t0 + k as f64 * DT,
                &refs,
                DT,
                &mut qdot,
            )
            .unwrap();
        if k == 0 {
            assert_eq!(report.blend, 0.0);
        }
        max_jump = max_jump.max((&qdot - &previous).amax());
        previous.copy_from(&qdot);
        final_qdot.copy_from(&qdot);
        q = fixture::integrated(&model, &q, (&qdot * DT).as_slice());
    }
    // Without blending the first tick would jump by the full difference (> 1 rad/s here);
    // with the 50 ms window each tick changes by about 1/50 of it.
    let full_jump = (&final_qdot - &last).amax();
    assert!(
        full_jump > 0.5,
        "the two controllers do not differ enough: {full_jump}"
    );
    assert!(
        max_jump < full_jump / 20.0,
        "max jump {max_jump} vs {full_jump}"
    );
}

#[test]
fn gripper_close_ends_on_the_contact_event_or_times_out() {
    use agimus_runtime::artifact::EndCondition;
    let model = fixture::talos();
    let q0 = fixture::talos_half_sitting(&model);
    let nv = model.nv();
    let zeros = vec![0.0; nv];
    let g = fixture::joints(&model, "talos", &["gripper_left_joint"]);
    let make = || {
        Controller::new(
            "approach",
            vec![vec![StackTask {
                name: "close".into(),
                task: Task::Posture(PostureTask::new(&model, &g)),
                gain_per_s: 10.0,
                end: EndCondition::Contact {
                    force_threshold_n: 5.0,
                    timeout_s: 0.5,
                },
                reference: ReferenceSource::Finger {
                    gripper: 0,
                    closing: true,
                    speed: 0.4,
                },
            }]],
            vec!["talos/left_gripper".into()],
            vec![],
            vec![],
            &model,
            settings(),
        )
        .unwrap()
    };
    let idx = model.joint(g[0]).idx_q;
    let mut data = Data::new(&model);
    let mut qdot = DVector::zeros(nv);
    // The path is finished: the finger closes at once. Contact at tick 200: done then, the
    // finger having closed by about 0.4 rad/s × 0.2 s.
    let mut c = make();
    let mut q = q0.clone();
    let mut done_at = None;
    for k in 0..400 {
        let force = if k >= 200 { 8.0 } else { 0.0 };
        let refs = References {
            configuration: &q0,
            velocity: &zeros,
            path_finished: true,
            contact_forces_n: &[force],
        };
        let r = c
            .step(&model, &mut data, &q, k as f64 * DT, &refs, DT, &mut qdot)
            .unwrap();
        if r.status == ControllerStatus::Done {
            done_at = Some(k);
            break;
        }
        assert_eq!(r.status, ControllerStatus::Running);
        q = fixture::integrated(&model, &q, (&qdot * DT).as_slice());
    }
    assert_eq!(done_at, Some(200));
    let closed = q0[idx] - q[idx];
    assert!((closed - 0.4 * 0.2).abs() < 0.01, "closed by {closed} rad");
    // No contact: times out after 0.5 s.
    let mut c = make();
    let mut q = q0.clone();
    let mut status = ControllerStatus::Running;
    for k in 0..700 {
        let refs = References {
            configuration: &q0,
            velocity: &zeros,
            path_finished: true,
            contact_forces_n: &[0.0],
        };
        status = c
            .step(&model, &mut data, &q, k as f64 * DT, &refs, DT, &mut qdot)
            .unwrap()
            .status;
        if status != ControllerStatus::Running {
            assert!((k as f64 * DT - 0.5).abs() < 2.0 * DT, "timed out at {k}");
            break;
        }
        q = fixture::integrated(&model, &q, (&qdot * DT).as_slice());
    }
    assert_eq!(status, ControllerStatus::TimedOut { task: 0 });
}
