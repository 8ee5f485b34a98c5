//! [`AttachedFrame`]: a model frame with a constant offset (a gripper frame, a handle moved
//! back by its clearance, a contact frame), its world pose and its local Jacobian.
//!
//! Conventions: the attached frame F' is `X_WF' = X_WF · offset`; it moves with the joint J
//! of the model frame F (`X_WF' = X_WJ · X_JF'`), or is fixed in the world. Its local
//! Jacobian `J_F'` (6 × nv, rows (linear, angular) in F' coordinates) satisfies
//! `X_WF'(q ⊕ v) ≈ X_WF'(q) · exp6(J_F' v)`: column k is the body twist of F' due to velocity
//! coordinate k, `Ad(X_F'K) S_K` for the joint K of that coordinate with motion subspace
//! `S_K` in K coordinates (revolute `(0, axis)`, prismatic `(axis, 0)`, planar
//! `(e_x, 0), (e_y, 0), (0, e_z)`, free-flyer the identity, as the model's `integrate` acts
//! on the right). A mimic joint adds `multiplier · Ad(X_F'K) S_K` to its source's column.
//! Reads `data.joint_placements` only: [`crate::model::forward_kinematics`] must be up to
//! date.

use nalgebra::{DMatrix, Vector3};

use crate::math::Se3;
use crate::model::{Data, FrameId, JointId, JointKind, Model};

/// A model frame (or the world) with a constant offset; see the module doc.
#[derive(Clone, Debug, PartialEq)]
pub struct AttachedFrame {
    frame: Option<FrameId>,
    offset: Se3,
}

impl AttachedFrame {
    /// The frame `frame` moved by `offset` (`X_FF'`); `None` is the world frame.
    pub fn new(frame: Option<FrameId>, offset: Se3) -> AttachedFrame {
        AttachedFrame { frame, offset }
    }

    /// The model frame (`None` = world).
    pub fn frame(&self) -> Option<FrameId> {
        self.frame
    }

    /// The offset `X_FF'`.
    pub fn offset(&self) -> &Se3 {
        &self.offset
    }

    /// Whether the frame moves when the coordinates of `joint` change: `joint` is the frame's
    /// joint or one of its ancestors, or the source of a mimic joint among them.
    pub fn moves_with(&self, model: &Model, joint: JointId) -> bool {
        let mut k = self.frame.and_then(|f| model.frame(f).parent_joint);
        while let Some(id) = k {
            let j = model.joint(id);
            if id == joint || j.mimic.is_some_and(|m| m.joint == joint) {
                return true;
            }
            k = j.parent;
        }
        false
    }

    /// The joint the frame moves with, and `X_JF'`; `None` when fixed in the world (then
    /// `X_WF'` is returned).
    fn in_joint(&self, model: &Model) -> (Option<JointId>, Se3) {
        match self.frame {
            None => (None, self.offset),
            Some(f) => {
                let frame = model.frame(f);
                (frame.parent_joint, frame.placement * self.offset)
            }
        }
    }

    /// `X_WF'` at the configuration of `data`'s forward kinematics.
    pub fn pose(&self, model: &Model, data: &Data) -> Se3 {
        match self.in_joint(model) {
            (None, x) => x,
            (Some(j), x_jf) => data.joint_placements[j.index()] * x_jf,
        }
    }

    /// Writes the local Jacobian `J_F'` (6 × nv) into `out` (every entry written).
    ///
    /// Each column is formed in world-aligned coordinates (a joint axis `w` through the
    /// joint's origin `p_K` moves F' by `(w × (p_F' - p_K), w)`) and rotated into F' once.
    pub fn local_jacobian(&self, model: &Model, data: &Data, out: &mut DMatrix<f64>) {
        // A slice fill (nalgebra's `fill` walks an iterator).
        out.as_mut_slice().fill(0.0);
        let (mut joint, x_jf) = self.in_joint(model);
        let Some(j0) = joint else {
            return;
        };
        let x_wf = data.joint_placements[j0.index()] * x_jf;
        let r_fw = x_wf.rotation.transpose();
        let p_f = x_wf.translation;
        while let Some(k) = joint {
            let jk = model.joint(k);
            let x_wk = &data.joint_placements[k.index()];
            let arm = p_f - x_wk.translation;
            let (column, scale) = model.velocity_column(jk);
            let mut put = |col: usize, linear: Vector3<f64>, angular: Vector3<f64>| {
                let (l, a) = (r_fw * linear, r_fw * angular);
                let column = &mut out.as_mut_slice()[6 * col..6 * col + 6];
                for i in 0..3 {
                    column[i] += scale * l[i];
                    column[i + 3] += scale * a[i];
                }
            };
            let rotation = |w: Vector3<f64>| (w.cross(&arm), w);
            match jk.kind {
                JointKind::Revolute { axis } | JointKind::Continuous { axis } => {
                    let (l, a) = rotation(x_wk.rotation * axis);
                    put(column, l, a);
                }
                JointKind::Prismatic { axis } => {
                    put(column, x_wk.rotation * axis, Vector3::zeros());
                }
                JointKind::Planar => {
                    for c in 0..2 {
                        put(
                            column + c,
                            x_wk.rotation.column(c).into_owned(),
                            Vector3::zeros(),
                        );
                    }
                    let (l, a) = rotation(x_wk.rotation.column(2).into_owned());
                    put(column + 2, l, a);
                }
                JointKind::FreeFlyer => {
                    for c in 0..3 {
                        let e = x_wk.rotation.column(c).into_owned();
                        put(column + c, e, Vector3::zeros());
                        let (l, a) = rotation(e);
                        put(column + 3 + c, l, a);
                    }
                }
            }
            joint = jk.parent;
        }
    }
}

/// Whether column `k` of a local Jacobian (6 × nv) is zero: coordinate `k` does not move
/// the frame.
#[inline]
pub(crate) fn zero_column(jacobian: &DMatrix<f64>, k: usize) -> bool {
    jacobian.as_slice()[6 * k..6 * k + 6]
        .iter()
        .all(|&x| x == 0.0)
}
