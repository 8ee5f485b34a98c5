//! [`TranslationAlongAxisTask`]: the displacement of a frame's origin along a fixed world
//! axis — lifting an object along its support's normal, or lowering it.
//!
//! Error: `e = n · (p_F(q) − p_0) − s*` (m), with `n` a unit world axis, `p_0` a world point
//! (the frame's origin at the start of the segment) and `s*` the reference displacement;
//! Jacobian: `nᵀ J_lin` with `J_lin` the linear rows of the frame Jacobian in
//! `ReferenceFrame::LocalWorldAligned`; feed-forward: `ṡ*`.

use nalgebra::{DMatrix, Vector3};

use crate::model::{frame_jacobian, Data, FrameId, Model, ReferenceFrame};

use super::TaskOutput;

/// Displacement of `frame` along `axis` (one row).
#[derive(Clone, Debug)]
pub struct TranslationAlongAxisTask {
    frame: FrameId,
    axis: Vector3<f64>,
    origin: Vector3<f64>,
    reference: f64,
    reference_velocity: f64,
    jacobian: DMatrix<f64>,
}

impl TranslationAlongAxisTask {
    /// A task along `axis` (normalised here; a zero axis gives the zero task) measured from
    /// `origin` (world, m).
    pub fn new(frame: FrameId, axis: Vector3<f64>, origin: Vector3<f64>, nv: usize) -> Self {
        let n = axis.norm();
        TranslationAlongAxisTask {
            frame,
            axis: if n > 0.0 { axis / n } else { axis },
            origin,
            reference: 0.0,
            reference_velocity: 0.0,
            jacobian: DMatrix::zeros(6, nv),
        }
    }

    /// Number of rows (1).
    pub fn dim(&self) -> usize {
        1
    }

    /// The unit axis (world).
    pub fn axis(&self) -> Vector3<f64> {
        self.axis
    }

    /// Sets the origin `p_0` (world, m).
    pub fn set_origin(&mut self, origin: Vector3<f64>) {
        self.origin = origin;
    }

    /// Sets the reference displacement `s*` (m) and its rate (m/s).
    pub fn set_reference(&mut self, s: f64, rate: f64) {
        self.reference = s;
        self.reference_velocity = rate;
    }

    /// The frame's origin `p_F` (world, m) at the kinematics in `data`.
    pub fn frame_position(&self, model: &Model, data: &mut Data) -> Vector3<f64> {
        crate::model::frame_placement(model, data, self.frame).translation
    }

    /// The displacement `n · (p_F − p_0)` at the kinematics in `data`.
    pub fn displacement(&self, model: &Model, data: &mut Data) -> f64 {
        let x = crate::model::frame_placement(model, data, self.frame);
        self.axis.dot(&(x.translation - self.origin))
    }

    /// The rate `n · ṗ_F` for velocity `v` at the kinematics in `data`.
    pub fn rate(&mut self, model: &Model, data: &mut Data, v: &[f64]) -> f64 {
        frame_jacobian(
            model,
            data,
            self.frame,
            ReferenceFrame::LocalWorldAligned,
            &mut self.jacobian,
        );
        let mut s = 0.0;
        for (c, &vc) in v.iter().enumerate() {
            for r in 0..3 {
                s += self.axis[r] * self.jacobian[(r, c)] * vc;
            }
        }
        s
    }

    /// Evaluates error, Jacobian and feed-forward at the kinematics in `data`.
    pub fn evaluate(&mut self, model: &Model, data: &mut Data, out: &mut TaskOutput<'_>) {
        frame_jacobian(
            model,
            data,
            self.frame,
            ReferenceFrame::LocalWorldAligned,
            &mut self.jacobian,
        );
        let p = data.frame_placements[self.frame.index()].translation;
        out.error[0] = self.axis.dot(&(p - self.origin)) - self.reference;
        out.feedforward[0] = self.reference_velocity;
        for c in 0..self.jacobian.ncols() {
            out.jacobian[(0, c)] = self.axis[0] * self.jacobian[(0, c)]
                + self.axis[1] * self.jacobian[(1, c)]
                + self.axis[2] * self.jacobian[(2, c)];
        }
    }
}
