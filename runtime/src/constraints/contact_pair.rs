//! [`ContactPairs`]: the object and environment contact polygons of a placement, and the
//! selection of the pair (object face, support) the placement and its complement act on.
//!
//! Frames: for an environment polygon, E is its contact frame (z = outward normal, up for a
//! table top). For an object polygon, O is its contact frame *turned over* about its x axis,
//! `X_LO = X_LC · Rx(π)`, so that O's z axis points into the object: when the object rests
//! on the support, O's z axis is E's z axis. The relative pose `X_EO = X_WE⁻¹ X_WO` is the
//! quantity both the placement and its complement read: its z translation is the gap between
//! the faces (m), its rotation's tilt the angle between the normals (rad), its x, y
//! translation and yaw the position on the support.
//!
//! Selection: with several object faces and several supports, the pair whose
//! `gap² + d_out² + tilt_x² + tilt_y²` is smallest at the current configuration is used
//! (`d_out` = distance (m) from the object face's centre, projected on the support plane, to
//! the support polygon; tilt = the x, y components of `log3(R_EO)`, rad, weighted as metres);
//! ties go to the first pair in (object, environment) order. The selection is a function of
//! the configuration only, so the placement and its complement always select the same pair;
//! it is piecewise constant, so the functions are piecewise smooth.

use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};

use super::{zero_column, AttachedFrame, ContactPolygon};
use crate::math::{log3, Se3};
use crate::model::{Data, JointId, Model};

/// The object faces and supports of a placement; see the module doc.
#[derive(Clone, Debug)]
pub struct ContactPairs {
    object: Vec<(ContactPolygon, AttachedFrame)>,
    environment: Vec<(ContactPolygon, AttachedFrame)>,
}

/// The pair selected at a configuration and its relative pose.
#[derive(Clone, Copy, Debug)]
pub struct SelectedPair {
    /// Index of the object face.
    pub object: usize,
    /// Index of the support.
    pub environment: usize,
    /// `X_EO`: the turned-over object face frame in the support frame.
    pub x_eo: Se3,
    /// Offset (m), in E's xy plane, from the support polygon to the projection of O's origin;
    /// zero when it is inside.
    pub outside: [f64; 2],
    /// Derivative of `outside` with respect to the projection of O's origin (row-major,
    /// unitless); see [`crate::geometry::ConvexPolygon::outside_offset_with_derivative`].
    pub outside_derivative: [[f64; 2]; 2],
}

impl ContactPairs {
    /// Whether a polygon of either side moves with `joint` (see
    /// [`AttachedFrame::moves_with`]).
    pub fn depends_on(&self, model: &Model, joint: JointId) -> bool {
        self.object
            .iter()
            .chain(&self.environment)
            .any(|(_, f)| f.moves_with(model, joint))
    }

    /// The pairs of `object` faces and `environment` supports (both non-empty; the caller
    /// checks).
    pub fn new(object: Vec<ContactPolygon>, environment: Vec<ContactPolygon>) -> ContactPairs {
        let flip = Se3::new(
            Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0),
            Vector3::zeros(),
        );
        let object = object
            .into_iter()
            .map(|p| {
                let f = AttachedFrame::new(Some(p.frame), p.polygon.placement * flip);
                (p, f)
            })
            .collect();
        let environment = environment
            .into_iter()
            .map(|p| {
                let f = AttachedFrame::new(Some(p.frame), p.polygon.placement);
                (p, f)
            })
            .collect();
        ContactPairs {
            object,
            environment,
        }
    }

    /// The object faces.
    pub fn object_polygons(&self) -> impl Iterator<Item = &ContactPolygon> {
        self.object.iter().map(|(p, _)| p)
    }

    /// The supports.
    pub fn environment_polygons(&self) -> impl Iterator<Item = &ContactPolygon> {
        self.environment.iter().map(|(p, _)| p)
    }

    /// Selects the pair at the configuration `data` is up to date at.
    pub fn select(&self, model: &Model, data: &Data) -> SelectedPair {
        let single = self.object.len() == 1 && self.environment.len() == 1;
        let mut best: Option<(f64, SelectedPair)> = None;
        for (i, (_, of)) in self.object.iter().enumerate() {
            let x_wo = of.pose(model, data);
            for (j, (ep, ef)) in self.environment.iter().enumerate() {
                let x_eo = ef.pose(model, data).inverse_mul(&x_wo);
                let p = x_eo.translation;
                let (outside, outside_derivative) =
                    ep.polygon.outside_offset_with_derivative([p.x, p.y]);
                let pair = SelectedPair {
                    object: i,
                    environment: j,
                    x_eo,
                    outside,
                    outside_derivative,
                };
                // One pair: nothing to compare, no score to compute.
                if single {
                    return pair;
                }
                let w = log3(&x_eo.rotation);
                let score = p.z * p.z
                    + outside[0] * outside[0]
                    + outside[1] * outside[1]
                    + w.x * w.x
                    + w.y * w.y;
                if best.as_ref().is_none_or(|(s, _)| score < *s) {
                    best = Some((score, pair));
                }
            }
        }
        // Non-empty lists are checked at construction; an empty one gives a fixed pose.
        best.map(|(_, p)| p).unwrap_or(SelectedPair {
            object: 0,
            environment: 0,
            x_eo: Se3::identity(),
            outside: [0.0, 0.0],
            outside_derivative: [[0.0; 2]; 2],
        })
    }

    /// Writes into `out` (6 × nv) the derivative of `X_EO` of the selected pair as, for every
    /// velocity column, `(d p_EO expressed in E, body angular velocity of O relative to E
    /// expressed in O)`: `X_EO(q ⊕ v) ≈ (p + dp, R exp3(ω))`. Uses `scratch` (6 × nv).
    pub fn relative_jacobian(
        &self,
        model: &Model,
        data: &Data,
        pair: &SelectedPair,
        scratch: &mut DMatrix<f64>,
        out: &mut DMatrix<f64>,
    ) {
        let (_, of) = &self.object[pair.object];
        let (_, ef) = &self.environment[pair.environment];
        of.local_jacobian(model, data, out);
        ef.local_jacobian(model, data, scratch);
        let r = pair.x_eo.rotation;
        for k in 0..out.ncols() {
            if zero_column(out, k) && zero_column(scratch, k) {
                continue;
            }
            let jo = Vector6::from_iterator(out.column(k).iter().copied());
            let je = Vector6::from_iterator(scratch.column(k).iter().copied());
            let twist = jo - pair.x_eo.inverse_act_motion(&je);
            let dp = r * twist.fixed_rows::<3>(0);
            for i in 0..3 {
                out[(i, k)] = dp[i];
                out[(3 + i, k)] = twist[3 + i];
            }
        }
    }
}
