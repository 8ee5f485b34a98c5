//! [`Attachment`]: an object held rigidly by a gripper, for the controller's Jacobians.
//!
//! A held object is not actuated: its free-flyer coordinates are fixed in the stack (zero
//! velocity) and its pose is a function of the robot's, `X_WO = X_WG(q) · X_GO`. A task whose
//! value depends on the object's pose therefore depends on the robot joints through the
//! gripper: with local (body) Jacobians and the free-flyer velocity being the body twist of
//! the object's root joint frame, `V_O = Ad(X_GO⁻¹) V_G = Ad(X_GO⁻¹) J_G q̇`, so a task
//! Jacobian `J` becomes `J + J[:, O] Ad(X_GO⁻¹) J_G` on the robot columns (the chain rule of
//! HPP's explicit grasp constraints). A grasp task of the holding gripper on its own object
//! then has a zero Jacobian: the controller cannot change, only observe, that relative pose.
//!
//! Conventions: `X_GO` is the object's root joint frame in the gripper frame; twists are
//! (linear, angular) in local axes; the caller keeps the object's coordinates in `q` at
//! `X_WG(q) · X_GO` (the controller reads, not writes, the configuration).

use nalgebra::{DMatrix, Matrix6};

use crate::math::Se3;
use crate::model::{frame_jacobian, Data, FrameId, Model, ReferenceFrame};

/// An object held rigidly by a gripper frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment {
    /// First velocity coordinate of the object's free-flyer (6 coordinates).
    pub object_v: usize,
    /// The frame carrying it (a gripper).
    pub carrier: FrameId,
    /// Pose of the object's root joint frame in the carrier frame, `X_GO`.
    pub x_go: Se3,
}

/// The attachments of a controller and, per attachment, `M = Ad(X_GO⁻¹) J_G` (6 × nv) at the
/// current configuration. Preallocated; growing past the capacity given at set-up allocates.
#[derive(Clone, Debug)]
pub(crate) struct Attachments {
    list: Vec<Attachment>,
    maps: Vec<DMatrix<f64>>,
    jac: DMatrix<f64>,
}

impl Attachments {
    pub(crate) fn new(nv: usize, capacity: usize) -> Self {
        Attachments {
            list: Vec::with_capacity(capacity),
            maps: (0..capacity).map(|_| DMatrix::zeros(6, nv)).collect(),
            jac: DMatrix::zeros(6, nv),
        }
    }

    pub(crate) fn set(&mut self, attachments: &[Attachment]) {
        self.list.clear();
        self.list.extend_from_slice(attachments);
        let nv = self.jac.ncols();
        while self.maps.len() < self.list.len() {
            self.maps.push(DMatrix::zeros(6, nv));
        }
    }

    pub(crate) fn list(&self) -> &[Attachment] {
        &self.list
    }

    /// Computes every `M` at the kinematics in `data` (forward kinematics already run).
    pub(crate) fn update(&mut self, model: &Model, data: &mut Data) {
        for (a, m) in self.list.iter().zip(&mut self.maps) {
            frame_jacobian(model, data, a.carrier, ReferenceFrame::Local, &mut self.jac);
            let ad: Matrix6<f64> = a.x_go.inverse().action_matrix();
            for c in 0..self.jac.ncols() {
                let col = self.jac.column(c);
                if col.iter().all(|&x| x == 0.0) {
                    m.column_mut(c).fill(0.0);
                } else {
                    m.set_column(c, &(ad * col));
                }
            }
        }
    }

    /// Folds the object columns of `jacobian` (m × nv, column-major slice) into the robot
    /// columns through every attachment, then zeroes them.
    pub(crate) fn fold(&self, jacobian: &mut [f64], m: usize) {
        if m == 0 {
            return;
        }
        for (a, map) in self.list.iter().zip(&self.maps) {
            let o = a.object_v;
            let object_cols = &jacobian[o * m..(o + 6) * m];
            if object_cols.iter().all(|&x| x == 0.0) {
                continue;
            }
            let nv = map.ncols();
            for c in 0..nv {
                if (o..o + 6).contains(&c) {
                    continue;
                }
                let mc = map.column(c);
                if mc.iter().all(|&x| x == 0.0) {
                    continue;
                }
                for k in 0..6 {
                    let w = mc[k];
                    if w == 0.0 {
                        continue;
                    }
                    for r in 0..m {
                        jacobian[c * m + r] += jacobian[(o + k) * m + r] * w;
                    }
                }
            }
            jacobian[o * m..(o + 6) * m].fill(0.0);
        }
    }
}
