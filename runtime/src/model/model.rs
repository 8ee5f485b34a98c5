//! [`Model`]: the immutable kinematic tree of the whole system, and its [`Body`] entries.
//!
//! Conventions: joints are stored in topological order (a parent before its children): the
//! bodies in the order of the [`super::SystemDescription`], and within a body the URDF tree
//! depth first from the root link, the child joints of a link taken in increasing order of
//! their names (the order of Pinocchio's and HPP's URDF parser, so configuration vectors
//! match theirs). The configuration `q` (length `nq`) and velocity `v` (length `nv`)
//! concatenate the joints' coordinates in that order; see [`crate::math::JointSpace`].
//! Fixed URDF joints are merged: their child links become frames of the parent joint.
//! Names are `<body>/<name>`. Limits are in rad or m (and rad/s or m/s, N·m or N).

use std::collections::HashMap;
use std::ops::Range;

use nalgebra::DVector;

use super::{BodyId, Frame, FrameId, Geometry, Joint, JointId, Srdf};
use crate::math::{JointSpace, Se3};

/// One body of the system (a robot, an object or a piece of environment).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Body name (the prefix of its joint and frame names).
    pub name: String,
    /// The root joint (free-flyer or planar), or `None` if the body is fixed in the world.
    pub root_joint: Option<JointId>,
    /// Indices of its joints in [`Model::joints`].
    pub joints: Range<usize>,
    /// Indices of its frames in [`Model::frames`].
    pub frames: Range<usize>,
    /// Its coordinates in q.
    pub q_range: Range<usize>,
    /// Its coordinates in v.
    pub v_range: Range<usize>,
    /// The frame of its root link.
    pub root_link: FrameId,
    /// Placement of its root joint (or root link, when fixed) in the world, `X_WB`.
    pub base_pose: Se3,
    /// Total mass of its links (kg), fixed ones included.
    pub mass: f64,
    /// Its SRDF, if it had one (names local to the body, without prefix).
    pub srdf: Option<Srdf>,
}

/// A named set of joints (an SRDF group, resolved to movable joints).
#[derive(Clone, Debug, PartialEq)]
pub struct JointGroup {
    /// `<body>/<group>`.
    pub name: String,
    /// Its movable (non-fixed) joints, sorted, without duplicates; mimic joints included.
    pub joints: Vec<JointId>,
}

/// Something of the inputs the builder skipped (the model is still valid).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ModelWarning {
    /// An SRDF element names a link or joint that the URDF does not have (SRDFs are often
    /// written for a fuller model); the element was skipped.
    SrdfUnknownName {
        /// The body.
        body: String,
        /// The unknown link or joint name.
        name: String,
        /// The SRDF element, e.g. `disable_collisions`.
        element: &'static str,
        /// Line in the SRDF (1-based).
        line: u32,
    },
}

impl std::fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelWarning::SrdfUnknownName {
                body,
                name,
                element,
                line,
            } => write!(
                f,
                "SRDF of body `{body}`, line {line}: <{element}> names `{name}`, which the URDF does not have; skipped"
            ),
        }
    }
}

/// The immutable model of the whole system. Build it with [`Model::build`]; compute with a
/// [`super::Data`].
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) joints: Vec<Joint>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) bodies: Vec<Body>,
    pub(crate) collision_geometries: Vec<Geometry>,
    pub(crate) visual_geometries: Vec<Geometry>,
    pub(crate) disabled_collision_pairs: Vec<(FrameId, FrameId)>,
    pub(crate) groups: Vec<JointGroup>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    pub(crate) neutral: DVector<f64>,
    pub(crate) lower_limits: DVector<f64>,
    pub(crate) upper_limits: DVector<f64>,
    pub(crate) velocity_limits: DVector<f64>,
    pub(crate) effort_limits: DVector<f64>,
    pub(crate) frame_names: HashMap<String, FrameId>,
    pub(crate) joint_names: HashMap<String, JointId>,
    pub(crate) total_mass: f64,
    pub(crate) warnings: Vec<ModelWarning>,
}

impl Model {
    /// Dimension of the configuration vector q.
    #[inline]
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Dimension of the velocity (tangent) vector v.
    #[inline]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// The name of every coordinate of q, in order: `<joint>` for a scalar joint,
    /// `<joint>/x`, `/y`, `/z`, `/qx`, `/qy`, `/qz`, `/qw` for a free-flyer, `<joint>/x`,
    /// `/y`, `/cos`, `/sin` for a planar joint (mimic joints have no coordinate).
    pub fn coordinate_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.nq);
        for j in self.joints.iter().filter(|j| j.nq > 0) {
            let parts: &[&str] = match j.kind.space() {
                JointSpace::Scalar => &[],
                JointSpace::FreeFlyer => &["x", "y", "z", "qx", "qy", "qz", "qw"],
                JointSpace::Planar => &["x", "y", "cos", "sin"],
            };
            if parts.is_empty() {
                names.push(j.name.clone());
            }
            names.extend(parts.iter().map(|c| format!("{}/{c}", j.name)));
        }
        names
    }

    /// The joints, in topological order (index = [`JointId::index`]).
    #[inline]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// One joint.
    #[inline]
    pub fn joint(&self, id: JointId) -> &Joint {
        &self.joints[id.index()]
    }

    /// The first velocity column that drives `joint` and the factor its motion takes from
    /// it: its own column and 1, or for a mimic joint its source's column and multiplier.
    #[inline]
    pub fn velocity_column(&self, joint: &Joint) -> (usize, f64) {
        match joint.mimic {
            Some(m) => (self.joint(m.joint).idx_v, m.multiplier),
            None => (joint.idx_v, 1.0),
        }
    }

    /// The id of the joint named `name` (`<body>/<joint>`).
    pub fn joint_id(&self, name: &str) -> Option<JointId> {
        self.joint_names.get(name).copied()
    }

    /// The frames (index = [`FrameId::index`]).
    #[inline]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// One frame.
    #[inline]
    pub fn frame(&self, id: FrameId) -> &Frame {
        &self.frames[id.index()]
    }

    /// The id of the frame named `name` (`<body>/<link or extra frame>`).
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frame_names.get(name).copied()
    }

    /// All frame names, in frame order (for "did you mean" suggestions).
    pub fn frame_names(&self) -> impl Iterator<Item = &str> {
        self.frames.iter().map(|f| f.name.as_str())
    }

    /// The bodies, in the order of the system description.
    #[inline]
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// One body.
    #[inline]
    pub fn body(&self, id: BodyId) -> &Body {
        &self.bodies[id.index()]
    }

    /// The id of the body named `name`.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .map(BodyId::new)
    }

    /// Collision geometries (from URDF `<collision>`).
    #[inline]
    pub fn collision_geometries(&self) -> &[Geometry] {
        &self.collision_geometries
    }

    /// Visual geometries (from URDF `<visual>`).
    #[inline]
    pub fn visual_geometries(&self) -> &[Geometry] {
        &self.visual_geometries
    }

    /// Link pairs whose collisions the SRDFs disable (each pair sorted by frame id, the
    /// list sorted and without duplicates).
    #[inline]
    pub fn disabled_collision_pairs(&self) -> &[(FrameId, FrameId)] {
        &self.disabled_collision_pairs
    }

    /// Whether collisions between the two link frames are disabled by an SRDF.
    pub fn is_collision_disabled(&self, a: FrameId, b: FrameId) -> bool {
        let key = if a <= b { (a, b) } else { (b, a) };
        self.disabled_collision_pairs.binary_search(&key).is_ok()
    }

    /// SRDF groups of all bodies, resolved to joints.
    #[inline]
    pub fn groups(&self) -> &[JointGroup] {
        &self.groups
    }

    /// The neutral configuration (zero joints, identity roots at their base pose).
    #[inline]
    pub fn neutral(&self) -> &DVector<f64> {
        &self.neutral
    }

    /// Lower position bounds (length nq): URDF limits, `-∞` for unbounded coordinates, `-1`
    /// for quaternion and (cos, sin) coordinates.
    #[inline]
    pub fn lower_limits(&self) -> &DVector<f64> {
        &self.lower_limits
    }

    /// Upper position bounds (length nq), as [`Model::lower_limits`].
    #[inline]
    pub fn upper_limits(&self) -> &DVector<f64> {
        &self.upper_limits
    }

    /// Velocity limits (length nv; rad/s or m/s; `+∞` when unknown).
    #[inline]
    pub fn velocity_limits(&self) -> &DVector<f64> {
        &self.velocity_limits
    }

    /// Effort limits (length nv; N·m or N; `+∞` when unknown).
    #[inline]
    pub fn effort_limits(&self) -> &DVector<f64> {
        &self.effort_limits
    }

    /// Total mass of the links moved by joints (kg); links fixed in the world do not count.
    #[inline]
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// What the builder skipped.
    #[inline]
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// Returns the model with new position bounds for one joint (`lower`/`upper` of length
    /// nq of the joint), e.g. the translation bounds of an object's free-flyer for sampling.
    pub fn with_joint_bounds(
        mut self,
        joint: JointId,
        lower: &[f64],
        upper: &[f64],
    ) -> Result<Model, super::ModelError> {
        let j = &self.joints[joint.index()];
        for given in [lower.len(), upper.len()] {
            if given != j.nq {
                return Err(super::ModelError::BoundsLength {
                    joint: j.name.clone(),
                    expected: j.nq,
                    found: given,
                });
            }
        }
        for k in 0..j.nq {
            if lower[k] > upper[k] || lower[k].is_nan() || upper[k].is_nan() {
                return Err(super::ModelError::InvalidLimits {
                    joint: j.name.clone(),
                    lower: lower[k],
                    upper: upper[k],
                });
            }
        }
        let idx = j.idx_q;
        self.lower_limits.as_mut_slice()[idx..idx + lower.len()].copy_from_slice(lower);
        self.upper_limits.as_mut_slice()[idx..idx + upper.len()].copy_from_slice(upper);
        Ok(self)
    }
}
