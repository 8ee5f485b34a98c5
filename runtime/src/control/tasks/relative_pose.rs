//! [`RelativePoseTask`]: the pose of a frame A relative to a frame B (or to the world), with a
//! mask of the six coordinates — frame pose, foot placement, grasp held, two-hand grasp.
//!
//! Error: `e = log6(X_ref⁻¹ X_BA)` (twist in A's axes at the reference, linear then angular;
//! m and rad), rows selected by the mask. With local Jacobians (`ReferenceFrame::Local`),
//! the velocity of A relative to B in A's axes is `ν = J_A − Ad(X_AB) J_B`, hence
//! `∂e/∂q = jlog6(E) (J_A − Ad(X_AB) J_B)` with `E = X_ref⁻¹ X_BA`. A reference moving as
//! `X_ref exp(ν_ref t)` (ν_ref in the reference's own axes) adds the feed-forward
//! `jlog6(E) Ad(E⁻¹) ν_ref`.
//!
//! **Offsets.** The current value may place A and B by fixed offsets after their model
//! frames, `X_WA' = X_WA O_A` (a gripper whose true pose differs from the model's by a
//! calibration offset the camera measured); then `J_A' = Ad(O_A⁻¹) J_A`. The reference taken
//! from a planned configuration ([`RelativePoseTask::placement`]) uses the model frames: the
//! plan's relative poses are what the true frames must achieve.

use nalgebra::{DMatrix, Matrix6, Vector6};

use crate::math::{jlog6, log6, Se3};
use crate::model::{frame_jacobian, frame_placement, Data, FrameId, Model, ReferenceFrame};

use super::TaskOutput;

/// Pose of `frame` relative to `relative_to` (the world when `None`).
#[derive(Clone, Debug)]
pub struct RelativePoseTask {
    frame: FrameId,
    relative_to: Option<FrameId>,
    offset_a: Se3,
    offset_b: Se3,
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
            offset_a: Se3::identity(),
            offset_b: Se3::identity(),
            rows: (0..6).filter(|&k| mask[k]).collect(),
            reference: Se3::identity(),
            reference_velocity: Vector6::zeros(),
            j_a: DMatrix::zeros(6, nv),
            j_b: DMatrix::zeros(6, nv),
        }
    }

    /// The controlled frame A.
    pub fn frame(&self) -> FrameId {
        self.frame
    }

    /// The frame B it is relative to (`None`: the world).
    pub fn relative_to(&self) -> Option<FrameId> {
        self.relative_to
    }

    /// Sets the offsets `O_A`, `O_B` of the current value (see the module documentation).
    pub fn set_offsets(&mut self, offset_a: Se3, offset_b: Se3) {
        self.offset_a = offset_a;
        self.offset_b = offset_b;
    }

    /// `X_B'A'`, the current value with the offsets, from the last forward kinematics.
    pub fn current_placement(&self, model: &Model, data: &mut Data) -> Se3 {
        let x_wa = frame_placement(model, data, self.frame) * self.offset_a;
        match self.relative_to {
            Some(b) => (frame_placement(model, data, b) * self.offset_b).inverse_mul(&x_wa),
            None => x_wa,
        }
    }

    /// Number of rows (selected coordinates).
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// The selected coordinates of (x, y, z, rx, ry, rz), increasing.
    pub fn rows(&self) -> &[usize] {
        &self.rows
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

    /// `X_BA` of the model frames (no offsets) from the joint placements of the last forward
    /// kinematics in `data`: the reference a planned configuration gives.
    pub fn placement(&self, model: &Model, data: &mut Data) -> Se3 {
        let x_wa = frame_placement(model, data, self.frame);
        match self.relative_to {
            Some(b) => frame_placement(model, data, b).inverse_mul(&x_wa),
            None => x_wa,
        }
    }

    /// The relative velocity `ν` of A in B (model frames), in A's axes, for the joint velocity
    /// `v`, at the kinematics in `data`: used to derive a reference velocity from a planned
    /// path.
    pub fn relative_velocity(&mut self, model: &Model, data: &mut Data, v: &[f64]) -> Vector6<f64> {
        self.relative_jacobian(model, data, &Se3::identity(), &Se3::identity());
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

    /// Leaves `J_A' − Ad(X_A'B') J_B'` in `j_a` for the frames placed by `oa`, `ob`; returns
    /// `X_B'A'`.
    fn relative_jacobian(&mut self, model: &Model, data: &mut Data, oa: &Se3, ob: &Se3) -> Se3 {
        frame_jacobian(
            model,
            data,
            self.frame,
            ReferenceFrame::Local,
            &mut self.j_a,
        );
        let x_wa = data.frame_placements[self.frame.index()] * oa;
        if *oa != Se3::identity() {
            transport(&mut self.j_a, oa);
        }
        match self.relative_to {
            None => x_wa,
            Some(b) => {
                frame_jacobian(model, data, b, ReferenceFrame::Local, &mut self.j_b);
                if *ob != Se3::identity() {
                    transport(&mut self.j_b, ob);
                }
                let x_wb = data.frame_placements[b.index()] * ob;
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
        let (oa, ob) = (self.offset_a, self.offset_b);
        let x_ba = self.relative_jacobian(model, data, &oa, &ob);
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

/// `J := Ad(O⁻¹) J` on the non-zero columns: the local Jacobian of a frame placed `O` after
/// the frame of `J`.
fn transport(j: &mut DMatrix<f64>, o: &Se3) {
    let ad: Matrix6<f64> = o.inverse().action_matrix();
    for c in 0..j.ncols() {
        let col = Vector6::from_fn(|r, _| j[(r, c)]);
        if col.iter().all(|&x| x == 0.0) {
            continue;
        }
        let t = ad * col;
        for r in 0..6 {
            j[(r, c)] = t[r];
        }
    }
}
