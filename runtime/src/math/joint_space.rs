//! [`JointSpace`]: the configuration space of one joint, as a Lie group.
//!
//! Conventions (as Pinocchio, except continuous joints):
//! - [`JointSpace::Scalar`]: revolute, continuous and prismatic joints, `q ∈ ℝ` (rad or m),
//!   nq = nv = 1. A continuous joint stores its angle (nq = 1, not (cos, sin)); it is the
//!   real line, with no wrapping: `difference(q0, q1) = q1 - q0`, so that
//!   `integrate(q0, difference(q0, q1)) = q1` exactly.
//! - [`JointSpace::Planar`]: SE(2), `q = (x, y, cos θ, sin θ)`, `v = (vx, vy, ω)` in the
//!   joint (body) frame; `integrate(q, v) = q · exp(v)`.
//! - [`JointSpace::FreeFlyer`]: SE(3), `q = (x, y, z, qx, qy, qz, qw)` (quaternion x y z w),
//!   `v = (linear, angular)` in the joint (body) frame; `integrate(q, v) = q · exp6(v)`.
//!
//! Tangent-space Jacobians are right ("local") Jacobians: `d integrate(q, v) / dv` maps a
//! perturbation `δv` to the tangent perturbation `δ` at the result with
//! `integrate(q, v + δv) ≈ integrate(q, v) ⊕ (J δv)`. They are returned as the top-left
//! `nv × nv` block of a `Matrix6`.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use rand::Rng;

use super::{jexp6, jlog6, rotation_from_quaternion_xyzw, se3_exp::left_jacobian3, Se3};

/// The largest `nq` of a joint (free-flyer).
pub const MAX_JOINT_NQ: usize = 7;
/// The largest `nv` of a joint (free-flyer).
pub const MAX_JOINT_NV: usize = 6;

/// The configuration space of one joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointSpace {
    /// ℝ (revolute, continuous, prismatic): nq = nv = 1.
    Scalar,
    /// SE(2) (planar): nq = 4, nv = 3.
    Planar,
    /// SE(3) (free-flyer): nq = 7, nv = 6.
    FreeFlyer,
}

impl JointSpace {
    /// Number of configuration coordinates.
    #[inline]
    pub fn nq(self) -> usize {
        match self {
            JointSpace::Scalar => 1,
            JointSpace::Planar => 4,
            JointSpace::FreeFlyer => 7,
        }
    }

    /// Dimension of the tangent space (velocity).
    #[inline]
    pub fn nv(self) -> usize {
        match self {
            JointSpace::Scalar => 1,
            JointSpace::Planar => 3,
            JointSpace::FreeFlyer => 6,
        }
    }

    /// Writes the neutral configuration (0; identity) into `out` (length nq).
    pub fn neutral(self, out: &mut [f64]) {
        match self {
            JointSpace::Scalar => out[0] = 0.0,
            JointSpace::Planar => out[..4].copy_from_slice(&[0.0, 0.0, 1.0, 0.0]),
            JointSpace::FreeFlyer => out[..7].copy_from_slice(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
        }
    }

    /// `out = q ⊕ v` (lengths nq, nv, nq). `out` may not alias `q`.
    pub fn integrate(self, q: &[f64], v: &[f64], out: &mut [f64]) {
        match self {
            JointSpace::Scalar => out[0] = q[0] + v[0],
            JointSpace::Planar => {
                let m = se2_from_q(q) * se2_exp(v[0], v[1], v[2]);
                se2_to_q(&m, out);
            }
            JointSpace::FreeFlyer => {
                let quat = [q[3], q[4], q[5], q[6]];
                let r = rotation_from_quaternion_xyzw(quat);
                let rho = Vector3::new(v[0], v[1], v[2]);
                let omega = Vector3::new(v[3], v[4], v[5]);
                let t = Vector3::new(q[0], q[1], q[2]) + r * (left_jacobian3(&omega) * rho);
                // Quaternion product keeps the sign continuous along a path.
                let dq = quaternion_exp(&omega);
                let mut p = quaternion_mul(normalized(quat), dq);
                let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]).sqrt();
                for c in &mut p {
                    *c /= n;
                }
                out[..3].copy_from_slice(t.as_slice());
                out[3..7].copy_from_slice(&p);
            }
        }
    }

    /// `out = q1 ⊖ q0`: the tangent vector `v` with `q0 ⊕ v = q1` (lengths nq, nq, nv).
    pub fn difference(self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        match self {
            JointSpace::Scalar => out[0] = q1[0] - q0[0],
            JointSpace::Planar => {
                let d = se2_from_q(q0).inverse_mul(&se2_from_q(q1));
                let v = se2_log(&d);
                out[..3].copy_from_slice(&v);
            }
            JointSpace::FreeFlyer => {
                let v = free_flyer_log(q0, q1);
                out[..6].copy_from_slice(v.as_slice());
            }
        }
    }

    /// `out = q0 ⊕ t (q1 ⊖ q0)`: `t = 0` gives `q0`, `t = 1` gives `q1`.
    pub fn interpolate(self, q0: &[f64], q1: &[f64], t: f64, out: &mut [f64]) {
        let mut v = [0.0; MAX_JOINT_NV];
        let nv = self.nv();
        self.difference(q0, q1, &mut v[..nv]);
        for c in &mut v[..nv] {
            *c *= t;
        }
        self.integrate(q0, &v[..nv], out);
    }

    /// Squared weighted norm `Σ w_k d_k²` of `d = q1 ⊖ q0`, `weights` of length nv.
    pub fn squared_distance(self, q0: &[f64], q1: &[f64], weights: Option<&[f64]>) -> f64 {
        let mut v = [0.0; MAX_JOINT_NV];
        let nv = self.nv();
        self.difference(q0, q1, &mut v[..nv]);
        match weights {
            Some(w) => v[..nv].iter().zip(w).map(|(d, w)| w * d * d).sum(),
            None => v[..nv].iter().map(|d| d * d).sum(),
        }
    }

    /// Projects `q` back onto the group (unit quaternion, unit (cos, sin)); a zero quaternion
    /// or (cos, sin) becomes the identity.
    pub fn normalize(self, q: &mut [f64]) {
        match self {
            JointSpace::Scalar => {}
            JointSpace::Planar => {
                let n = q[2].hypot(q[3]);
                if n > 0.0 && n.is_finite() {
                    q[2] /= n;
                    q[3] /= n;
                } else {
                    q[2] = 1.0;
                    q[3] = 0.0;
                }
            }
            JointSpace::FreeFlyer => {
                let p = normalized([q[3], q[4], q[5], q[6]]);
                q[3..7].copy_from_slice(&p);
            }
        }
    }

    /// A uniform random configuration: scalar coordinates and translations uniform within
    /// `[lower, upper]` (coordinates of q), rotations uniform on SO(2)/SO(3) (their bounds are
    /// ignored).
    ///
    /// Returns `Err(k)` with the index (in this joint's q) of the first translation or
    /// scalar coordinate whose bounds are not finite or are reversed.
    pub fn random(
        self,
        rng: &mut impl Rng,
        lower: &[f64],
        upper: &[f64],
        out: &mut [f64],
    ) -> Result<(), usize> {
        let n_lin = match self {
            JointSpace::Scalar => 1,
            JointSpace::Planar => 2,
            JointSpace::FreeFlyer => 3,
        };
        for k in 0..n_lin {
            let (lo, hi) = (lower[k], upper[k]);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(k);
            }
            out[k] = if lo == hi {
                lo
            } else {
                rng.random_range(lo..=hi)
            };
        }
        match self {
            JointSpace::Scalar => {}
            JointSpace::Planar => {
                let theta: f64 = rng.random_range(-PI..PI);
                out[2] = theta.cos();
                out[3] = theta.sin();
            }
            JointSpace::FreeFlyer => {
                // Shoemake's uniform sampling of unit quaternions.
                let u1: f64 = rng.random_range(0.0..1.0);
                let u2: f64 = rng.random_range(0.0..(2.0 * PI));
                let u3: f64 = rng.random_range(0.0..(2.0 * PI));
                let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
                out[3] = a * u2.sin();
                out[4] = a * u2.cos();
                out[5] = b * u3.sin();
                out[6] = b * u3.cos();
            }
        }
        Ok(())
    }

    /// `d (q ⊕ v) / dv` in the tangent space at the result (top-left nv × nv block).
    pub fn dintegrate_dv(self, _q: &[f64], v: &[f64]) -> Matrix6<f64> {
        match self {
            JointSpace::Scalar => scalar_block(1.0),
            JointSpace::Planar => restrict_planar(&jexp6(&planar_twist(v))),
            JointSpace::FreeFlyer => jexp6(&Vector6::from_column_slice(&v[..6])),
        }
    }

    /// `d (q ⊕ v) / dq`: maps a tangent perturbation of `q` to the tangent perturbation at
    /// the result (top-left nv × nv block): `Ad(exp(v))⁻¹`.
    pub fn dintegrate_dq(self, _q: &[f64], v: &[f64]) -> Matrix6<f64> {
        match self {
            JointSpace::Scalar => scalar_block(1.0),
            JointSpace::Planar => {
                let xi = planar_twist(v);
                restrict_planar(&super::exp6(&xi).inverse().action_matrix())
            }
            JointSpace::FreeFlyer => {
                let xi = Vector6::from_column_slice(&v[..6]);
                super::exp6(&xi).inverse().action_matrix()
            }
        }
    }

    /// `d (q1 ⊖ q0) / dq1` with respect to a tangent perturbation of `q1` (top-left block).
    pub fn ddifference_dq1(self, q0: &[f64], q1: &[f64]) -> Matrix6<f64> {
        match self {
            JointSpace::Scalar => scalar_block(1.0),
            JointSpace::Planar => restrict_planar(&jlog6(&planar_relative(q0, q1))),
            JointSpace::FreeFlyer => jlog6(&se3_from_q(q0).inverse_mul(&se3_from_q(q1))),
        }
    }

    /// `d (q1 ⊖ q0) / dq0` with respect to a tangent perturbation of `q0` (top-left block).
    pub fn ddifference_dq0(self, q0: &[f64], q1: &[f64]) -> Matrix6<f64> {
        let d = match self {
            JointSpace::Scalar => return scalar_block(-1.0),
            JointSpace::Planar => planar_relative(q0, q1),
            JointSpace::FreeFlyer => se3_from_q(q0).inverse_mul(&se3_from_q(q1)),
        };
        let full = -(jlog6(&d) * d.inverse().action_matrix());
        match self {
            JointSpace::Planar => restrict_planar(&full),
            _ => full,
        }
    }
}

fn scalar_block(value: f64) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m[(0, 0)] = value;
    m
}

/// Indices of (vx, vy, ω) of SE(2) inside a (linear, angular) SE(3) twist.
const PLANAR_IN_SE3: [usize; 3] = [0, 1, 5];

fn planar_twist(v: &[f64]) -> Vector6<f64> {
    Vector6::new(v[0], v[1], 0.0, 0.0, 0.0, v[2])
}

fn planar_relative(q0: &[f64], q1: &[f64]) -> Se3 {
    se2_from_q(q0).inverse_mul(&se2_from_q(q1))
}

fn restrict_planar(m: &Matrix6<f64>) -> Matrix6<f64> {
    let mut out = Matrix6::zeros();
    for (i, &a) in PLANAR_IN_SE3.iter().enumerate() {
        for (j, &b) in PLANAR_IN_SE3.iter().enumerate() {
            out[(i, j)] = m[(a, b)];
        }
    }
    out
}

/// A planar configuration `(x, y, cos θ, sin θ)` as an SE(3) element (rotation about z; an
/// unnormalised `(cos θ, sin θ)` is normalised, a zero one read as θ = 0).
pub fn se2_from_q(q: &[f64]) -> Se3 {
    let n = q[2].hypot(q[3]);
    let (c, s) = if n > 0.0 {
        (q[2] / n, q[3] / n)
    } else {
        (1.0, 0.0)
    };
    Se3 {
        rotation: Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(q[0], q[1], 0.0),
    }
}

fn se2_to_q(m: &Se3, out: &mut [f64]) {
    let (c, s) = (m.rotation[(0, 0)], m.rotation[(1, 0)]);
    let n = c.hypot(s);
    out[0] = m.translation.x;
    out[1] = m.translation.y;
    out[2] = c / n;
    out[3] = s / n;
}

/// `(sin θ / θ, (1 - cos θ) / θ)`, with their series near 0.
fn se2_coefficients(theta: f64) -> (f64, f64) {
    if theta.abs() < 1e-4 {
        let t2 = theta * theta;
        (1.0 - t2 / 6.0, theta * (0.5 - t2 / 24.0))
    } else {
        let (s, c) = theta.sin_cos();
        (s / theta, (1.0 - c) / theta)
    }
}

fn se2_exp(vx: f64, vy: f64, omega: f64) -> Se3 {
    let (a, b) = se2_coefficients(omega);
    let (s, c) = omega.sin_cos();
    Se3 {
        rotation: Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(a * vx - b * vy, b * vx + a * vy, 0.0),
    }
}

fn se2_log(m: &Se3) -> [f64; 3] {
    let theta = m.rotation[(1, 0)].atan2(m.rotation[(0, 0)]);
    let (a, b) = se2_coefficients(theta);
    let d = a * a + b * b;
    let (x, y) = (m.translation.x, m.translation.y);
    [(a * x + b * y) / d, (-b * x + a * y) / d, theta]
}

fn se3_from_q(q: &[f64]) -> Se3 {
    Se3::from_quaternion_xyzw([q[3], q[4], q[5], q[6]], Vector3::new(q[0], q[1], q[2]))
}

fn normalized(q: [f64; 4]) -> [f64; 4] {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n > 0.0 && n.is_finite() {
        [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
    } else {
        [0.0, 0.0, 0.0, 1.0]
    }
}

/// `log6(M(q0)⁻¹ M(q1))` for free-flyer configurations, computed on the quaternions (no
/// rotation matrix, no matrix-to-quaternion conversion): the relative rotation
/// `r = q0* ⊗ q1` (sign chosen with `w ≥ 0`, so the angle is in `[0, π]`) gives
/// `ω = 2 atan2(|r_xyz|, r_w) r_xyz / |r_xyz|`, and the translation in frame 0,
/// `p = R0ᵀ (p1 - p0)`, gives `ρ = V(ω)⁻¹ p`.
fn free_flyer_log(q0: &[f64], q1: &[f64]) -> Vector6<f64> {
    let a = normalized([q0[3], q0[4], q0[5], q0[6]]);
    let b = normalized([q1[3], q1[4], q1[5], q1[6]]);
    let conj = [-a[0], -a[1], -a[2], a[3]];
    let mut r = quaternion_mul(conj, b);
    if r[3] < 0.0 {
        r = [-r[0], -r[1], -r[2], -r[3]];
    }
    let xyz = Vector3::new(r[0], r[1], r[2]);
    let s = xyz.norm();
    let theta = 2.0 * s.atan2(r[3]);
    // θ / s → 2 / w as s → 0 (w → 1).
    let k = if s > 1e-12 { theta / s } else { 2.0 / r[3] };
    let omega = xyz * k;
    let dp = Vector3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]);
    // R0ᵀ dp: rotate by the conjugate, v' = v + 2 u × (u × v + w v) with u = -a_xyz.
    let u = Vector3::new(conj[0], conj[1], conj[2]);
    let p = dp + 2.0 * u.cross(&(u.cross(&dp) + dp * conj[3]));
    let wp = omega.cross(&p);
    let rho = p - wp * 0.5 + omega.cross(&wp) * super::so3_jacobian::inverse_coefficient(theta);
    Vector6::new(rho.x, rho.y, rho.z, omega.x, omega.y, omega.z)
}

/// The unit quaternion (x, y, z, w) of `exp3(ω)`.
fn quaternion_exp(omega: &Vector3<f64>) -> [f64; 4] {
    let theta = omega.norm();
    let (s, c) = (0.5 * theta).sin_cos();
    let k = if theta < 1e-8 {
        0.5 - theta * theta / 48.0
    } else {
        s / theta
    };
    [omega.x * k, omega.y * k, omega.z * k, c]
}

/// Hamilton product of quaternions stored (x, y, z, w).
fn quaternion_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}
