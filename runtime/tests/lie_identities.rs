//! Lie-group identities of `math` at seeded random samples, and every tangent Jacobian
//! (`jexp3`, `jlog3`, `jexp6`, `jlog6`, integrate/difference Jacobians of each joint space)
//! against central finite differences on the manifold.
//!
//! Finite differences use ε = 1e-6 (central), so the truncation error is O(ε²) ≈ 1e-12 and
//! the rounding error O(1e-16 / ε) ≈ 1e-10; the tolerance is 1e-6 (≈ √ε, as Pinocchio).

use std::f64::consts::PI;

use agimus_runtime::math::{
    exp3, exp6, jexp3, jexp6, jlog3, jlog6, log3, log6, skew, unskew, JointSpace, Pose, Se3,
};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const EPS: f64 = 1e-6;
const FD_TOL: f64 = 1e-6;
const SAMPLES: usize = 50;

fn rng() -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(20261216)
}

fn random_vec3(rng: &mut ChaCha8Rng, radius: f64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.norm() <= 1.0 {
            return v * radius;
        }
    }
}

fn random_twist(rng: &mut ChaCha8Rng) -> Vector6<f64> {
    let rho = random_vec3(rng, 2.0);
    let omega = random_vec3(rng, 3.0);
    Vector6::new(rho.x, rho.y, rho.z, omega.x, omega.y, omega.z)
}

fn random_se3(rng: &mut ChaCha8Rng) -> Se3 {
    exp6(&random_twist(rng))
}

fn e6(k: usize) -> Vector6<f64> {
    let mut e = Vector6::zeros();
    e[k] = 1.0;
    e
}

#[test]
fn skew_is_cross_product() {
    let mut r = rng();
    for _ in 0..SAMPLES {
        let (a, b) = (random_vec3(&mut r, 1.0), random_vec3(&mut r, 1.0));
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
        assert!((unskew(&skew(&a)) - a).norm() < 1e-15);
    }
}

#[test]
fn so3_exp_log_round_trip() {
    let mut r = rng();
    let mut omegas: Vec<Vector3<f64>> = (0..SAMPLES).map(|_| random_vec3(&mut r, 3.1)).collect();
    // Small and near-π angles.
    omegas.push(Vector3::new(1e-9, -2e-9, 3e-10));
    omegas.push(Vector3::zeros());
    omegas.push(Vector3::new(0.0, 0.0, PI - 1e-7));
    omegas.push(Vector3::new(1.0, 2.0, -1.0).normalize() * (PI - 1e-5));
    for w in omegas {
        let rot = exp3(&w);
        assert!((rot.transpose() * rot - Matrix3::identity()).amax() < 1e-14);
        assert!((rot.determinant() - 1.0).abs() < 1e-14);
        assert!((log3(&rot) - w).norm() < 1e-9, "log3(exp3({w:?}))");
    }
    // exp(log R) = R for rotations of angle up to π.
    for _ in 0..SAMPLES {
        let rot = exp3(&random_vec3(&mut r, PI));
        assert!((exp3(&log3(&rot)) - rot).amax() < 1e-12);
    }
    let half_turn = exp3(&Vector3::new(0.0, PI, 0.0));
    assert!((exp3(&log3(&half_turn)) - half_turn).amax() < 1e-12);
}

#[test]
fn exp3_matches_rodrigues_by_hand() {
    // A quarter turn about z maps x to y.
    let rot = exp3(&Vector3::new(0.0, 0.0, PI / 2.0));
    assert!((rot * Vector3::x() - Vector3::y()).norm() < 1e-15);
}

#[test]
fn se3_exp_log_round_trip() {
    let mut r = rng();
    for _ in 0..SAMPLES {
        let xi = random_twist(&mut r);
        let x = exp6(&xi);
        assert!((log6(&x) - xi).norm() < 1e-9);
        let m = random_se3(&mut r);
        assert!(exp6(&log6(&m)).approx_eq(&m, 1e-12));
    }
    // A pure translation.
    let t = exp6(&Vector6::new(1.0, 2.0, 3.0, 0.0, 0.0, 0.0));
    assert!(t.approx_eq(&Se3::from_translation(Vector3::new(1.0, 2.0, 3.0)), 1e-15));
}

#[test]
fn se3_group_operations() {
    let mut r = rng();
    for _ in 0..SAMPLES {
        let (a, b) = (random_se3(&mut r), random_se3(&mut r));
        let p = random_vec3(&mut r, 1.0);
        assert!(((a * b).act_point(&p) - a.act_point(&b.act_point(&p))).norm() < 1e-12);
        assert!((a * a.inverse()).approx_eq(&Se3::identity(), 1e-12));
        assert!(a.inverse_mul(&b).approx_eq(&(a.inverse() * b), 1e-12));
        assert!((a.inverse_act_point(&a.act_point(&p)) - p).norm() < 1e-12);
        let m = random_twist(&mut r);
        assert!((a.act_motion(&m) - a.action_matrix() * m).norm() < 1e-12);
        assert!((a.inverse_act_motion(&a.act_motion(&m)) - m).norm() < 1e-12);
        // Adjoint: exp(Ad_a m) = a exp(m) a⁻¹.
        assert!(exp6(&a.act_motion(&m)).approx_eq(&(a * exp6(&m) * a.inverse()), 1e-10));
        // Pose round trip.
        let back = Se3::from_pose(&a.to_pose());
        assert!(back.approx_eq(&a, 1e-14));
        assert!(Pose::from_se3(&a).to_se3().approx_eq(&a, 1e-14));
        let iso = a.to_isometry();
        assert!(Se3::from_isometry(&iso).approx_eq(&a, 1e-14));
    }
}

#[test]
fn rpy_and_quaternion_conventions() {
    let (roll, pitch, yaw) = (0.3, -0.7, 1.9);
    let x = Se3::from_rpy(roll, pitch, yaw, Vector3::zeros());
    let expected =
        exp3(&(Vector3::z() * yaw)) * exp3(&(Vector3::y() * pitch)) * exp3(&(Vector3::x() * roll));
    assert!((x.rotation - expected).amax() < 1e-14);
    // A quaternion (x y z w) of a half turn about z.
    let q = Se3::from_quaternion_xyzw([0.0, 0.0, 1.0, 0.0], Vector3::zeros());
    assert!((q.rotation * Vector3::x() + Vector3::x()).norm() < 1e-15);
    // 90° about x: (sin 45°, 0, 0, cos 45°).
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let qx = Se3::from_quaternion_xyzw([h, 0.0, 0.0, h], Vector3::zeros());
    assert!((qx.rotation * Vector3::y() - Vector3::z()).norm() < 1e-15);
    let back = qx.quaternion_xyzw();
    for (a, b) in back.iter().zip([h, 0.0, 0.0, h]) {
        assert!((a - b).abs() < 1e-15);
    }
}

#[test]
fn jacobian_products_are_identity() {
    let mut r = rng();
    for _ in 0..SAMPLES {
        let w = random_vec3(&mut r, 3.0);
        assert!((jlog3(&exp3(&w)) * jexp3(&w) - Matrix3::identity()).amax() < 1e-9);
        let xi = random_twist(&mut r);
        assert!((jlog6(&exp6(&xi)) * jexp6(&xi) - Matrix6::identity()).amax() < 1e-9);
    }
}

#[test]
fn jexp3_and_jlog3_match_finite_differences() {
    let mut r = rng();
    for _ in 0..SAMPLES {
        let w = random_vec3(&mut r, 3.0);
        let rot = exp3(&w);
        let j = jexp3(&w);
        let jl = jlog3(&rot);
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = EPS;
            // exp3(w + δ) = exp3(w) exp3(J δ)
            let fd = (log3(&(rot.transpose() * exp3(&(w + e))))
                - log3(&(rot.transpose() * exp3(&(w - e)))))
                / (2.0 * EPS);
            assert!((fd - j.column(k)).norm() < FD_TOL, "jexp3 column {k}");
            let fd = (log3(&(rot * exp3(&e))) - log3(&(rot * exp3(&-e)))) / (2.0 * EPS);
            assert!((fd - jl.column(k)).norm() < FD_TOL, "jlog3 column {k}");
        }
    }
    // Small angles use the series: still consistent with finite differences.
    let w = Vector3::new(1e-5, -2e-5, 0.5e-5);
    let j = jexp3(&w);
    for k in 0..3 {
        let mut e = Vector3::zeros();
        e[k] = EPS;
        let rot = exp3(&w);
        let fd = (log3(&(rot.transpose() * exp3(&(w + e))))
            - log3(&(rot.transpose() * exp3(&(w - e)))))
            / (2.0 * EPS);
        assert!((fd - j.column(k)).norm() < FD_TOL);
    }
}

#[test]
fn jexp6_and_jlog6_match_finite_differences() {
    let mut r = rng();
    let mut twists: Vec<Vector6<f64>> = (0..SAMPLES).map(|_| random_twist(&mut r)).collect();
    twists.push(Vector6::new(0.3, -0.2, 0.1, 1e-6, -2e-6, 1e-6));
    for xi in twists {
        let x = exp6(&xi);
        let j = jexp6(&xi);
        let jl = jlog6(&x);
        for k in 0..6 {
            let e = e6(k) * EPS;
            let fd = (log6(&x.inverse_mul(&exp6(&(xi + e))))
                - log6(&x.inverse_mul(&exp6(&(xi - e)))))
                / (2.0 * EPS);
            assert!(
                (fd - j.column(k)).norm() < FD_TOL,
                "jexp6 column {k}: {fd:?} vs {:?}",
                j.column(k)
            );
            let fd = (log6(&(x * exp6(&e))) - log6(&(x * exp6(&-e)))) / (2.0 * EPS);
            assert!((fd - jl.column(k)).norm() < FD_TOL, "jlog6 column {k}");
        }
    }
}

/// Random point of a joint space (unbounded rotations; translations in [-2, 2]).
fn random_q(space: JointSpace, r: &mut ChaCha8Rng) -> Vec<f64> {
    let mut q = vec![0.0; space.nq()];
    let lo = vec![-2.0; space.nq()];
    let hi = vec![2.0; space.nq()];
    space.random(r, &lo, &hi, &mut q).expect("bounded");
    q
}

fn random_v(space: JointSpace, r: &mut ChaCha8Rng, scale: f64) -> Vec<f64> {
    (0..space.nv())
        .map(|_| r.random_range(-scale..scale))
        .collect()
}

/// Placement represented by a joint configuration (independent of the group code).
fn placement(space: JointSpace, q: &[f64]) -> Se3 {
    match space {
        JointSpace::Scalar => Se3::from_translation(Vector3::new(q[0], 0.0, 0.0)),
        JointSpace::Planar => Se3::new(
            Matrix3::new(q[2], -q[3], 0.0, q[3], q[2], 0.0, 0.0, 0.0, 1.0),
            Vector3::new(q[0], q[1], 0.0),
        ),
        JointSpace::FreeFlyer => {
            Se3::from_quaternion_xyzw([q[3], q[4], q[5], q[6]], Vector3::new(q[0], q[1], q[2]))
        }
    }
}

const SPACES: [JointSpace; 3] = [
    JointSpace::Scalar,
    JointSpace::Planar,
    JointSpace::FreeFlyer,
];

#[test]
fn joint_spaces_integrate_difference_interpolate() {
    let mut r = rng();
    for space in SPACES {
        for _ in 0..SAMPLES {
            let (q0, q1) = (random_q(space, &mut r), random_q(space, &mut r));
            let mut v = vec![0.0; space.nv()];
            space.difference(&q0, &q1, &mut v);
            let mut back = vec![0.0; space.nq()];
            space.integrate(&q0, &v, &mut back);
            assert!(
                placement(space, &back).approx_eq(&placement(space, &q1), 1e-10),
                "{space:?}"
            );
            // integrate(q, v) is q · exp(v) on the group.
            let v = random_v(space, &mut r, 1.0);
            space.integrate(&q0, &v, &mut back);
            let expected = match space {
                JointSpace::Scalar => Se3::from_translation(Vector3::new(q0[0] + v[0], 0.0, 0.0)),
                JointSpace::Planar => {
                    placement(space, &q0) * exp6(&Vector6::new(v[0], v[1], 0.0, 0.0, 0.0, v[2]))
                }
                JointSpace::FreeFlyer => {
                    placement(space, &q0) * exp6(&Vector6::from_column_slice(&v))
                }
            };
            assert!(placement(space, &back).approx_eq(&expected, 1e-12));
            // Interpolation ends and geodesic midpoint.
            let mut m = vec![0.0; space.nq()];
            space.interpolate(&q0, &q1, 0.0, &mut m);
            assert!(placement(space, &m).approx_eq(&placement(space, &q0), 1e-12));
            space.interpolate(&q0, &q1, 1.0, &mut m);
            assert!(placement(space, &m).approx_eq(&placement(space, &q1), 1e-10));
            space.interpolate(&q0, &q1, 0.5, &mut m);
            let (mut a, mut b) = (vec![0.0; space.nv()], vec![0.0; space.nv()]);
            space.difference(&q0, &m, &mut a);
            space.difference(&m, &q1, &mut b);
            for k in 0..space.nv() {
                assert!((a[k] - b[k]).abs() < 1e-9, "{space:?} midpoint");
            }
            let d = space.squared_distance(&q0, &m, None).sqrt();
            let full = space.squared_distance(&q0, &q1, None).sqrt();
            assert!((2.0 * d - full).abs() < 1e-9);
        }
    }
}

#[test]
fn joint_spaces_normalize_and_neutral() {
    let mut q = vec![0.0; 7];
    JointSpace::FreeFlyer.neutral(&mut q);
    assert_eq!(q, vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    let mut q = vec![1.0, 2.0, 3.0, 0.0, 0.0, 2.0, 2.0];
    JointSpace::FreeFlyer.normalize(&mut q);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    for (a, b) in q.iter().zip([1.0, 2.0, 3.0, 0.0, 0.0, h, h]) {
        assert!((a - b).abs() < 1e-15);
    }
    let mut p = vec![0.5, -0.5, 3.0, 4.0];
    JointSpace::Planar.normalize(&mut p);
    assert_eq!(p, vec![0.5, -0.5, 0.6, 0.8]);
    let mut z = vec![0.0; 4];
    JointSpace::Planar.normalize(&mut z);
    assert_eq!(z, vec![0.0, 0.0, 1.0, 0.0]);
}

#[test]
fn joint_space_random_respects_bounds_and_is_seeded() {
    let lo = [-0.5, 1.0, 0.0, -1.0, -1.0, -1.0, -1.0];
    let hi = [0.5, 2.0, 0.1, 1.0, 1.0, 1.0, 1.0];
    let mut r1 = rng();
    let mut r2 = rng();
    for _ in 0..SAMPLES {
        let (mut a, mut b) = ([0.0; 7], [0.0; 7]);
        JointSpace::FreeFlyer
            .random(&mut r1, &lo, &hi, &mut a)
            .unwrap();
        JointSpace::FreeFlyer
            .random(&mut r2, &lo, &hi, &mut b)
            .unwrap();
        assert_eq!(a, b);
        for k in 0..3 {
            assert!(a[k] >= lo[k] && a[k] <= hi[k]);
        }
        let n: f64 = a[3..].iter().map(|c| c * c).sum();
        assert!((n - 1.0).abs() < 1e-12);
    }
    let mut out = [0.0; 7];
    let unbounded = [f64::NEG_INFINITY, 0.0, 0.0, -1.0, -1.0, -1.0, -1.0];
    assert_eq!(
        JointSpace::FreeFlyer.random(&mut r1, &unbounded, &hi, &mut out),
        Err(0)
    );
}

/// Tangent-space difference `b ⊖ a` of two configurations.
fn diff(space: JointSpace, a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; space.nv()];
    space.difference(a, b, &mut v);
    v
}

fn integrated(space: JointSpace, q: &[f64], v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; space.nq()];
    space.integrate(q, v, &mut out);
    out
}

fn unit(space: JointSpace, k: usize, scale: f64) -> Vec<f64> {
    let mut e = vec![0.0; space.nv()];
    e[k] = scale;
    e
}

#[test]
fn joint_space_jacobians_match_finite_differences() {
    let mut r = rng();
    for space in SPACES {
        let nv = space.nv();
        for _ in 0..SAMPLES {
            let q = random_q(space, &mut r);
            let q1 = random_q(space, &mut r);
            let v = random_v(space, &mut r, 1.0);
            let p = integrated(space, &q, &v);
            let jv = space.dintegrate_dv(&q, &v);
            let jq = space.dintegrate_dq(&q, &v);
            let j0 = space.ddifference_dq0(&q, &q1);
            let j1 = space.ddifference_dq1(&q, &q1);
            for k in 0..nv {
                let plus = |x: &[f64]| {
                    x.iter()
                        .zip(unit(space, k, EPS))
                        .map(|(a, b)| a + b)
                        .collect::<Vec<_>>()
                };
                let minus = |x: &[f64]| {
                    x.iter()
                        .zip(unit(space, k, -EPS))
                        .map(|(a, b)| a + b)
                        .collect::<Vec<_>>()
                };
                // d integrate / dv
                let fp = diff(space, &p, &integrated(space, &q, &plus(&v)));
                let fm = diff(space, &p, &integrated(space, &q, &minus(&v)));
                // d integrate / dq
                let qp = integrated(space, &q, &unit(space, k, EPS));
                let qm = integrated(space, &q, &unit(space, k, -EPS));
                let gp = diff(space, &p, &integrated(space, &qp, &v));
                let gm = diff(space, &p, &integrated(space, &qm, &v));
                // d difference / dq0, dq1
                let d0p = diff(space, &qp, &q1);
                let d0m = diff(space, &qm, &q1);
                let q1p = integrated(space, &q1, &unit(space, k, EPS));
                let q1m = integrated(space, &q1, &unit(space, k, -EPS));
                let d1p = diff(space, &q, &q1p);
                let d1m = diff(space, &q, &q1m);
                for row in 0..nv {
                    let c = |a: &[f64], b: &[f64]| (a[row] - b[row]) / (2.0 * EPS);
                    assert!(
                        (c(&fp, &fm) - jv[(row, k)]).abs() < FD_TOL,
                        "{space:?} dintegrate_dv"
                    );
                    assert!(
                        (c(&gp, &gm) - jq[(row, k)]).abs() < FD_TOL,
                        "{space:?} dintegrate_dq"
                    );
                    assert!(
                        (c(&d0p, &d0m) - j0[(row, k)]).abs() < FD_TOL,
                        "{space:?} ddifference_dq0"
                    );
                    assert!(
                        (c(&d1p, &d1m) - j1[(row, k)]).abs() < FD_TOL,
                        "{space:?} ddifference_dq1"
                    );
                }
            }
        }
    }
}

/// The free-flyer difference, computed on quaternions, is `log6(M(q0)⁻¹ M(q1))` computed on
/// matrices: random pairs, small relative rotations, and rotations close to a half turn.
#[test]
fn free_flyer_difference_is_the_se3_logarithm() {
    use agimus_runtime::math::{log6, Se3};
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let space = JointSpace::FreeFlyer;
    let pose = |q: &[f64]| {
        Se3::from_quaternion_xyzw([q[3], q[4], q[5], q[6]], Vector3::new(q[0], q[1], q[2]))
    };
    for k in 0..300 {
        let mut q0 = [0.0; 7];
        space
            .random(&mut rng, &[-1.0; 3], &[1.0; 3], &mut q0)
            .unwrap();
        // Relative rotation angle: uniform, tiny, or near π.
        let angle = match k % 3 {
            0 => rng.random_range(0.0..3.1),
            1 => rng.random_range(0.0..1e-7),
            _ => std::f64::consts::PI - rng.random_range(1e-6..1e-2),
        };
        let axis = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .normalize();
        let mut v = [0.0; 6];
        for i in 0..3 {
            v[i] = rng.random_range(-1.0..1.0);
            v[3 + i] = axis[i] * angle;
        }
        let mut q1 = [0.0; 7];
        space.integrate(&q0, &v, &mut q1);
        let mut d = [0.0; 6];
        space.difference(&q0, &q1, &mut d);
        let expected = log6(&pose(&q0).inverse_mul(&pose(&q1)));
        for i in 0..6 {
            assert!(
                (d[i] - expected[i]).abs() < 1e-9 * (1.0 + expected[i].abs()),
                "pair {k}: {d:?} vs {expected:?}"
            );
        }
    }
}
