//! [`PlacementComplement`]: the coordinates a placement leaves free, the leaf of the
//! placement foliation: where on the support the object is, and its heading.
//!
//! Value, on the pair selected as by the placement ([`ContactPairs`], `X_EO = (p, R)`):
//! `(p_x, p_y, ψ)` with `ψ = atan2(R_10, R_00)` the yaw of O about E's normal (m, m, rad).
//! Error: `(p_x - r_x, p_y - r_y, wrap(ψ - r_ψ))`, the angle wrapped to `(-π, π]`. Its
//! right-hand side is taken from a configuration (the leaf through it).
//!
//! Jacobian: `dp_x`, `dp_y` from [`ContactPairs::relative_jacobian`], and with `dR = R [ω_b]×`,
//! `dψ = (R_00 dR_10 - R_10 dR_00) / (R_00² + R_10²)`, `dR_10 = R_11 ω_z - R_12 ω_y`,
//! `dR_00 = R_01 ω_z - R_02 ω_y`.

use std::f64::consts::PI;

use nalgebra::DMatrixViewMut;

use super::{ContactPairs, DifferentiableFunction, Requirements, Workspace};
use crate::model::{Data, JointId, Model};

/// Position and heading of an object on its support; see the module doc.
#[derive(Clone, Debug)]
pub struct PlacementComplement {
    name: String,
    nv: usize,
    pairs: ContactPairs,
}

impl PlacementComplement {
    /// The complement of a placement on `pairs`.
    pub fn new(name: &str, model: &Model, pairs: ContactPairs) -> PlacementComplement {
        PlacementComplement {
            name: name.to_owned(),
            nv: model.nv(),
            pairs,
        }
    }
}

/// `angle` wrapped to `(-π, π]`.
pub(crate) fn wrap_angle(angle: f64) -> f64 {
    let mut a = angle % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

impl DifferentiableFunction for PlacementComplement {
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
        let (p, r) = (pair.x_eo.translation, pair.x_eo.rotation);
        value[0] = p.x;
        value[1] = p.y;
        value[2] = r[(1, 0)].atan2(r[(0, 0)]);
    }

    fn error(&self, model: &Model, data: &Data, q: &[f64], rhs: &[f64], error: &mut [f64]) {
        self.value(model, data, q, error);
        error[0] -= rhs[0];
        error[1] -= rhs[1];
        error[2] = wrap_angle(error[2] - rhs[2]);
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
        let r = pair.x_eo.rotation;
        let den = r[(0, 0)].powi(2) + r[(1, 0)].powi(2);
        let den = if den > 0.0 { den } else { f64::MIN_POSITIVE };
        for k in 0..self.nv {
            jacobian[(0, k)] = d[(0, k)];
            jacobian[(1, k)] = d[(1, k)];
            let (wy, wz) = (d[(4, k)], d[(5, k)]);
            let dr10 = r[(1, 1)] * wz - r[(1, 2)] * wy;
            let dr00 = r[(0, 1)] * wz - r[(0, 2)] * wy;
            jacobian[(2, k)] = (r[(0, 0)] * dr10 - r[(1, 0)] * dr00) / den;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::wrap_angle;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_stays_in_half_open_interval() {
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.25) - 0.25).abs() < 1e-15);
    }
}
