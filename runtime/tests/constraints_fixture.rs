//! Shared fixtures of the constraint and solver tests: hand-built system descriptions of the
//! examples (UR5 pick-and-place, Talos box flip) and of a small test system covering every
//! joint kind, seeded random configurations, manifold finite differences.
//!
//! Included by the test binaries with `#[path = "constraints_fixture.rs"] mod fixture;`.
#![allow(dead_code)]

#[path = "support/half_sitting.rs"]
mod half_sitting;

use std::path::PathBuf;

use agimus_runtime::artifact::{ConstraintDef, ConstraintKind, ContactDef};
use agimus_runtime::constraints::{ContactPolygon, DifferentiableFunction, Workspace};
use agimus_runtime::math::{Pose, Se3};
use agimus_runtime::model::{
    forward_kinematics, BodyDescription, BuildOptions, Data, ExtraFrame, MeshPolicy, Model,
    PackageResolver, RootJoint, SystemDescription, UrdfSource,
};
use nalgebra::{DMatrix, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

pub fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples")
}

fn pose_xyz_quat(xyz: [f64; 3], quat_xyzw: [f64; 4]) -> Pose {
    Pose { xyz, quat_xyzw }
}

fn pose_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Se3::from_rpy(rpy[0], rpy[1], rpy[2], Vector3::from(xyz)).to_pose()
}

fn frame(name: &str, link: &str, placement: Pose) -> ExtraFrame {
    ExtraFrame {
        name: name.to_owned(),
        link: link.to_owned(),
        placement,
    }
}

fn body(name: &str, urdf: PathBuf, root: RootJoint) -> BodyDescription {
    BodyDescription {
        name: name.to_owned(),
        urdf: UrdfSource::File(urdf),
        srdf: None,
        root_joint: root,
        base_pose: Pose::default(),
        extra_frames: Vec::new(),
        translation_bounds: None,
        collision: Default::default(),
    }
}

pub fn build(system: &SystemDescription) -> Model {
    let options = BuildOptions {
        mesh_policy: MeshPolicy::Describe,
    };
    Model::build_with_options(system, &PackageResolver::new(), &options).expect("model builds")
}

/// The UR5 pick-and-place system (examples/ur5-pick-place), with the gripper of the SRDF
/// (`tool0`, xyz 0 0 0.055, quaternion w x y z = 0.5 -0.5 -0.5 -0.5).
pub fn ur5_system() -> SystemDescription {
    let dir = examples_dir().join("ur5-pick-place/models");
    let mut ur5 = body("ur5", dir.join("ur5.urdf"), RootJoint::Fixed);
    ur5.extra_frames.push(frame(
        "gripper",
        "tool0",
        pose_xyz_quat([0.0, 0.0, 0.055], [-0.5, -0.5, -0.5, 0.5]),
    ));
    let mut bx = body("box", dir.join("box.urdf"), RootJoint::Freeflyer);
    bx.translation_bounds = Some([[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]]);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    bx.extra_frames.push(frame(
        "handle",
        "base_link",
        pose_xyz_quat([0.0; 3], [0.0, s, 0.0, s]),
    ));
    let table = body("table", dir.join("table.urdf"), RootJoint::Fixed);
    SystemDescription {
        bodies: vec![ur5, bx, table],
    }
}

pub const UR5_BOX_BOTTOM: [[f64; 3]; 4] = [
    [-0.02, -0.02, -0.02],
    [-0.02, 0.02, -0.02],
    [0.02, 0.02, -0.02],
    [0.02, -0.02, -0.02],
];
pub const UR5_TABLE_TOP: [[f64; 3]; 4] = [
    [0.25, -0.5, 0.0],
    [0.85, -0.5, 0.0],
    [0.85, 0.5, 0.0],
    [0.25, 0.5, 0.0],
];

/// The initial configuration of the UR5 task: arm at (0, -π/2, π/2, -π/2, -π/2, 0), box at
/// pose A.
pub fn ur5_initial(model: &Model) -> Vec<f64> {
    use std::f64::consts::FRAC_PI_2;
    let mut q = model.neutral().as_slice().to_vec();
    let arm = [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0];
    let names = [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ];
    for (n, v) in names.iter().zip(arm) {
        let j = model.joint(model.joint_id(&format!("ur5/{n}")).unwrap());
        q[j.idx_q] = v;
    }
    let b = model.joint(model.joint_id("box/root_joint").unwrap());
    q[b.idx_q..b.idx_q + 7].copy_from_slice(&[0.5, -0.2, 0.0201, 0.0, 0.0, 0.0, 1.0]);
    q
}

/// The Talos box-flip system (examples/talos-box-flip), with the SRDF grippers.
pub fn talos_system() -> SystemDescription {
    use std::f64::consts::{FRAC_1_SQRT_2 as S, FRAC_PI_2, PI};
    let dir = examples_dir().join("talos-box-flip/models");
    let mut talos = body("talos", dir.join("talos.urdf"), RootJoint::Freeflyer);
    talos.srdf = Some(std::fs::read_to_string(dir.join("talos.srdf")).unwrap());
    talos.translation_bounds = Some([[-0.5, 0.5], [-0.5, 0.5], [0.5, 1.2]]);
    talos.extra_frames.push(frame(
        "left_gripper",
        "gripper_left_base_link",
        pose_xyz_quat([0.0, 0.0, -0.13], [0.0, S, 0.0, S]),
    ));
    talos.extra_frames.push(frame(
        "right_gripper",
        "gripper_right_base_link",
        pose_xyz_quat([0.0, 0.0, -0.13], [-S, 0.0, S, 0.0]),
    ));
    let mut bx = body("box", dir.join("box.urdf"), RootJoint::Freeflyer);
    bx.translation_bounds = Some([[0.0, 1.0], [-0.6, 0.6], [0.7, 1.6]]);
    for (name, z, pitch, yaw) in [
        ("h1", 0.105, FRAC_PI_2, 0.0),
        ("h2", 0.105, FRAC_PI_2, PI),
        ("h3", -0.105, -FRAC_PI_2, 0.0),
        ("h4", -0.105, -FRAC_PI_2, PI),
    ] {
        bx.extra_frames.push(frame(
            name,
            "base_link",
            pose_rpy([0.0, 0.0, z], [0.0, pitch, yaw]),
        ));
    }
    let mut table = body("table", dir.join("table.urdf"), RootJoint::Freeflyer);
    table.translation_bounds = Some([[-1.0, 1.0], [-1.0, 1.0], [-0.1, 0.1]]);
    SystemDescription {
        bodies: vec![talos, bx, table],
    }
}

pub const TALOS_BOX_BOTTOM: [[f64; 3]; 4] = [
    [-0.075, -0.075, -0.075],
    [-0.075, 0.075, -0.075],
    [0.075, 0.075, -0.075],
    [0.075, -0.075, -0.075],
];
pub const TALOS_BOX_TOP: [[f64; 3]; 4] = [
    [-0.075, -0.075, 0.075],
    [0.075, -0.075, 0.075],
    [0.075, 0.075, 0.075],
    [-0.075, 0.075, 0.075],
];
pub const TALOS_TABLE_TOP: [[f64; 3]; 4] = [
    [0.25, -0.4, 0.8],
    [0.8, -0.4, 0.8],
    [0.8, 0.4, 0.8],
    [0.25, 0.4, 0.8],
];

/// Talos in half-sitting (from its SRDF), table at the origin, box on the table at
/// (0.38, 0, 0.8751).
/// A constraint definition, as an artifact lists it.
pub fn def(name: &str, kind: ConstraintKind) -> ConstraintDef {
    ConstraintDef {
        name: name.into(),
        kind,
    }
}

/// A contact definition (its normal left for the set to compute).
pub fn contact(name: &str, owner: &str, link: &str, points: &[[f64; 3]]) -> ContactDef {
    ContactDef {
        name: name.into(),
        owner: owner.into(),
        link: link.into(),
        points: points.to_vec(),
        normal: [0.0; 3],
    }
}

/// The box's two faces and the table's top of the Talos scene.
pub fn talos_contacts() -> Vec<ContactDef> {
    vec![
        contact("box/bottom", "box", "box/base_link", &TALOS_BOX_BOTTOM),
        contact("box/top", "box", "box/base_link", &TALOS_BOX_TOP),
        contact("table/top", "table", "table/base_link", &TALOS_TABLE_TOP),
    ]
}

/// Talos's balance (feet, centre of mass between them) and the table locked.
pub fn talos_balance() -> [ConstraintDef; 3] {
    let feet = vec![
        "talos/left_sole_link".to_string(),
        "talos/right_sole_link".to_string(),
    ];
    [
        def(
            "balance/feet",
            ConstraintKind::BalanceFeet {
                robot: "talos".into(),
                feet: feet.clone(),
            },
        ),
        def(
            "balance/com",
            ConstraintKind::BalanceCom {
                robot: "talos".into(),
                feet,
            },
        ),
        def(
            "lock table",
            ConstraintKind::LockedJoint {
                joint: "table/root_joint".into(),
            },
        ),
    ]
}

pub fn talos_initial(model: &Model) -> Vec<f64> {
    let mut q = half_sitting::half_sitting(model);
    let b = model.joint(model.joint_id("box/root_joint").unwrap());
    q[b.idx_q..b.idx_q + 7].copy_from_slice(&[0.38, 0.0, 0.8751, 0.0, 0.0, 0.0, 1.0]);
    let t = model.joint(model.joint_id("table/root_joint").unwrap());
    q[t.idx_q..t.idx_q + 7].copy_from_slice(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    q
}

/// A small system with every joint kind: a fixed arm with revolute, prismatic, continuous
/// and mimic joints and a gripper frame; a free-flying box with a handle; a planar tray.
pub const TEST_ARM_URDF: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base"><inertial><mass value="2"/><origin xyz="0 0 0.05"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l1"><inertial><mass value="1.5"/><origin xyz="0.1 0 0.2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><origin xyz="0.2 0.05 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><mass value="0.5"/><origin xyz="0 0 0.1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l4"><inertial><mass value="0.3"/><origin xyz="0.02 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="finger"><inertial><mass value="0.1"/><origin xyz="0 0.01 0"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3" rpy="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.1 0 0.2" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="2"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0" rpy="0 0.1 0"/><axis xyz="1 0 0"/><limit lower="-0.2" upper="0.4" effort="10" velocity="1"/></joint>
  <joint name="j4" type="continuous"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0.6 0 0.8"/></joint>
  <joint name="jf" type="revolute"><parent link="l4"/><child link="finger"/><origin xyz="0.05 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j2" multiplier="0.5" offset="0.1"/></joint>
  <joint name="jt" type="fixed"><parent link="finger"/><child link="tool"/><origin xyz="0.04 0.02 0" rpy="0.1 0.2 0.3"/></joint>
</robot>
"#;

pub const TEST_BOX_URDF: &str = r#"<?xml version="1.0"?>
<robot name="box">
  <link name="base_link"><inertial><mass value="0.5"/><origin xyz="0 0 0"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
"#;

pub const TEST_TRAY_URDF: &str = r#"<?xml version="1.0"?>
<robot name="tray">
  <link name="base_link"><inertial><mass value="3"/><origin xyz="0 0 0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="top"/>
  <joint name="top_joint" type="fixed"><parent link="base_link"/><child link="top"/><origin xyz="0.1 0 0.4" rpy="0 0 0.3"/></joint>
</robot>
"#;

/// Box polygons of the test system (in the box link frame) and the tray top (in its `top`
/// link frame).
pub const TEST_BOX_BOTTOM: [[f64; 3]; 4] = UR5_BOX_BOTTOM;
pub const TEST_BOX_SIDE: [[f64; 3]; 4] = [
    [0.02, -0.02, -0.02],
    [0.02, 0.02, -0.02],
    [0.02, 0.02, 0.02],
    [0.02, -0.02, 0.02],
];
pub const TEST_TRAY_TOP: [[f64; 3]; 4] = [
    [-0.3, -0.2, 0.0],
    [0.3, -0.2, 0.0],
    [0.3, 0.2, 0.0],
    [-0.3, 0.2, 0.0],
];

pub fn test_system() -> SystemDescription {
    let text = |name: &str, urdf: &str, root: RootJoint| BodyDescription {
        name: name.to_owned(),
        urdf: UrdfSource::Text(urdf.to_owned()),
        srdf: None,
        root_joint: root,
        base_pose: Pose::default(),
        extra_frames: Vec::new(),
        translation_bounds: None,
        collision: Default::default(),
    };
    let mut arm = text("arm", TEST_ARM_URDF, RootJoint::Fixed);
    arm.extra_frames.push(frame(
        "gripper",
        "tool",
        pose_rpy([0.0, 0.0, 0.05], [0.0, 0.4, 0.0]),
    ));
    let mut bx = text("box", TEST_BOX_URDF, RootJoint::Freeflyer);
    bx.translation_bounds = Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.5]]);
    bx.extra_frames.push(frame(
        "handle",
        "base_link",
        pose_rpy([0.0, 0.0, 0.02], [0.2, 1.2, -0.4]),
    ));
    let mut tray = text("tray", TEST_TRAY_URDF, RootJoint::Planar);
    tray.base_pose = pose_rpy([0.3, 0.1, 0.2], [0.0, 0.0, 0.1]);
    tray.translation_bounds = Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 0.0]]);
    SystemDescription {
        bodies: vec![arm, bx, tray],
    }
}

pub fn polygon(model: &Model, name: &str, link: &str, points: &[[f64; 3]]) -> ContactPolygon {
    ContactPolygon::new(name, model.frame_id(link).expect("contact link"), points)
        .expect("valid polygon")
}

/// `out = q ⊕ v`, joint by joint.
pub fn integrate(model: &Model, q: &[f64], v: &[f64]) -> Vec<f64> {
    let mut out = q.to_vec();
    for j in model.joints() {
        if j.nq == 0 {
            continue;
        }
        j.kind.space().integrate(
            &q[j.idx_q..j.idx_q + j.nq],
            &v[j.idx_v..j.idx_v + j.nv],
            &mut out[j.idx_q..j.idx_q + j.nq],
        );
    }
    out
}

/// A uniformly random configuration: scalar joints within their limits (or [-π, π] when
/// unbounded), roots within `[lo, hi]` of their bounds (or ±1 m when unbounded), random
/// rotations.
pub fn random_configuration(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut q = model.neutral().as_slice().to_vec();
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    for j in model.joints() {
        if j.nq == 0 {
            continue;
        }
        let lin = match j.nq {
            1 => 1,
            4 => 2,
            _ => 3,
        };
        let mut l = [0.0; 3];
        let mut h = [0.0; 3];
        for k in 0..lin {
            let i = j.idx_q + k;
            let fallback = if j.nq == 1 { std::f64::consts::PI } else { 1.0 };
            l[k] = if lo[i].is_finite() { lo[i] } else { -fallback };
            h[k] = if hi[i].is_finite() { hi[i] } else { fallback };
        }
        j.kind
            .space()
            .random(rng, &l[..lin], &h[..lin], &mut q[j.idx_q..j.idx_q + j.nq])
            .expect("finite bounds");
    }
    q
}

/// Analytic and central-difference Jacobians of `f`'s error (rhs `rhs`) at `q`:
/// `(e(q ⊕ ε e_k) - e(q ⊕ -ε e_k)) / 2ε`.
pub fn jacobians(
    model: &Model,
    f: &dyn DifferentiableFunction,
    rhs: &[f64],
    q: &[f64],
    eps: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (m, nv) = (f.error_size(), model.nv());
    let mut data = Data::new(model);
    let mut ws = Workspace::new(nv);
    let req = f.requirements();
    agimus_runtime::constraints::update_kinematics(model, &mut data, q, req);
    let mut analytic = DMatrix::zeros(m, nv);
    f.jacobian(
        model,
        &data,
        q,
        rhs,
        &mut ws,
        analytic.view_mut((0, 0), (m, nv)),
    );
    let mut numeric = DMatrix::zeros(m, nv);
    let mut ep = vec![0.0; m];
    let mut em = vec![0.0; m];
    for k in 0..nv {
        let mut v = vec![0.0; nv];
        v[k] = eps;
        let qp = integrate(model, q, &v);
        v[k] = -eps;
        let qm = integrate(model, q, &v);
        agimus_runtime::constraints::update_kinematics(model, &mut data, &qp, req);
        f.error(model, &data, &qp, rhs, &mut ep);
        agimus_runtime::constraints::update_kinematics(model, &mut data, &qm, req);
        f.error(model, &data, &qm, rhs, &mut em);
        for i in 0..m {
            numeric[(i, k)] = (ep[i] - em[i]) / (2.0 * eps);
        }
    }
    let _ = forward_kinematics;
    (analytic, numeric)
}

/// Asserts `|analytic - numeric| ≤ tol · max(1, |column|)` column by column.
pub fn assert_jacobians_match(
    what: &str,
    analytic: &DMatrix<f64>,
    numeric: &DMatrix<f64>,
    tol: f64,
) {
    for k in 0..analytic.ncols() {
        let scale = analytic.column(k).norm().max(1.0);
        let diff = (analytic.column(k) - numeric.column(k)).norm();
        assert!(
            diff <= tol * scale,
            "{what}: column {k} differs by {diff:e} (scale {scale}):\nanalytic {}\nnumeric  {}",
            analytic.column(k).transpose(),
            numeric.column(k).transpose()
        );
    }
}

pub fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    rng.random_range(lo..hi)
}
