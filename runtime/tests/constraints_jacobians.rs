//! Every analytic constraint Jacobian against central finite differences on the manifold:
//! column k of `(e(q ⊕ ε e_k) - e(q ⊕ -ε e_k)) / 2ε`, ε = 1e-6, at seeded random
//! configurations, tolerance 1e-6 relative to the column norm (at least 1).

#[path = "constraints_fixture.rs"]
mod fixture;

use agimus_runtime::constraints::{
    update_kinematics, AttachedFrame, ComBetweenFeet, ContactPairs, DifferentiableFunction,
    LockedJoint, Placement, PlacementComplement, RelativeTransformation, Requirements, WorldPoses,
};
use agimus_runtime::math::Se3;
use agimus_runtime::model::{frame_jacobian, Data, JointId, Model, ReferenceFrame};
use fixture::*;
use nalgebra::{DMatrix, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const EPS: f64 = 1e-6;
const TOL: f64 = 1e-6;
const SAMPLES: usize = 12;

fn frame(model: &Model, name: &str) -> AttachedFrame {
    AttachedFrame::new(Some(model.frame_id(name).expect(name)), Se3::identity())
}

fn check(model: &Model, f: &dyn DifferentiableFunction, rhs: &[f64], seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for s in 0..SAMPLES {
        let q = random_configuration(model, &mut rng);
        let (a, n) = jacobians(model, f, rhs, &q, EPS);
        let what = format!("{} sample {s}", f.name());
        assert_jacobians_match(&what, &a, &n, TOL);
        check_dependencies(&what, model, f, rhs, &q, &n, &mut rng);
    }
}

/// `depends_on` keeps its promise: a joint whose coordinates move the error (a nonzero
/// finite-difference column) is declared, and moving the coordinates of a joint that is
/// not declared leaves the error bit for bit the same.
fn check_dependencies(
    what: &str,
    model: &Model,
    f: &dyn DifferentiableFunction,
    rhs: &[f64],
    q: &[f64],
    numeric: &DMatrix<f64>,
    rng: &mut ChaCha8Rng,
) {
    let m = f.error_size();
    let mut data = Data::new(model);
    let error_at = |data: &mut Data, q: &[f64]| {
        update_kinematics(model, data, q, f.requirements());
        let mut e = vec![0.0; m];
        f.error(model, data, q, rhs, &mut e);
        e
    };
    let e0 = error_at(&mut data, q);
    for (index, j) in model.joints().iter().enumerate() {
        if j.nv == 0 {
            continue;
        }
        let joint = JointId::new(index);
        let columns = j.idx_v..j.idx_v + j.nv;
        let moves = columns.clone().any(|k| numeric.column(k).norm() > 1e-9);
        let declared = f.depends_on(model, joint);
        assert!(
            !moves || declared,
            "{what}: {} moves it, undeclared",
            j.name
        );
        if declared {
            continue;
        }
        // Only this joint's coordinates change (integrating the others by zero may round).
        let v: Vec<f64> = columns.map(|_| uniform(rng, -0.5, 0.5)).collect();
        let mut p = q.to_vec();
        let at = j.idx_q..j.idx_q + j.nq;
        j.kind.space().integrate(&q[at.clone()], &v, &mut p[at]);
        let moved = error_at(&mut data, &p);
        let same = e0
            .iter()
            .zip(&moved)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(
            same,
            "{what}: moving {} changed it: {e0:?} -> {moved:?}",
            j.name
        );
    }
}

#[test]
fn attached_frame_jacobian_matches_the_model_frame_jacobian() {
    let model = build(&test_system());
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut data = Data::new(&model);
    let nv = model.nv();
    for name in ["arm/gripper", "arm/l2", "box/handle", "tray/top"] {
        let id = model.frame_id(name).unwrap();
        let f = AttachedFrame::new(Some(id), Se3::identity());
        for _ in 0..4 {
            let q = random_configuration(&model, &mut rng);
            update_kinematics(
                &model,
                &mut data,
                &q,
                Requirements {
                    kinematics: true,
                    center_of_mass: false,
                },
            );
            let mut mine = DMatrix::zeros(6, nv);
            f.local_jacobian(&model, &data, &mut mine);
            let mut theirs = DMatrix::zeros(6, nv);
            frame_jacobian(&model, &mut data, id, ReferenceFrame::Local, &mut theirs);
            assert!((&mine - &theirs).amax() < 1e-12, "{name}");
            let x = f.pose(&model, &data);
            assert!(x.approx_eq(&data.frame_placements[id.index()], 1e-12));
        }
    }
}

#[test]
fn grasp_jacobian() {
    let model = build(&test_system());
    let f = RelativeTransformation::new(
        "arm/gripper grasps box/handle",
        &model,
        frame(&model, "arm/gripper"),
        frame(&model, "box/handle"),
        [true; 6],
    );
    check(&model, &f, &[0.0; 6], 11);
}

#[test]
fn pregrasp_and_partial_mask_jacobian() {
    let model = build(&test_system());
    let handle = model.frame_id("box/handle").unwrap();
    let f = RelativeTransformation::new(
        "arm/gripper pregrasps box/handle",
        &model,
        frame(&model, "arm/gripper"),
        AttachedFrame::new(
            Some(handle),
            Se3::from_translation(Vector3::new(-0.08, 0.0, 0.0)),
        ),
        [true, true, true, false, true, true],
    );
    assert_eq!(f.error_size(), 5);
    check(&model, &f, &[0.0; 5], 12);
}

#[test]
fn grasp_complement_jacobian_and_world_reference() {
    let model = build(&test_system());
    let f = RelativeTransformation::new(
        "complement",
        &model,
        frame(&model, "arm/gripper"),
        frame(&model, "box/handle"),
        [false, false, false, true, false, false],
    );
    check(&model, &f, &[0.3], 13);
    let w = RelativeTransformation::new(
        "world",
        &model,
        AttachedFrame::new(
            None,
            Se3::from_rpy(0.1, 0.2, 0.3, Vector3::new(0.1, 0.0, 0.2)),
        ),
        frame(&model, "tray/top"),
        [true; 6],
    );
    check(&model, &w, &[0.0; 6], 14);
}

#[test]
fn locked_joint_jacobians_for_every_joint_kind() {
    let model = build(&test_system());
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    for name in ["arm/j2", "arm/j4", "box/root_joint", "tray/root_joint"] {
        let id = model.joint_id(name).unwrap();
        let f = LockedJoint::new(name, &model, id).unwrap();
        let q0 = random_configuration(&model, &mut rng);
        let j = model.joint(id);
        let rhs = q0[j.idx_q..j.idx_q + j.nq].to_vec();
        check(&model, &f, &rhs, 16);
    }
    let mimic = model.joint_id("arm/jf").unwrap();
    assert!(LockedJoint::new("mimic", &model, mimic).is_err());
}

#[test]
fn world_poses_jacobian() {
    let model = build(&test_system());
    let f = WorldPoses::new(
        "feet",
        &model,
        vec![frame(&model, "arm/gripper"), frame(&model, "tray/top")],
    );
    let rhs = [
        0.1,
        0.2,
        0.3,
        0.0,
        0.0,
        0.38941834230865,
        0.92106099400289, //
        -0.2,
        0.0,
        0.1,
        0.0,
        0.0,
        0.0,
        1.0,
    ];
    check(&model, &f, &rhs, 17);
}

#[test]
fn com_between_feet_jacobian_and_value() {
    let model = build(&test_system());
    let arm = model.body_id("arm").unwrap();
    let f = ComBetweenFeet::new(
        "balance",
        &model,
        arm,
        vec![frame(&model, "arm/tool"), frame(&model, "tray/top")],
    )
    .unwrap();
    check(&model, &f, &[0.0; 2], 18);
    // Value against the model's own centre of mass of the body.
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let q = random_configuration(&model, &mut rng);
    let mut data = Data::new(&model);
    let c = agimus_runtime::model::body_center_of_mass(&model, &mut data, &q, arm);
    update_kinematics(&model, &mut data, &q, f.requirements());
    let mut v = [0.0; 2];
    f.value(&model, &data, &q, &mut v);
    let mid = (frame(&model, "arm/tool").pose(&model, &data).translation
        + frame(&model, "tray/top").pose(&model, &data).translation)
        / 2.0;
    assert!((v[0] - (c.x - mid.x)).abs() < 1e-12 && (v[1] - (c.y - mid.y)).abs() < 1e-12);
    assert!((f.center_of_mass(&data) - c).norm() < 1e-12);
}

fn test_pairs(model: &Model) -> ContactPairs {
    ContactPairs::new(
        vec![
            polygon(model, "box/bottom", "box/base_link", &TEST_BOX_BOTTOM),
            polygon(model, "box/side", "box/base_link", &TEST_BOX_SIDE),
        ],
        vec![polygon(model, "tray/top", "tray/top", &TEST_TRAY_TOP)],
    )
}

/// A configuration with the box resting near the tray top (inside the polygon), perturbed.
fn near_placement(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut q = random_configuration(model, rng);
    let mut data = Data::new(model);
    update_kinematics(
        model,
        &mut data,
        &q,
        Requirements {
            kinematics: true,
            center_of_mass: false,
        },
    );
    let top = frame(model, "tray/top").pose(model, &data);
    let yaw = uniform(rng, -3.0, 3.0);
    let local = Se3::from_rpy(
        uniform(rng, -0.05, 0.05),
        uniform(rng, -0.05, 0.05),
        yaw,
        Vector3::new(uniform(rng, -0.2, 0.2), uniform(rng, -0.1, 0.1), 0.021),
    );
    let x = top * local;
    let b = model.joint(model.joint_id("box/root_joint").unwrap());
    let quat = x.quaternion_xyzw();
    q[b.idx_q..b.idx_q + 3].copy_from_slice(x.translation.as_slice());
    q[b.idx_q + 3..b.idx_q + 7].copy_from_slice(&quat);
    q
}

#[test]
fn placement_jacobian_inside_and_outside_the_support() {
    let model = build(&test_system());
    let f = Placement::new("place_box", &model, test_pairs(&model), 1e-4);
    // Random configurations: the box is almost always outside the tray polygon.
    check(&model, &f, &[0.0; 5], 20);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for s in 0..SAMPLES {
        let q = near_placement(&model, &mut rng);
        let (a, n) = jacobians(&model, &f, &[0.0; 5], &q, EPS);
        assert_jacobians_match(&format!("placement near, sample {s}"), &a, &n, TOL);
    }
}

#[test]
fn placement_complement_jacobian() {
    let model = build(&test_system());
    let f = PlacementComplement::new("place_box/complement", &model, test_pairs(&model));
    check(&model, &f, &[0.1, -0.1, 2.0], 22);
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for s in 0..SAMPLES {
        let q = near_placement(&model, &mut rng);
        let (a, n) = jacobians(&model, &f, &[0.1, -0.1, 3.0], &q, EPS);
        assert_jacobians_match(&format!("complement near, sample {s}"), &a, &n, TOL);
    }
}

#[test]
fn placement_value_on_the_support_is_zero() {
    let model = build(&test_system());
    let f = Placement::new("place_box", &model, test_pairs(&model), 1e-4);
    let c = PlacementComplement::new("place_box/complement", &model, test_pairs(&model));
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    let mut q = random_configuration(&model, &mut rng);
    let mut data = Data::new(&model);
    let req = Requirements {
        kinematics: true,
        center_of_mass: false,
    };
    update_kinematics(&model, &mut data, &q, req);
    let top = frame(&model, "tray/top").pose(&model, &data);
    // Box bottom (2 cm below its origin) 0.1 mm above the tray top at (0.05, -0.03), yaw 0.7.
    let x = top * Se3::from_rpy(0.0, 0.0, 0.7, Vector3::new(0.05, -0.03, 0.0201));
    let b = model.joint(model.joint_id("box/root_joint").unwrap());
    q[b.idx_q..b.idx_q + 3].copy_from_slice(x.translation.as_slice());
    q[b.idx_q + 3..b.idx_q + 7].copy_from_slice(&x.quaternion_xyzw());
    update_kinematics(&model, &mut data, &q, req);
    let mut v = [1.0; 5];
    f.value(&model, &data, &q, &mut v);
    assert!(v.iter().all(|e| e.abs() < 1e-12), "{v:?}");
    // Complement: the tray's contact frame E is centred on its polygon with x towards the
    // first vertex (-0.3, -0.2): rotated by a = atan2(-0.2, -0.3) about the top link's z. The
    // bottom face's frame is centred on the face, x towards its first vertex (-0.02, -0.02)
    // (-135° in the box frame), turned over about x: heading 0.7 - 3π/4 in the top link.
    c.value(&model, &data, &q, &mut v[..3]);
    let a = (-0.2f64).atan2(-0.3);
    let (sa, ca) = a.sin_cos();
    let (px, py) = (ca * 0.05 + sa * -0.03, -sa * 0.05 + ca * -0.03);
    assert!(
        (v[0] - px).abs() < 1e-12 && (v[1] - py).abs() < 1e-12,
        "{v:?}"
    );
    let expected = 0.7 - 3.0 * std::f64::consts::FRAC_PI_4 - a;
    assert!(
        (agimus_wrap(v[2] - expected)).abs() < 1e-12,
        "{v:?} vs {expected}"
    );
    // Lifted by 1 cm: the placement's first row is the extra gap.
    let lifted = top * Se3::from_rpy(0.0, 0.0, 0.7, Vector3::new(0.05, -0.03, 0.0301));
    q[b.idx_q..b.idx_q + 3].copy_from_slice(lifted.translation.as_slice());
    update_kinematics(&model, &mut data, &q, req);
    f.value(&model, &data, &q, &mut v);
    assert!((v[0] - 0.01).abs() < 1e-12, "{v:?}");
    // On the plane but beyond the edge x = 0.3 by 5 cm, then beyond the corner (0.3, 0.2)
    // by (3, 4) cm: rows 3, 4 are the offset (5 cm long both times, in E's axes), the other
    // rows stay zero.
    for (x, y) in [(0.35, 0.0), (0.33, 0.24)] {
        let out = top * Se3::from_rpy(0.0, 0.0, 0.7, Vector3::new(x, y, 0.0201));
        q[b.idx_q..b.idx_q + 3].copy_from_slice(out.translation.as_slice());
        q[b.idx_q + 3..b.idx_q + 7].copy_from_slice(&out.quaternion_xyzw());
        update_kinematics(&model, &mut data, &q, req);
        f.value(&model, &data, &q, &mut v);
        assert!(v[..3].iter().all(|e| e.abs() < 1e-12), "{v:?}");
        assert!(
            ((v[3].powi(2) + v[4].powi(2)).sqrt() - 0.05).abs() < 1e-12,
            "{v:?}"
        );
    }
}

fn agimus_wrap(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    a - two_pi * (a / two_pi).round()
}

#[test]
fn talos_balance_jacobians() {
    let model = build(&talos_system());
    let talos = model.body_id("talos").unwrap();
    let feet = vec![
        frame(&model, "talos/left_sole_link"),
        frame(&model, "talos/right_sole_link"),
    ];
    let com = ComBetweenFeet::new("balance/com", &model, talos, feet.clone()).unwrap();
    let poses = WorldPoses::new("balance/feet", &model, feet);
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    for s in 0..3 {
        let q = random_configuration(&model, &mut rng);
        let (a, n) = jacobians(&model, &com, &[0.0; 2], &q, EPS);
        assert_jacobians_match(&format!("talos com {s}"), &a, &n, TOL);
        let what = format!("talos com {s}");
        check_dependencies(&what, &model, &com, &[0.0; 2], &q, &n, &mut rng);
        let rhs = [
            0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 1.0, //
            0.0, -0.1, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        let (a, n) = jacobians(&model, &poses, &rhs, &q, EPS);
        assert_jacobians_match(&format!("talos feet {s}"), &a, &n, TOL);
        let what = format!("talos feet {s}");
        check_dependencies(&what, &model, &poses, &rhs, &q, &n, &mut rng);
    }
}
