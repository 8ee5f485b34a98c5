//! Shared fixtures of the control tests: the Talos model of the box-flip example (free-flyer
//! root, SRDF grippers, half-sitting posture) and the UR5 of the pick-and-place example,
//! seeded random configurations near a nominal one, and manifold finite differences.
//!
//! Included by the control test binaries with `#[path = "control_fixture.rs"] mod fixture;`.
#![allow(dead_code)]

#[path = "support/half_sitting.rs"]
mod half_sitting;

use std::path::PathBuf;

use agimus_runtime::control::Task;
use agimus_runtime::math::{Pose, Se3};
use agimus_runtime::model::configuration::integrate;
use agimus_runtime::model::{
    BodyDescription, BuildOptions, Data, ExtraFrame, JointId, MeshPolicy, Model, PackageResolver,
    RootJoint, SystemDescription, UrdfSource,
};
use nalgebra::{DMatrix, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

pub fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples")
}

fn frame(name: &str, link: &str, placement: Pose) -> ExtraFrame {
    ExtraFrame {
        name: name.to_owned(),
        link: link.to_owned(),
        placement,
    }
}

fn build(system: &SystemDescription) -> Model {
    let options = BuildOptions {
        mesh_policy: MeshPolicy::Describe,
    };
    Model::build_with_options(system, &PackageResolver::new(), &options).expect("model builds")
}

/// Talos alone, free-flyer root, with `left_gripper` and `right_gripper` frames.
pub fn talos() -> Model {
    use std::f64::consts::FRAC_1_SQRT_2 as S;
    let dir = examples_dir().join("talos-box-flip/models");
    let talos = BodyDescription {
        name: "talos".to_owned(),
        urdf: UrdfSource::File(dir.join("talos.urdf")),
        srdf: Some(std::fs::read_to_string(dir.join("talos.srdf")).unwrap()),
        root_joint: RootJoint::Freeflyer,
        base_pose: Pose::default(),
        extra_frames: vec![
            frame(
                "left_gripper",
                "gripper_left_base_link",
                Pose {
                    xyz: [0.0, 0.0, -0.13],
                    quat_xyzw: [0.0, S, 0.0, S],
                },
            ),
            frame(
                "right_gripper",
                "gripper_right_base_link",
                Pose {
                    xyz: [0.0, 0.0, -0.13],
                    quat_xyzw: [-S, 0.0, S, 0.0],
                },
            ),
        ],
        translation_bounds: None,
        collision: Default::default(),
    };
    build(&SystemDescription {
        bodies: vec![talos],
    })
}

/// Talos in half-sitting (SRDF), root at 1.02 m.
pub fn talos_half_sitting(model: &Model) -> Vec<f64> {
    let mut q = half_sitting::half_sitting(model);
    let root = model.joint(model.joint_id("talos/root_joint").unwrap());
    q[root.idx_q + 2] = 1.02;
    q
}

/// The UR5 arm alone (fixed base), with a `gripper` frame on `tool0`.
pub fn ur5() -> Model {
    let dir = examples_dir().join("ur5-pick-place/models");
    let ur5 = BodyDescription {
        name: "ur5".to_owned(),
        urdf: UrdfSource::File(dir.join("ur5.urdf")),
        srdf: None,
        root_joint: RootJoint::Fixed,
        base_pose: Pose::default(),
        extra_frames: vec![frame(
            "gripper",
            "tool0",
            Pose {
                xyz: [0.0, 0.0, 0.055],
                quat_xyzw: [-0.5, -0.5, -0.5, 0.5],
            },
        )],
        translation_bounds: None,
        collision: Default::default(),
    };
    build(&SystemDescription { bodies: vec![ur5] })
}

/// UR5 at (0, -π/2, π/2, -π/2, -π/2, 0).
pub fn ur5_nominal(model: &Model) -> Vec<f64> {
    use std::f64::consts::FRAC_PI_2;
    let mut q = model.neutral().as_slice().to_vec();
    q.copy_from_slice(&[0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0]);
    q
}

/// Joint ids of `names` (local names, with the `<body>/` prefix added).
pub fn joints(model: &Model, body: &str, names: &[&str]) -> Vec<JointId> {
    names
        .iter()
        .map(|n| model.joint_id(&format!("{body}/{n}")).expect(n))
        .collect()
}

/// All non-root joints of a body.
pub fn actuated_joints(model: &Model, body: &str) -> Vec<JointId> {
    model
        .joints()
        .iter()
        .enumerate()
        .filter(|(_, j)| j.name.starts_with(&format!("{body}/")) && !j.name.ends_with("root_joint"))
        .map(|(i, _)| JointId::new(i))
        .collect()
}

/// `integrate(q, v)` into a new vector.
pub fn integrated(model: &Model, q: &[f64], v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; q.len()];
    integrate(model, q, v, &mut out);
    out
}

/// `q ⊕ δ` with δ uniform in `[-scale, scale]`.
pub fn perturbed(model: &Model, q: &[f64], rng: &mut ChaCha8Rng, scale: f64) -> Vec<f64> {
    let v: Vec<f64> = (0..model.nv())
        .map(|_| rng.random_range(-scale..scale))
        .collect();
    integrated(model, q, &v)
}

/// Central finite differences of a task's error along every tangent direction.
pub fn finite_difference_jacobian(
    task: &mut Task,
    model: &Model,
    data: &mut Data,
    q: &[f64],
    eps: f64,
) -> DMatrix<f64> {
    let nv = model.nv();
    let mut j = DMatrix::zeros(task.dim(), nv);
    let mut v = vec![0.0; nv];
    for k in 0..nv {
        v[k] = eps;
        let (ep, _, _) = task.evaluate_owned(model, data, &integrated(model, q, &v));
        v[k] = -eps;
        let (em, _, _) = task.evaluate_owned(model, data, &integrated(model, q, &v));
        v[k] = 0.0;
        j.set_column(k, &((ep - em) / (2.0 * eps)));
    }
    j
}

pub fn se3(xyz: [f64; 3], rpy: [f64; 3]) -> Se3 {
    Se3::from_rpy(rpy[0], rpy[1], rpy[2], Vector3::from(xyz))
}

use agimus_runtime::artifact::EndCondition;
use agimus_runtime::control::{
    CenterOfMassTask, Controller, ControllerSettings, PostureTask, ReferenceSource,
    RelativePoseTask, StackTask,
};

/// A stack task with a persistent end condition.
pub fn stack_task(name: &str, task: Task, gain: f64, reference: ReferenceSource) -> StackTask {
    StackTask {
        name: name.to_owned(),
        task,
        gain_per_s: gain,
        end: EndCondition::Persistent,
        reference,
    }
}

/// The SoT_6 stack of the Agimus paper on Talos: balance (CoM x y + both feet, 14 rows) ≻
/// right hand relative to the left hand (6) ≻ left gripper (1) ≻ posture (32); nv 38.
pub fn talos_sot6(model: &Model, settings: ControllerSettings) -> Controller {
    let nv = model.nv();
    let lf = model.frame_id("talos/left_sole_link").unwrap();
    let rf = model.frame_id("talos/right_sole_link").unwrap();
    let lh = model.frame_id("talos/left_gripper").unwrap();
    let rh = model.frame_id("talos/right_gripper").unwrap();
    let com = CenterOfMassTask::new(model.body_id("talos"), [true, true, false], nv);
    let balance = vec![
        stack_task(
            "com",
            Task::CenterOfMass(com),
            10.0,
            ReferenceSource::SegmentStart,
        ),
        stack_task(
            "left foot",
            Task::RelativePose(RelativePoseTask::new(lf, None, [true; 6], nv)),
            10.0,
            ReferenceSource::SegmentStart,
        ),
        stack_task(
            "right foot",
            Task::RelativePose(RelativePoseTask::new(rf, None, [true; 6], nv)),
            10.0,
            ReferenceSource::SegmentStart,
        ),
    ];
    let grasp = vec![stack_task(
        "right hand / left hand",
        Task::RelativePose(RelativePoseTask::new(rh, Some(lh), [true; 6], nv)),
        5.0,
        ReferenceSource::PlannedPath,
    )];
    let gripper = vec![stack_task(
        "left gripper",
        Task::Posture(PostureTask::new(
            model,
            &joints(model, "talos", &["gripper_left_joint"]),
        )),
        5.0,
        ReferenceSource::PlannedPath,
    )];
    let posture = vec![stack_task(
        "posture",
        Task::Posture(PostureTask::new(model, &actuated_joints(model, "talos"))),
        2.0,
        ReferenceSource::PlannedPath,
    )];
    Controller::new(
        "SoT_6",
        vec![balance, grasp, gripper, posture],
        vec![],
        vec![vec![lf, rf]],
        vec![],
        model,
        settings,
    )
    .expect("SoT_6 builds")
}

/// `q` with every scalar joint clamped to its limits shrunk by `margin` (rad or m).
pub fn inside_limits(model: &Model, q: &[f64], margin: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    for j in model.joints() {
        if j.nq == 1 && j.nv == 1 {
            let lo = model.lower_limits()[j.idx_q];
            let hi = model.upper_limits()[j.idx_q];
            if lo.is_finite() && hi.is_finite() && hi - lo > 2.0 * margin {
                out[j.idx_q] = out[j.idx_q].clamp(lo + margin, hi - margin);
            }
        }
    }
    out
}
