//! [`Placement`]: an object face resting on a support, at a gap (placement, or preplacement
//! when the gap includes the lift distance).
//!
//! Method: on the selected pair ([`ContactPairs`], frames E and O there), with
//! `X_EO = (p, R)`, `a = p_z - gap` (m), `o` the offset from the support polygon to the
//! projection of O's origin (zero inside, m) and `ω = log3(R)` (rad), the value is 3 rows:
//! - row 0: `a` when the face's centre projects inside the support polygon, otherwise
//!   `sign(a) · sqrt(a² + |o|²)` (so the row vanishes only on the support, and its gradient
//!   pulls the object back over the polygon); `sign(0) = +1`;
//! - rows 1, 2: `ω_x`, `ω_y`, the tilt of O's normal away from E's (zero iff the rotation is
//!   about the support normal).
//!
//! The right-hand side is zero. The zero set is: the face at `gap` above the support,
//! normals opposite, its centre over the polygon. The inside condition is thus an equality
//! on a distance that is zero on the whole polygon (an inequality written as an equality),
//! which keeps the function continuous across the polygon's edges.
//!
//! Jacobian: `d p` and the body angular velocity `ω_b` of O in E from
//! [`ContactPairs::relative_jacobian`]; row 0 is `d p_z` inside and
//! `sign(a) (a dp_z + o · dp_xy) / sqrt(a² + |o|²)` outside; rows 1, 2 are rows x, y of
//! `jlog3(R) ω_b`.

use nalgebra::{DMatrixViewMut, Vector3};

use super::{ContactPairs, DifferentiableFunction, Requirements, Workspace};
use crate::math::{jlog3, log3};
use crate::model::{Data, Model};

/// An object face on a support at a gap; see the module doc.
#[derive(Clone, Debug)]
pub struct Placement {
    name: String,
    nv: usize,
    pairs: ContactPairs,
    gap_m: f64,
}

impl Placement {
    /// A placement of one of the object's faces on one of the supports in `pairs`, with the
    /// faces `gap_m` apart along the support normal (m): the margin for a placement, margin +
    /// lift distance for a preplacement.
    pub fn new(name: &str, model: &Model, pairs: ContactPairs, gap_m: f64) -> Placement {
        Placement {
            name: name.to_owned(),
            nv: model.nv(),
            pairs,
            gap_m,
        }
    }

    /// The contact pairs.
    pub fn pairs(&self) -> &ContactPairs {
        &self.pairs
    }

    /// The gap between the faces (m).
    pub fn gap_m(&self) -> f64 {
        self.gap_m
    }
}

fn sign(a: f64) -> f64 {
    if a < 0.0 {
        -1.0
    } else {
        1.0
    }
}

impl DifferentiableFunction for Placement {
    fn name(&self) -> &str {
        &self.name
    }

    fn value_size(&self) -> usize {
        3
    }

    fn error_size(&self) -> usize {
        3
    }

    fn nv(&self) -> usize {
        self.nv
    }

    fn requirements(&self) -> Requirements {
        Requirements {
            kinematics: true,
            center_of_mass: false,
        }
    }

    fn value(&self, model: &Model, data: &Data, _q: &[f64], value: &mut [f64]) {
        let pair = self.pairs.select(model, data);
        let p = pair.x_eo.translation;
        let a = p.z - self.gap_m;
        let o2 = pair.outside[0].powi(2) + pair.outside[1].powi(2);
        value[0] = if o2 == 0.0 {
            a
        } else {
            sign(a) * (a * a + o2).sqrt()
        };
        let w = log3(&pair.x_eo.rotation);
        value[1] = w.x;
        value[2] = w.y;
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
        let pair = self.pairs.select(model, data);
        self.pairs.relative_jacobian(
            model,
            data,
            &pair,
            &mut workspace.jacobian_a,
            &mut workspace.jacobian_b,
        );
        let d = &workspace.jacobian_b;
        let p = pair.x_eo.translation;
        let a = p.z - self.gap_m;
        let o = pair.outside;
        let o2 = o[0] * o[0] + o[1] * o[1];
        let s = (a * a + o2).sqrt();
        let jl = jlog3(&pair.x_eo.rotation);
        for k in 0..self.nv {
            jacobian[(0, k)] = if o2 == 0.0 {
                d[(2, k)]
            } else {
                sign(a) * (a * d[(2, k)] + o[0] * d[(0, k)] + o[1] * d[(1, k)]) / s
            };
            let w = Vector3::new(d[(3, k)], d[(4, k)], d[(5, k)]);
            let dw = jl * w;
            jacobian[(1, k)] = dw.x;
            jacobian[(2, k)] = dw.y;
        }
    }
}
