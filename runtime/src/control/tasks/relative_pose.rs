//! [`RelativePoseTask`]: the pose of a frame A relative to a frame B (or to the world), with a
//! mask of the six coordinates — frame pose, foot placement, grasp held, two-hand grasp.
//!
//! Error: `e = log6(X_ref⁻¹ X_BA)` (twist in A's axes at the reference, linear then angular;
//! m and rad), rows selected by the mask. With local Jacobians (`ReferenceFrame::Local`),
//! the velocity of A relative to B in A's axes is `ν = J_A − Ad(X_AB) J_B`, hence
//! `∂e/∂q = jlog6(E) (J_A − Ad(X_AB) J_B)` with `E = X_ref⁻¹ X_BA`. A reference moving as
//! `X_ref exp(ν_ref t)` (ν_ref in the reference's own axes) adds the feed-forward
//! `jlog6(E) Ad(E⁻¹) ν_ref`.

use nalgebra::{DMatrix, Matrix6, Vector6};

use crate::math::{jlog6, log6, Se3};
use crate::model::{frame_jacobian, frame_placement, Data, FrameId, Model, ReferenceFrame};

use super::TaskOutput;

/// Pose of `frame` relative to `relative_to` (the world when `None`).
#[derive(Clone, Debug)]
pub struct RelativePoseTask {
    frame: FrameId,
    relative_to: Option<FrameId>,
    rows: Vec<usize>,
    reference: Se3,
    reference_velocity: Vector6<f64>,
    j_a: DMatrix<f64>,
    j_b: DMatrix<f64>,
}

impl RelativePoseTask {
    /// A task on the rows of (x, y, z, rx, ry, rz) selected by `mask`, for a model of `nv`
    /// velocity coordinates. The reference starts at identity; set it before use.
    pub fn new(frame: FrameId, relative_to: Option<FrameId>, mask: [bool; 6], nv: usize) -> Self {
        RelativePoseTask {
            frame,
            relative_to,
            rows: (0..6).filter(|&k| mask[k]).collect(),
            reference: Se3::identity(),
            reference_velocity: Vector6::zeros(),
            j_a: DMatrix::zeros(6, nv),
            j_b: DMatrix::zeros(6, nv),
        }
    }

    /// Number of rows (selected coordinates).
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// Sets the reference `X_BA*` and its velocity `ν_ref` (in the reference's axes; m/s,
    /// rad/s).
    pub fn set_reference(&mut self, x_ba: Se3, velocity: Vector6<f64>) {
        self.reference = x_ba;
        self.reference_velocity = velocity;
    }

    /// The reference placement.
    pub fn reference(&self) -> &Se3 {
        &self.reference
    }

    /// `X_BA` from the joint placements of the last forward kinematics in `data`.
    pub fn placement(&self, model: &Model, data: &mut Data) -> Se3 {
        let x_wa = frame_placement(model, data, self.frame);
        match self.relative_to {
            Some(b) => frame_placement(model, data, b).inverse_mul(&x_wa),
            None => x_wa,
        }
    }

    /// The relative velocity `ν` of A in B, in A's axes, for the joint velocity `v`, at the
    /// kinematics in `data`: used to derive a reference velocity from a planned path.
    pub fn relative_velocity(&mut self, model: &Model, data: &mut Data, v: &[f64]) -> Vector6<f64> {
        self.relative_jacobian(model, data);
        let mut nu = Vector6::zeros();
        for (c, &vc) in v.iter().enumerate() {
            if vc != 0.0 {
                for r in 0..6 {
                    nu[r] += self.j_a[(r, c)] * vc;
                }
            }
        }
        nu
    }

    /// Leaves `J_A − Ad(X_AB) J_B` in `j_a`.
    fn relative_jacobian(&mut self, model: &Model, data: &mut Data) -> Se3 {
        frame_jacobian(
            model,
            data,
            self.frame,
            ReferenceFrame::Local,
            &mut self.j_a,
        );
        let x_wa = data.frame_placements[self.frame.index()];
        match self.relative_to {
            None => x_wa,
            Some(b) => {
                frame_jacobian(model, data, b, ReferenceFrame::Local, &mut self.j_b);
                let x_wb = data.frame_placements[b.index()];
                let x_ba = x_wb.inverse_mul(&x_wa);
                let ad_ab: Matrix6<f64> = x_ba.inverse().action_matrix();
                for c in 0..self.j_a.ncols() {
                    let jb = Vector6::from_fn(|r, _| self.j_b[(r, c)]);
                    if jb.iter().all(|&x| x == 0.0) {
                        continue;
                    }
                    let t = ad_ab * jb;
                    for r in 0..6 {
                        self.j_a[(r, c)] -= t[r];
                    }
                }
                x_ba
            }
        }
    }

    /// Evaluates error, Jacobian and feed-forward at the kinematics in `data` (forward
    /// kinematics already run at the current configuration).
    pub fn evaluate(&mut self, model: &Model, data: &mut Data, out: &mut TaskOutput<'_>) {
        let x_ba = self.relative_jacobian(model, data);
        let e_se3 = self.reference.inverse_mul(&x_ba);
        let e = log6(&e_se3);
        let jl = jlog6(&e_se3);
        let ff = jl * e_se3.inverse().action_matrix() * self.reference_velocity;
        for (k, &r) in self.rows.iter().enumerate() {
            out.error[k] = e[r];
            out.feedforward[k] = ff[r];
        }
        for c in 0..self.j_a.ncols() {
            let col = Vector6::from_fn(|r, _| self.j_a[(r, c)]);
            if col.iter().all(|&x| x == 0.0) {
                for k in 0..self.rows.len() {
                    out.jacobian[(k, c)] = 0.0;
                }
                continue;
            }
            let t = jl * col;
            for (k, &r) in self.rows.iter().enumerate() {
                out.jacobian[(k, c)] = t[r];
            }
        }
    }
}
