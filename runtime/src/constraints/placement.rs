//! [`Placement`]: an object face resting on a support, at a gap (placement, or preplacement
//! when the gap includes the lift distance).
//!
//! # Method
//!
//! On the selected pair ([`ContactPairs`], frames E and O there), with
//! `X_EO = (p, R)`, `a = p_z - gap` (m), `o` the offset from the support polygon to the
//! projection of O's origin (zero inside, m) and `ω = log3(R)` (rad), the value is 5 rows
//! (HPP's convex-shape contact has the same 5):
//! - row 0: `a`, the gap error along the support normal;
//! - rows 1, 2: `ω_x`, `ω_y`, the tilt of O's normal away from E's (zero iff the rotation is
//!   about the support normal);
//! - rows 3, 4: `o_x`, `o_y`, how far the face's centre is outside the support polygon.
//!
//! The right-hand side is zero. The zero set is: the face at `gap` above the support,
//! normals opposite, its centre over the polygon. The inside condition is an equality on an
//! offset that is zero on the whole polygon (an inequality written as an equality): the
//! offset is continuous and piecewise linear in the centre's position, so Newton's method
//! on it lands on the polygon's edge in one step, with the gap and the tilt solved in the
//! same step. (A single row `sqrt(a² + |o|²)` for both would let each step trade one for
//! the other: the iterates would alternate between "inside but sunk" and "on the plane but
//! outside" and converge only linearly.)
//!
//! Jacobian: `d p` and the body angular velocity `ω_b` of O in E from
//! [`ContactPairs::relative_jacobian`]; row 0 is `d p_z`, rows 1, 2 rows x, y of `jlog3(R)
//! ω_b`, rows 3, 4 `D dp_xy` with `D` the offset's derivative (zero inside, the projector
//! onto the edge normal beyond an edge, the identity beyond a vertex).

use nalgebra::{DMatrixViewMut, Vector3};

use super::{ContactPairs, DifferentiableFunction, Requirements, Workspace};
use crate::math::{jlog3, log3};
use crate::model::{Data, JointId, Model};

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

impl DifferentiableFunction for Placement {
    fn name(&self) -> &str {
        &self.name
    }

    fn value_size(&self) -> usize {
        5
    }

    fn error_size(&self) -> usize {
        5
    }

    fn nv(&self) -> usize {
        self.nv
    }

    fn depends_on(&self, model: &Model, joint: JointId) -> bool {
        self.pairs.depends_on(model, joint)
    }

    fn requirements(&self) -> Requirements {
        Requirements {
            kinematics: true,
            center_of_mass: false,
        }
    }

    fn value(&self, model: &Model, data: &Data, _q: &[f64], value: &mut [f64]) {
        let pair = self.pairs.select(model, data);
        value[0] = pair.x_eo.translation.z - self.gap_m;
        let w = log3(&pair.x_eo.rotation);
        value[1] = w.x;
        value[2] = w.y;
        value[3] = pair.outside[0];
        value[4] = pair.outside[1];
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
        let od = pair.outside_derivative;
        let jl = jlog3(&pair.x_eo.rotation);
        for k in 0..self.nv {
            jacobian[(0, k)] = d[(2, k)];
            let w = Vector3::new(d[(3, k)], d[(4, k)], d[(5, k)]);
            let dw = jl * w;
            jacobian[(1, k)] = dw.x;
            jacobian[(2, k)] = dw.y;
            let (dx, dy) = (d[(0, k)], d[(1, k)]);
            jacobian[(3, k)] = od[0][0] * dx + od[0][1] * dy;
            jacobian[(4, k)] = od[1][0] * dx + od[1][1] * dy;
        }
    }
}
