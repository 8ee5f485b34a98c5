//! [`RelativeTransformation`]: the masked logarithm of the pose of one frame in another
//! (grasp, pregrasp, grasp complement).
//!
//! Value: `f(q) = S · log6(X_12(q))`, `X_12 = X_W1⁻¹ X_W2`, where frames 1 and 2 are model
//! frames with a constant offset each ([`AttachedFrame`]), `log6` is the SE(3) logarithm
//! ordered (linear, angular) = (x, y, z, rx, ry, rz), and `S` selects the rows of the mask.
//! This is the convention of the artifact ([`crate::artifact::ConstraintKind::Grasp`]); it
//! differs from HPP's `RelativeTransformationR3xSO3` (translation, log3) away from the zero
//! set, not on it for masks that free whole axes.
//!
//! The value is a vector: `error = f(q) - rhs`. A grasp has `rhs = 0`; a complement gets its
//! right-hand side from a configuration.
//!
//! Jacobian: with `J_1`, `J_2` the frames' Jacobians in their own (local) frames,
//! `X_12(q ⊕ v) ≈ X_12 exp6((J_2 - Ad(X_12⁻¹) J_1) v)`, so
//! `∂f/∂v = S · jlog6(X_12) · (J_2 - Ad(X_12⁻¹) J_1)`.
//!
//! Pregrasp: frame 1 is the gripper G, frame 2 the handle moved back along its x axis by the
//! clearance `c`, `X_HH' = translation(-c, 0, 0)`: the gripper sits `c` behind the handle.

use nalgebra::{DMatrixViewMut, Matrix6, Vector6};

use super::{
    zero_column, zero_columns, AttachedFrame, DifferentiableFunction, ExplicitForm, Requirements,
    Workspace,
};
use crate::math::{jlog6, log6, Se3};
use crate::model::{Data, JointId, JointKind, Model};

/// The masked relative transformation of two frames; see the module doc.
#[derive(Clone, Debug)]
pub struct RelativeTransformation {
    name: String,
    nv: usize,
    frame1: AttachedFrame,
    frame2: AttachedFrame,
    rows: [usize; 6],
    nrows: usize,
}

impl RelativeTransformation {
    /// The rows of `log6(X_W1⁻¹ X_W2)` selected by `mask` (x, y, z, rx, ry, rz).
    pub fn new(
        name: &str,
        model: &Model,
        frame1: AttachedFrame,
        frame2: AttachedFrame,
        mask: [bool; 6],
    ) -> RelativeTransformation {
        let mut rows = [0; 6];
        let mut nrows = 0;
        for (k, &m) in mask.iter().enumerate() {
            if m {
                rows[nrows] = k;
                nrows += 1;
            }
        }
        RelativeTransformation {
            name: name.to_owned(),
            nv: model.nv(),
            frame1,
            frame2,
            rows,
            nrows,
        }
    }

    /// Frame 1 (the reference: the gripper of a grasp).
    pub fn frame1(&self) -> &AttachedFrame {
        &self.frame1
    }

    /// Frame 2 (the handle of a grasp).
    pub fn frame2(&self) -> &AttachedFrame {
        &self.frame2
    }

    /// The selected rows of (x, y, z, rx, ry, rz).
    pub fn rows(&self) -> &[usize] {
        &self.rows[..self.nrows]
    }

    fn relative(&self, model: &Model, data: &Data) -> Se3 {
        let x_w1 = self.frame1.pose(model, data);
        let x_w2 = self.frame2.pose(model, data);
        x_w1.inverse_mul(&x_w2)
    }
}

impl DifferentiableFunction for RelativeTransformation {
    fn name(&self) -> &str {
        &self.name
    }

    fn value_size(&self) -> usize {
        self.nrows
    }

    fn error_size(&self) -> usize {
        self.nrows
    }

    fn nv(&self) -> usize {
        self.nv
    }

    fn depends_on(&self, model: &Model, joint: JointId) -> bool {
        self.frame1.moves_with(model, joint) || self.frame2.moves_with(model, joint)
    }

    fn requirements(&self) -> Requirements {
        Requirements {
            kinematics: true,
            center_of_mass: false,
        }
    }

    fn value(&self, model: &Model, data: &Data, _q: &[f64], value: &mut [f64]) {
        let xi = log6(&self.relative(model, data));
        for (out, &row) in value.iter_mut().zip(self.rows()) {
            *out = xi[row];
        }
    }

    fn jacobian(
        &self,
        model: &Model,
        data: &Data,
        _q: &[f64],
        _rhs: &[f64],
        workspace: &mut Workspace,
        mut jacobian: DMatrixViewMut<'_, f64>,
    ) {
        let x_12 = self.relative(model, data);
        let jlog: Matrix6<f64> = jlog6(&x_12);
        self.frame1
            .local_jacobian(model, data, &mut workspace.jacobian_a);
        self.frame2
            .local_jacobian(model, data, &mut workspace.jacobian_b);
        // Coordinates that move neither frame leave their columns zero.
        zero_columns(&mut jacobian);
        for k in 0..self.nv {
            if zero_column(&workspace.jacobian_a, k) && zero_column(&workspace.jacobian_b, k) {
                continue;
            }
            let j1 = Vector6::from_iterator(workspace.jacobian_a.column(k).iter().copied());
            let j2 = Vector6::from_iterator(workspace.jacobian_b.column(k).iter().copied());
            let twist = j2 - x_12.inverse_act_motion(&j1);
            for (i, &row) in self.rows().iter().enumerate() {
                jacobian[(i, k)] = jlog.row(row).dot(&twist.transpose());
            }
        }
    }

    /// Explicit when every row is selected and frame 2 moves with a world-attached
    /// free-flyer only (an object's root) that frame 1 does not depend on.
    fn explicit_form(&self, model: &Model) -> Option<ExplicitForm> {
        if self.nrows != 6 {
            return None;
        }
        let joint = model.frame(self.frame2.frame()?).parent_joint?;
        let j = model.joint(joint);
        if j.kind != JointKind::FreeFlyer || j.parent.is_some() {
            return None;
        }
        // Frame 1 must not move with the joint (it would follow itself).
        if self.frame1.moves_with(model, joint) {
            return None;
        }
        Some(ExplicitForm::Attached {
            frame1: self.frame1.clone(),
            frame2: self.frame2.clone(),
            joint,
        })
    }
}
