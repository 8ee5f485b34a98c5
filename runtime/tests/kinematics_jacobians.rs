//! Frame Jacobians (World, Local, LocalWorldAligned), centre-of-mass Jacobians and the
//! whole-configuration operations, checked against central finite differences on the
//! manifold: `q± = integrate(q, ±ε e_k)`, ε = 1e-6, tolerance 1e-6 (≈ √ε).
//!
//! Models: a fixture with every joint kind (planar root, revolute about a skew axis,
//! continuous, prismatic, a mimic joint, fixed joints, extra frames) plus a free-flying
//! object, and the Talos humanoid with a free-flyer root.

use std::f64::consts::FRAC_1_SQRT_2;

use agimus_runtime::math::{exp6, log6, Pose, Se3};
use agimus_runtime::model::configuration::{
    difference, dintegrate_dv, distance, integrate, interpolate, normalize, random_configuration,
    weighted_distance,
};
use agimus_runtime::model::{
    body_center_of_mass, center_of_mass, compute_frame_jacobian, forward_kinematics,
    jacobian_body_center_of_mass, jacobian_center_of_mass, saturate, update_frame_placements,
    within_limits, BodyDescription, Data, ExtraFrame, FrameId, Model, PackageResolver,
    ReferenceFrame, RootJoint, SystemDescription, UrdfSource,
};
use nalgebra::{DMatrix, Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "support/reference_model.rs"]
mod reference_model;
use reference_model::reference_model;

const EPS: f64 = 1e-6;
const TOL: f64 = 1e-6;

pub const ARM_URDF: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base">
    <inertial><origin xyz="0.01 0 0.05" rpy="0 0 0"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="l1">
    <inertial><origin xyz="0 0.02 0.2" rpy="0.1 0.2 0.3"/><mass value="1"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.01"/></inertial>
    <collision><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.05 0 0" rpy="0 0 0"/><mass value="0.8"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="l3">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><geometry><capsule radius="0.02" length="0.1"/></geometry></collision>
  </link>
  <link name="l4">
    <inertial><origin xyz="0 0.01 0.04" rpy="0 0 0"/><mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="tool">
    <inertial><origin xyz="0 0 0.02" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <link name="finger">
    <inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.05"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0 0 0.2"/>
    <axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.4" rpy="0.3 0 0"/>
    <axis xyz="0 1 1"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/><origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.2" effort="50" velocity="0.5"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/><origin xyz="0 0.05 0.1" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0.3 -0.5 0.8"/><limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="l4"/><child link="tool"/><origin xyz="0 0 0.1" rpy="0 1.0 0"/>
  </joint>
  <joint name="finger_joint" type="revolute">
    <parent link="tool"/><child link="finger"/><origin xyz="0 0.02 0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="j4" multiplier="-1.5" offset="0.2"/>
  </joint>
</robot>"#;

pub const BOX_URDF: &str = r#"<?xml version="1.0"?>
<robot name="box">
  <link name="base_link">
    <inertial><origin xyz="0.01 0.02 0.03" rpy="0 0 0"/><mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><geometry><box size="0.04 0.04 0.04"/></geometry></collision>
  </link>
</robot>"#;

fn fixture() -> Model {
    let system = SystemDescription {
        bodies: vec![
            BodyDescription {
                name: "arm".to_owned(),
                urdf: UrdfSource::Text(ARM_URDF.to_owned()),
                srdf: None,
                root_joint: RootJoint::Planar,
                base_pose: Pose {
                    xyz: [0.3, -0.2, 0.1],
                    quat_xyzw: [0.0, 0.0, 0.38268343236508984, 0.9238795325112867],
                },
                extra_frames: vec![ExtraFrame {
                    name: "gripper".to_owned(),
                    link: "tool".to_owned(),
                    placement: Pose {
                        xyz: [0.0, 0.0, 0.13],
                        quat_xyzw: [0.0, FRAC_1_SQRT_2, 0.0, FRAC_1_SQRT_2],
                    },
                }],
                translation_bounds: Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 0.0]]),
                collision: Default::default(),
            },
            BodyDescription {
                name: "box".to_owned(),
                urdf: UrdfSource::Text(BOX_URDF.to_owned()),
                srdf: None,
                root_joint: RootJoint::Freeflyer,
                base_pose: Pose::IDENTITY,
                extra_frames: vec![ExtraFrame {
                    name: "handle".to_owned(),
                    link: "base_link".to_owned(),
                    placement: Pose {
                        xyz: [0.0, 0.0, 0.05],
                        quat_xyzw: [0.5, 0.5, 0.5, 0.5],
                    },
                }],
                translation_bounds: Some([[-0.5, 0.5], [-0.5, 0.5], [0.0, 1.0]]),
                collision: Default::default(),
            },
        ],
    };
    Model::build(&system, &PackageResolver::new()).expect("fixture builds")
}

fn talos() -> Model {
    reference_model(
        "talos",
        "talos_reduced.urdf",
        RootJoint::Freeflyer,
        Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.5]]),
    )
}

fn samples(model: &Model, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut q = vec![0.0; model.nq()];
            random_configuration(model, &mut rng, &mut q).expect("bounded model");
            q
        })
        .collect()
}

fn displaced(model: &Model, q: &[f64], k: usize, step: f64) -> Vec<f64> {
    let mut v = vec![0.0; model.nv()];
    v[k] = step;
    let mut out = vec![0.0; model.nq()];
    integrate(model, q, &v, &mut out);
    out
}

fn placement_at(model: &Model, data: &mut Data, q: &[f64], frame: FrameId) -> Se3 {
    forward_kinematics(model, data, q);
    update_frame_placements(model, data);
    data.frame_placements[frame.index()]
}

/// Finite-difference Jacobian column of a frame, in the three reference frames, computed
/// from placements only.
fn fd_columns(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    k: usize,
) -> [Vector6<f64>; 3] {
    let x0 = placement_at(model, data, q, frame);
    let xp = placement_at(model, data, &displaced(model, q, k, EPS), frame);
    let xm = placement_at(model, data, &displaced(model, q, k, -EPS), frame);
    // Body twist (LOCAL) and spatial twist (WORLD).
    let local = (log6(&x0.inverse_mul(&xp)) - log6(&x0.inverse_mul(&xm))) / (2.0 * EPS);
    let world = (log6(&(xp * x0.inverse())) - log6(&(xm * x0.inverse()))) / (2.0 * EPS);
    let lin = (xp.translation - xm.translation) / (2.0 * EPS);
    let ang = x0.rotation * local.fixed_rows::<3>(3);
    let lwa = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
    [world, local, lwa]
}

fn check_frame_jacobians(model: &Model, frames: &[&str], qs: &[Vec<f64>]) {
    let mut data = Data::new(model);
    let mut j = DMatrix::zeros(6, model.nv());
    for q in qs {
        for name in frames {
            let frame = model
                .frame_id(name)
                .unwrap_or_else(|| panic!("frame {name}"));
            let mut analytic = Vec::new();
            for rf in [
                ReferenceFrame::World,
                ReferenceFrame::Local,
                ReferenceFrame::LocalWorldAligned,
            ] {
                compute_frame_jacobian(model, &mut data, q, frame, rf, &mut j);
                analytic.push(j.clone());
            }
            for k in 0..model.nv() {
                let fd = fd_columns(model, &mut data, q, frame, k);
                for (r, name_rf) in ["World", "Local", "LocalWorldAligned"].iter().enumerate() {
                    let col = analytic[r].column(k);
                    assert!(
                        (col - fd[r]).norm() < TOL,
                        "{name} {name_rf} column {k}: analytic {col:?} vs fd {:?}",
                        fd[r]
                    );
                }
            }
        }
    }
}

#[test]
fn fixture_structure() {
    let m = fixture();
    // planar root 4/3, j1 j2 j3 j4 1 each, mimic 0, box free-flyer 7/6.
    assert_eq!((m.nq(), m.nv()), (4 + 4 + 7, 3 + 4 + 6));
    let finger = m.joint(m.joint_id("arm/finger_joint").unwrap());
    assert_eq!((finger.nq, finger.nv), (0, 0));
    assert_eq!(finger.mimic.unwrap().joint, m.joint_id("arm/j4").unwrap());
    // The fixed joint's child link is a frame of j4.
    let tool = m.frame(m.frame_id("arm/tool").unwrap());
    assert_eq!(tool.parent_joint, m.joint_id("arm/j4"));
    assert!(m.joint_id("arm/tool_joint").is_none());
    // Extra frame composed through the fixed joint.
    let gripper = m.frame(m.frame_id("arm/gripper").unwrap());
    assert_eq!(gripper.parent_joint, m.joint_id("arm/j4"));
    assert_eq!(gripper.link, m.frame_id("arm/tool").unwrap());
    // Mass: every link of the arm moves (planar root) plus the box.
    let mass = 2.0 + 1.0 + 0.8 + 0.5 + 0.3 + 0.1 + 0.05 + 0.4;
    assert!((m.total_mass() - mass).abs() < 1e-12);
    // Continuous joint: unbounded, velocity unknown.
    let j2 = m.joint(m.joint_id("arm/j2").unwrap());
    assert_eq!(m.lower_limits()[j2.idx_q], f64::NEG_INFINITY);
    assert_eq!(m.velocity_limits()[j2.idx_v], f64::INFINITY);
    let j3 = m.joint(m.joint_id("arm/j3").unwrap());
    assert_eq!(
        (m.lower_limits()[j3.idx_q], m.upper_limits()[j3.idx_q]),
        (0.0, 0.2)
    );
    assert_eq!(m.effort_limits()[j3.idx_v], 50.0);
    // Geometry descriptions.
    assert_eq!(m.collision_geometries().len(), 5);
    assert_eq!(m.neutral().as_slice()[..4], [0.0, 0.0, 1.0, 0.0]);
}

#[test]
fn forward_kinematics_by_hand() {
    let m = fixture();
    let mut data = Data::new(&m);
    let mut q = m.neutral().clone_owned();
    let j1 = m.joint(m.joint_id("arm/j1").unwrap());
    q[j1.idx_q] = 0.5;
    forward_kinematics(&m, &mut data, q.as_slice());
    // Joint j1: X_W,root = base pose; X_root,j1 = (rz 0.2, z 0.1); rotation by 0.5 about -z.
    let base = Se3::from_quaternion_xyzw(
        [0.0, 0.0, 0.38268343236508984, 0.9238795325112867],
        Vector3::new(0.3, -0.2, 0.1),
    );
    let expected = base * Se3::from_rpy(0.0, 0.0, 0.2 - 0.5, Vector3::new(0.0, 0.0, 0.1));
    let id = m.joint_id("arm/j1").unwrap();
    assert!(data.joint_placements[id.index()].approx_eq(&expected, 1e-14));
    // The mimic joint's value follows j4: -1.5 q4 + 0.2.
    let j4 = m.joint(m.joint_id("arm/j4").unwrap());
    q[j4.idx_q] = 0.4;
    forward_kinematics(&m, &mut data, q.as_slice());
    let f = m.joint_id("arm/finger_joint").unwrap();
    assert!((data.joint_values[f.index()] - (-1.5 * 0.4 + 0.2)).abs() < 1e-15);
    // The box's free-flyer: q = pose directly (identity base pose).
    let b = m.joint(m.joint_id("box/root_joint").unwrap());
    let pose = [0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0];
    q.as_mut_slice()[b.idx_q..b.idx_q + 7].copy_from_slice(&pose);
    forward_kinematics(&m, &mut data, q.as_slice());
    let handle = m.frame_id("box/handle").unwrap();
    update_frame_placements(&m, &mut data);
    let h = data.frame_placements[handle.index()];
    assert!((h.translation - Vector3::new(0.1, 0.2, 0.35)).norm() < 1e-15);
}

#[test]
fn fixture_frame_jacobians_match_finite_differences() {
    let m = fixture();
    let qs = samples(&m, 8, 1);
    check_frame_jacobians(
        &m,
        &[
            "arm/finger",
            "arm/gripper",
            "arm/l2",
            "arm/base",
            "box/handle",
        ],
        &qs,
    );
}

#[test]
fn talos_frame_jacobians_match_finite_differences() {
    let m = talos();
    let qs = samples(&m, 3, 2);
    check_frame_jacobians(
        &m,
        &[
            "talos/gripper_left_base_link",
            "talos/left_sole_link",
            "talos/head_2_link",
        ],
        &qs,
    );
}

fn check_com_jacobian(m: &Model, qs: &[Vec<f64>], body: Option<&str>) {
    let mut data = Data::new(m);
    let mut j = DMatrix::zeros(3, m.nv());
    let com = |data: &mut Data, q: &[f64]| match body {
        Some(b) => body_center_of_mass(m, data, q, m.body_id(b).unwrap()),
        None => center_of_mass(m, data, q),
    };
    for q in qs {
        let c = match body {
            Some(b) => jacobian_body_center_of_mass(m, &mut data, q, m.body_id(b).unwrap(), &mut j),
            None => jacobian_center_of_mass(m, &mut data, q, &mut j),
        };
        assert!((c - com(&mut data, q)).norm() < 1e-14);
        for k in 0..m.nv() {
            let fd = (com(&mut data, &displaced(m, q, k, EPS))
                - com(&mut data, &displaced(m, q, k, -EPS)))
                / (2.0 * EPS);
            assert!(
                (j.column(k) - fd).norm() < TOL,
                "CoM column {k}: {:?} vs {fd:?}",
                j.column(k)
            );
        }
    }
}

#[test]
fn com_jacobians_match_finite_differences() {
    let m = fixture();
    let qs = samples(&m, 8, 3);
    check_com_jacobian(&m, &qs, None);
    check_com_jacobian(&m, &qs, Some("arm"));
    check_com_jacobian(&m, &qs, Some("box"));
    let t = talos();
    check_com_jacobian(&t, &samples(&t, 3, 4), None);
}

#[test]
fn com_by_hand() {
    let m = fixture();
    let mut data = Data::new(&m);
    let mut q = m.neutral().clone_owned();
    let b = m.joint(m.joint_id("box/root_joint").unwrap());
    q.as_mut_slice()[b.idx_q..b.idx_q + 3].copy_from_slice(&[1.0, 2.0, 3.0]);
    let c = body_center_of_mass(&m, &mut data, q.as_slice(), m.body_id("box").unwrap());
    assert!((c - Vector3::new(1.01, 2.02, 3.03)).norm() < 1e-14);
}

#[test]
fn configuration_operations_over_the_model() {
    let m = fixture();
    let qs = samples(&m, 20, 5);
    let (nq, nv) = (m.nq(), m.nv());
    for pair in qs.windows(2) {
        let (q0, q1) = (&pair[0], &pair[1]);
        assert!(within_limits(&m, q0, 0.0));
        let mut v = vec![0.0; nv];
        difference(&m, q0, q1, &mut v);
        let mut back = vec![0.0; nq];
        integrate(&m, q0, &v, &mut back);
        let mut e = vec![0.0; nv];
        difference(&m, &back, q1, &mut e);
        assert!(e.iter().all(|x| x.abs() < 1e-10));
        let d = distance(&m, q0, q1);
        assert!((d - distance(&m, q1, q0)).abs() < 1e-9);
        assert!((d - v.iter().map(|x| x * x).sum::<f64>().sqrt()).abs() < 1e-12);
        let w = vec![4.0; nv];
        assert!((weighted_distance(&m, q0, q1, &w) - 2.0 * d).abs() < 1e-12);
        let mut mid = vec![0.0; nq];
        interpolate(&m, q0, q1, 0.5, &mut mid);
        assert!((distance(&m, q0, &mid) - 0.5 * d).abs() < 1e-9);
        interpolate(&m, q0, q1, 0.0, &mut mid);
        assert!(distance(&m, q0, &mid) < 1e-12);
    }
    // Normalisation and saturation.
    let mut q = qs[0].clone();
    let b = m.joint(m.joint_id("box/root_joint").unwrap());
    for c in &mut q[b.idx_q + 3..b.idx_q + 7] {
        *c *= 3.0;
    }
    normalize(&m, &mut q);
    let n: f64 = q[b.idx_q + 3..b.idx_q + 7].iter().map(|c| c * c).sum();
    assert!((n - 1.0).abs() < 1e-15);
    let j3 = m.joint(m.joint_id("arm/j3").unwrap());
    q[j3.idx_q] = 0.5;
    assert!(!within_limits(&m, &q, 1e-9));
    assert!(saturate(&m, &mut q));
    assert_eq!(q[j3.idx_q], 0.2);
    assert!(within_limits(&m, &q, 0.0));
    // dintegrate_dv at v = 0 is the identity.
    let mut jv = DMatrix::zeros(nv, nv);
    dintegrate_dv(&m, &qs[0], &vec![0.0; nv], &mut jv);
    assert!((jv - DMatrix::<f64>::identity(nv, nv)).amax() < 1e-15);
    // Free-flyer integrate is q · exp6(v).
    let mut v = vec![0.0; nv];
    v[b.idx_v..b.idx_v + 6].copy_from_slice(&[0.1, -0.2, 0.3, 0.4, -0.5, 0.6]);
    let mut out = vec![0.0; nq];
    integrate(&m, &qs[0], &v, &mut out);
    let x0 = Se3::from_quaternion_xyzw(
        [
            qs[0][b.idx_q + 3],
            qs[0][b.idx_q + 4],
            qs[0][b.idx_q + 5],
            qs[0][b.idx_q + 6],
        ],
        Vector3::new(qs[0][b.idx_q], qs[0][b.idx_q + 1], qs[0][b.idx_q + 2]),
    );
    let expected = x0 * exp6(&Vector6::new(0.1, -0.2, 0.3, 0.4, -0.5, 0.6));
    let got = Se3::from_quaternion_xyzw(
        [
            out[b.idx_q + 3],
            out[b.idx_q + 4],
            out[b.idx_q + 5],
            out[b.idx_q + 6],
        ],
        Vector3::new(out[b.idx_q], out[b.idx_q + 1], out[b.idx_q + 2]),
    );
    assert!(got.approx_eq(&expected, 1e-12));
}

#[test]
fn random_configuration_needs_bounds() {
    let m = talos();
    let unbounded = m.clone();
    // talos() sets bounds; a model without translation bounds refuses to sample.
    let free = reference_model("talos", "talos_reduced.urdf", RootJoint::Freeflyer, None);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut q = vec![0.0; free.nq()];
    let err = random_configuration(&free, &mut rng, &mut q).unwrap_err();
    assert!(err.to_string().contains("talos/root_joint"), "{err}");
    // Bounds set afterwards make it work.
    let root = free.joint_id("talos/root_joint").unwrap();
    let bounded = free
        .with_joint_bounds(
            root,
            &[-1.0, -1.0, 0.0, -1.0, -1.0, -1.0, -1.0],
            &[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
        )
        .unwrap();
    random_configuration(&bounded, &mut rng, &mut q).unwrap();
    assert!(within_limits(&bounded, &q, 0.0));
    assert_eq!(unbounded.nq(), 39);
}
