//! [`Joint`] and [`JointKind`]: one joint of the kinematic tree.
//!
//! Conventions: a joint's frame J is placed in its parent joint's frame P (or in the world
//! for a root joint) by `placement = X_PJ`, and the joint motion is applied after it:
//! `X_WJ = X_WP · X_PJ · X_J(q)`. Axes are unit vectors in J. Angles in rad, lengths in m.
//! Configuration spaces: see [`crate::math::JointSpace`] (continuous joints store an angle,
//! nq = 1). A mimic joint has nq = nv = 0: its value is `multiplier · q_mimicked + offset`.

use nalgebra::{Matrix3, Vector3};

use super::{BodyId, FrameId, Inertia};
use crate::math::{rotation_from_quaternion_xyzw, se2_from_q, JointSpace, Se3};

/// The kind of motion of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum JointKind {
    /// Rotation about `axis`, bounded by position limits.
    Revolute {
        /// Unit axis in the joint frame.
        axis: Vector3<f64>,
    },
    /// Rotation about `axis`, unbounded (q is the angle, nq = 1).
    Continuous {
        /// Unit axis in the joint frame.
        axis: Vector3<f64>,
    },
    /// Translation along `axis`.
    Prismatic {
        /// Unit axis in the joint frame.
        axis: Vector3<f64>,
    },
    /// Planar motion in the joint's xy plane: q = (x, y, cos θ, sin θ), v = (vx, vy, ω).
    Planar,
    /// Free motion: q = (x, y, z, qx, qy, qz, qw), v = (linear, angular) in the joint frame.
    FreeFlyer,
}

impl JointKind {
    /// The configuration space of this kind.
    #[inline]
    pub fn space(&self) -> JointSpace {
        match self {
            JointKind::Revolute { .. }
            | JointKind::Continuous { .. }
            | JointKind::Prismatic { .. } => JointSpace::Scalar,
            JointKind::Planar => JointSpace::Planar,
            JointKind::FreeFlyer => JointSpace::FreeFlyer,
        }
    }

    /// Whether the joint has a single coordinate (revolute, continuous or prismatic).
    #[inline]
    pub fn is_scalar(&self) -> bool {
        self.space() == JointSpace::Scalar
    }

    /// The joint motion `X_J(q)` for the joint's own coordinates `q` (length nq of the kind).
    #[inline]
    pub fn transform(&self, q: &[f64]) -> Se3 {
        match self {
            JointKind::Revolute { axis } | JointKind::Continuous { axis } => Se3 {
                rotation: axis_rotation(axis, q[0]),
                translation: Vector3::zeros(),
            },
            JointKind::Prismatic { axis } => Se3::from_translation(axis * q[0]),
            JointKind::Planar => se2_from_q(q),
            JointKind::FreeFlyer => Se3 {
                rotation: rotation_from_quaternion_xyzw([q[3], q[4], q[5], q[6]]),
                translation: Vector3::new(q[0], q[1], q[2]),
            },
        }
    }
}

/// `X_PJ · X_J(q)` for a joint placed at `placement`, without forming `X_J(q)` when the
/// joint is a single rotation or translation (the hot path of forward kinematics).
#[inline]
pub(crate) fn placed_motion(kind: &JointKind, placement: &Se3, q: &[f64]) -> Se3 {
    match kind {
        JointKind::Revolute { axis } | JointKind::Continuous { axis } => Se3 {
            rotation: rotated_about(&placement.rotation, axis, q[0]),
            translation: placement.translation,
        },
        JointKind::Prismatic { axis } => Se3 {
            rotation: placement.rotation,
            translation: placement.translation + placement.rotation * (axis * q[0]),
        },
        _ => placement * kind.transform(q),
    }
}

/// `r · R(axis, theta)`, with a cheaper path for the coordinate axes (±x, ±y, ±z).
#[inline]
fn rotated_about(r: &Matrix3<f64>, axis: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    let aligned = |k: usize| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        axis[i] == 0.0 && axis[j] == 0.0 && axis[k].abs() == 1.0
    };
    for k in 0..3 {
        if aligned(k) {
            let (s, c) = (theta * axis[k]).sin_cos();
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            // Rotation about e_k: e_i -> c e_i + s e_j, e_j -> -s e_i + c e_j.
            let (ci, cj) = (r.column(i).into_owned(), r.column(j).into_owned());
            let mut out = *r;
            out.set_column(i, &(ci * c + cj * s));
            out.set_column(j, &(cj * c - ci * s));
            return out;
        }
    }
    r * axis_rotation(axis, theta)
}

/// Rotation of angle `theta` (rad) about the unit `axis` (Rodrigues).
#[inline]
fn axis_rotation(axis: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Matrix3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

/// A mimic relation: this joint's value is `multiplier · q[joint] + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mimic {
    /// The mimicked joint (a revolute, continuous or prismatic joint that is not a mimic).
    pub joint: JointId,
    /// Multiplier (unitless, or m/rad across kinds).
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

use super::JointId;

/// One joint of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// System name `<body>/<urdf joint name>` (`<body>/root_joint` for a root joint).
    pub name: String,
    /// Kind and axis.
    pub kind: JointKind,
    /// Parent joint; `None` for a joint attached to the world.
    pub parent: Option<JointId>,
    /// The body (robot, object, environment) it belongs to.
    pub body: BodyId,
    /// Placement of the joint frame in the parent joint frame (or world), `X_PJ`.
    pub placement: Se3,
    /// First index of its coordinates in q.
    pub idx_q: usize,
    /// Number of its coordinates in q (0 for a mimic joint).
    pub nq: usize,
    /// First index of its velocity in v.
    pub idx_v: usize,
    /// Dimension of its velocity in v (0 for a mimic joint).
    pub nv: usize,
    /// The mimic relation, if this joint mimics another.
    pub mimic: Option<Mimic>,
    /// Mass properties of everything rigidly moved by this joint and no other (its child link
    /// and the links fixed to it), in the joint frame.
    pub inertia: Inertia,
    /// The frame of the joint's child link.
    pub child_link: FrameId,
}

impl Joint {
    /// Whether the joint's kind has a single coordinate (revolute, continuous, prismatic);
    /// true for mimic joints of those kinds too (check `mimic` / `nq` to tell them apart).
    #[inline]
    pub fn is_scalar(&self) -> bool {
        self.kind.is_scalar()
    }

    /// Whether the joint mimics another (and so has no coordinates of its own).
    #[inline]
    pub fn is_mimic(&self) -> bool {
        self.mimic.is_some()
    }
}
