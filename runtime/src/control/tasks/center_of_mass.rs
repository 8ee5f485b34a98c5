//! [`CenterOfMassTask`]: the centre of mass of a body (a humanoid) in the world, with a mask
//! of (x, y, z) — for balance, the horizontal (x, y) ground projection — and a reference kept
//! inside the support polygon of the feet.
//!
//! Error: `e = c(q) − c*` (m, world axes), rows selected by the mask; Jacobian: the rows of
//! the centre-of-mass Jacobian (3 × nv); feed-forward: `ċ*`. When a [`SupportPolygon`] is set,
//! the horizontal reference is pulled toward the polygon's centroid until it is inside the
//! polygon shrunk by its margin, so the regulated ground projection stays inside the support.

use nalgebra::{DMatrix, Vector3};

use crate::model::{forward_kinematics, BodyId, Data, Model};

use super::{SupportPolygon, TaskOutput};

/// Centre of mass of `body` (of the whole model when `None`).
#[derive(Clone, Debug)]
pub struct CenterOfMassTask {
    body: Option<BodyId>,
    rows: Vec<usize>,
    reference: Vector3<f64>,
    reference_velocity: Vector3<f64>,
    support: Option<SupportPolygon>,
    jacobian: DMatrix<f64>,
}

impl CenterOfMassTask {
    /// A task on the coordinates of (x, y, z) selected by `mask` (world axes).
    pub fn new(body: Option<BodyId>, mask: [bool; 3], nv: usize) -> Self {
        CenterOfMassTask {
            body,
            rows: (0..3).filter(|&k| mask[k]).collect(),
            reference: Vector3::zeros(),
            reference_velocity: Vector3::zeros(),
            support: None,
            jacobian: DMatrix::zeros(3, nv),
        }
    }

    /// Number of rows.
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// Sets the support polygon that the horizontal reference must stay in.
    pub fn set_support(&mut self, support: Option<SupportPolygon>) {
        self.support = support;
    }

    /// The support polygon, if any.
    pub fn support(&self) -> Option<&SupportPolygon> {
        self.support.as_ref()
    }

    /// Sets the reference `c*` (m, world) and its velocity (m/s). A horizontal reference
    /// outside the support polygon is pulled inside it (horizontal velocity zeroed).
    pub fn set_reference(&mut self, c: Vector3<f64>, velocity: Vector3<f64>) {
        self.reference = c;
        self.reference_velocity = velocity;
        if let Some(s) = &self.support {
            let xy = [c.x, c.y];
            let inside = s.closest_inside(xy);
            if inside != xy {
                self.reference.x = inside[0];
                self.reference.y = inside[1];
                self.reference_velocity.x = 0.0;
                self.reference_velocity.y = 0.0;
            }
        }
    }

    /// The reference in use (after the support saturation).
    pub fn reference(&self) -> Vector3<f64> {
        self.reference
    }

    /// The centre of mass and its Jacobian (left in the task's buffer) at `q`.
    pub fn compute(&mut self, model: &Model, data: &mut Data, q: &[f64]) -> Vector3<f64> {
        forward_kinematics(model, data, q);
        self.compute_from_placements(model, data)
    }

    /// As [`Self::compute`], from the joint placements of the last forward kinematics in
    /// `data` (run at the configuration of interest).
    pub(crate) fn compute_from_placements(
        &mut self,
        model: &Model,
        data: &mut Data,
    ) -> Vector3<f64> {
        model.center_of_mass_jacobian_from_placements(data, self.body, &mut self.jacobian)
    }

    /// `ċ = J_c v` at the last [`Self::compute`].
    pub fn velocity(&self, v: &[f64]) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for (c, &vc) in v.iter().enumerate() {
            for r in 0..3 {
                out[r] += self.jacobian[(r, c)] * vc;
            }
        }
        out
    }

    /// Evaluates error, Jacobian and feed-forward at `q` (runs forward kinematics).
    pub fn evaluate(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        out: &mut TaskOutput<'_>,
    ) {
        let c = self.compute(model, data, q);
        self.write(c, out);
    }

    /// As [`Self::evaluate`], from the joint placements of the last forward kinematics in
    /// `data` (run at the current configuration, as [`super::Task::evaluate`] expects).
    pub(crate) fn evaluate_from_placements(
        &mut self,
        model: &Model,
        data: &mut Data,
        out: &mut TaskOutput<'_>,
    ) {
        let c = self.compute_from_placements(model, data);
        self.write(c, out);
    }

    /// Error, Jacobian and feed-forward rows from the centre of mass `c` and the Jacobian in
    /// the task's buffer.
    fn write(&self, c: Vector3<f64>, out: &mut TaskOutput<'_>) {
        for (k, &r) in self.rows.iter().enumerate() {
            out.error[k] = c[r] - self.reference[r];
            out.feedforward[k] = self.reference_velocity[r];
            for col in 0..self.jacobian.ncols() {
                out.jacobian[(k, col)] = self.jacobian[(r, col)];
            }
        }
    }
}
