//! [`WorldPoses`]: the world poses of one or more frames, each held at a target pose (the
//! right-hand side): the feet of a balancing robot.
//!
//! Value: for every frame F, its pose `X_WF` stored `(x, y, z, qx, qy, qz, qw)`; 7 numbers per
//! frame. Right-hand side: the target poses `X_WF*`, stored the same way (usually the value at
//! a configuration). Error, 6 rows per frame ordered (x, y, z, rx, ry, rz):
//! `log6(X_WF*⁻¹ X_WF)`. Jacobian: `jlog6(X_WF*⁻¹ X_WF) · J_F` with `J_F` the frame's local
//! Jacobian (`X_WF(q ⊕ v) ≈ X_WF exp6(J_F v)`).

use nalgebra::{DMatrixViewMut, Vector3, Vector6};

use super::{
    zero_column, zero_columns, AttachedFrame, DifferentiableFunction, Requirements, Workspace,
};
use crate::math::{jlog6, log6, Se3};
use crate::model::{Data, JointId, Model};

/// World poses of frames held at targets; see the module doc.
#[derive(Clone, Debug)]
pub struct WorldPoses {
    name: String,
    nv: usize,
    frames: Vec<AttachedFrame>,
}

impl WorldPoses {
    /// The world poses of `frames`.
    pub fn new(name: &str, model: &Model, frames: Vec<AttachedFrame>) -> WorldPoses {
        WorldPoses {
            name: name.to_owned(),
            nv: model.nv(),
            frames,
        }
    }

    /// The frames.
    pub fn frames(&self) -> &[AttachedFrame] {
        &self.frames
    }
}

fn pose_from_slice(s: &[f64]) -> Se3 {
    Se3::from_quaternion_xyzw([s[3], s[4], s[5], s[6]], Vector3::new(s[0], s[1], s[2]))
}

impl DifferentiableFunction for WorldPoses {
    fn name(&self) -> &str {
        &self.name
    }

    fn value_size(&self) -> usize {
        7 * self.frames.len()
    }

    fn error_size(&self) -> usize {
        6 * self.frames.len()
    }

    fn nv(&self) -> usize {
        self.nv
    }

    fn depends_on(&self, model: &Model, joint: JointId) -> bool {
        self.frames.iter().any(|f| f.moves_with(model, joint))
    }

    fn requirements(&self) -> Requirements {
        Requirements {
            kinematics: true,
            center_of_mass: false,
        }
    }

    fn default_rhs(&self, rhs: &mut [f64]) {
        for pose in rhs.chunks_mut(7) {
            pose.copy_from_slice(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        }
    }

    fn value(&self, model: &Model, data: &Data, _q: &[f64], value: &mut [f64]) {
        for (k, frame) in self.frames.iter().enumerate() {
            let x = frame.pose(model, data);
            let quat = x.quaternion_xyzw();
            let out = &mut value[7 * k..7 * k + 7];
            out[..3].copy_from_slice(x.translation.as_slice());
            out[3..].copy_from_slice(&quat);
        }
    }

    fn error(&self, model: &Model, data: &Data, _q: &[f64], rhs: &[f64], error: &mut [f64]) {
        for (k, frame) in self.frames.iter().enumerate() {
            let target = pose_from_slice(&rhs[7 * k..7 * k + 7]);
            let d = target.inverse_mul(&frame.pose(model, data));
            let xi: Vector6<f64> = log6(&d);
            error[6 * k..6 * k + 6].copy_from_slice(xi.as_slice());
        }
    }

    fn jacobian(
        &self,
        model: &Model,
        data: &Data,
        _q: &[f64],
        rhs: &[f64],
        workspace: &mut Workspace,
        mut jacobian: DMatrixViewMut<'_, f64>,
    ) {
        // Most coordinates move none of the frames: their columns stay zero.
        zero_columns(&mut jacobian);
        for (f, frame) in self.frames.iter().enumerate() {
            let target = pose_from_slice(&rhs[7 * f..7 * f + 7]);
            let d = target.inverse_mul(&frame.pose(model, data));
            let jlog = jlog6(&d);
            frame.local_jacobian(model, data, &mut workspace.jacobian_a);
            for k in 0..self.nv {
                if zero_column(&workspace.jacobian_a, k) {
                    continue;
                }
                let local = &workspace.jacobian_a.as_slice()[6 * k..6 * k + 6];
                let mut column = jacobian.column_mut(k);
                let out = &mut column.as_mut_slice()[6 * f..6 * f + 6];
                for (i, o) in out.iter_mut().enumerate() {
                    let mut s = 0.0;
                    for (l, x) in local.iter().enumerate() {
                        s += jlog[(i, l)] * x;
                    }
                    *o = s;
                }
            }
        }
    }
}
