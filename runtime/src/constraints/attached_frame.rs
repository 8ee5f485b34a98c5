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

use nalgebra::{DMatrix, Vector3, Vector6};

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
    pub fn local_jacobian(&self, model: &Model, data: &Data, out: &mut DMatrix<f64>) {
        out.fill(0.0);
        let (mut joint, x_jf) = self.in_joint(model);
        let Some(j0) = joint else {
            return;
        };
        let x_wf = data.joint_placements[j0.index()] * x_jf;
        while let Some(k) = joint {
            let jk = model.joint(k);
            let x_fk = x_wf.inverse_mul(&data.joint_placements[k.index()]);
            let (column, scale) = match jk.mimic {
                Some(m) => (model.joint(m.joint).idx_v, m.multiplier),
                None => (jk.idx_v, 1.0),
            };
            let mut put = |col: usize, s: Vector6<f64>| {
                let t = x_fk.act_motion(&s);
                for i in 0..6 {
                    out[(i, col)] += scale * t[i];
                }
            };
            match jk.kind {
                JointKind::Revolute { axis } | JointKind::Continuous { axis } => {
                    put(column, motion(Vector3::zeros(), axis));
                }
                JointKind::Prismatic { axis } => put(column, motion(axis, Vector3::zeros())),
                JointKind::Planar => {
                    put(column, motion(Vector3::x(), Vector3::zeros()));
                    put(column + 1, motion(Vector3::y(), Vector3::zeros()));
                    put(column + 2, motion(Vector3::zeros(), Vector3::z()));
                }
                JointKind::FreeFlyer => {
                    for c in 0..6 {
                        let mut s = Vector6::zeros();
                        s[c] = 1.0;
                        put(column + c, s);
                    }
                }
            }
            joint = jk.parent;
        }
    }
}

fn motion(linear: Vector3<f64>, angular: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    )
}
