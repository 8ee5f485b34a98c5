//! Centre of mass of the whole model or of one body, and its Jacobian.
//!
//! Conventions: world frame, metres, kilograms. Only links moved by joints count (links of
//! bodies fixed in the world have no influence on the configuration and are left out, as
//! in Pinocchio). The Jacobian is 3 × nv: `ċ = J v`, v in the model's tangent convention
//! (free-flyer velocity in the root frame). The public functions run forward kinematics at
//! `q`; `Model::center_of_mass_jacobian_from_placements` (crate-internal) reads the
//! placements of the last one instead (the control tick runs it once). None allocates.

use std::ops::Range;

use nalgebra::{Dim, Matrix, StorageMut, Vector3};

use super::{forward_kinematics, BodyId, Data, JointKind, Model};

/// The centre of mass of the whole model at `q` (also stored in `data.com`); zero when the
/// model has no moving mass.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Vector3<f64> {
    forward_kinematics(model, data, q);
    com_over(model, data, 0..model.joints().len())
}

/// The centre of mass of one body (e.g. a humanoid, for balance) at `q`.
pub fn body_center_of_mass(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    body: BodyId,
) -> Vector3<f64> {
    forward_kinematics(model, data, q);
    com_over(model, data, model.body(body).joints.clone())
}

/// The centre of mass of one body from the joint placements of the last forward kinematics in
/// `data` (run at the configuration of interest).
pub fn body_center_of_mass_from_placements(
    model: &Model,
    data: &mut Data,
    body: BodyId,
) -> Vector3<f64> {
    com_over(model, data, model.body(body).joints.clone())
}

/// Writes the Jacobian of the whole model's centre of mass into `j` (3 × nv) and returns
/// the centre of mass.
///
/// # Panics
/// If `j` is not 3 × nv or `q.len() != nq`.
pub fn jacobian_center_of_mass<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    j: &mut Matrix<f64, R, C, S>,
) -> Vector3<f64> {
    forward_kinematics(model, data, q);
    com_jacobian_over(model, data, 0..model.joints().len(), j)
}

/// Writes the Jacobian of one body's centre of mass into `j` (3 × nv; columns of other
/// bodies are zero) and returns that centre of mass.
///
/// # Panics
/// If `j` is not 3 × nv or `q.len() != nq`.
pub fn jacobian_body_center_of_mass<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    body: BodyId,
    j: &mut Matrix<f64, R, C, S>,
) -> Vector3<f64> {
    forward_kinematics(model, data, q);
    com_jacobian_over(model, data, model.body(body).joints.clone(), j)
}

impl Model {
    /// Writes the Jacobian of the centre of mass of `body` (of the whole model when `None`)
    /// into `j` (3 × nv) and returns that centre of mass, from the joint placements of the last
    /// [`forward_kinematics`] in `data`: what [`jacobian_body_center_of_mass`] and
    /// [`jacobian_center_of_mass`] compute after running it (the control tick runs it once).
    ///
    /// # Panics
    /// If `j` is not 3 × nv.
    pub(crate) fn center_of_mass_jacobian_from_placements<
        R: Dim,
        C: Dim,
        S: StorageMut<f64, R, C>,
    >(
        &self,
        data: &mut Data,
        body: Option<BodyId>,
        j: &mut Matrix<f64, R, C, S>,
    ) -> Vector3<f64> {
        let joints = match body {
            Some(b) => self.body(b).joints.clone(),
            None => 0..self.joints().len(),
        };
        com_jacobian_over(self, data, joints, j)
    }
}

fn com_over(model: &Model, data: &mut Data, joints: Range<usize>) -> Vector3<f64> {
    let mut sum = Vector3::zeros();
    let mut mass = 0.0;
    for i in joints {
        let inertia = &model.joints()[i].inertia;
        if inertia.mass > 0.0 {
            sum += data.joint_placements[i].act_point(&inertia.com) * inertia.mass;
            mass += inertia.mass;
        }
    }
    data.com = if mass > 0.0 {
        sum / mass
    } else {
        Vector3::zeros()
    };
    data.com
}

fn com_jacobian_over<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    data: &mut Data,
    joints: Range<usize>,
    j: &mut Matrix<f64, R, C, S>,
) -> Vector3<f64> {
    assert!(
        j.nrows() == 3 && j.ncols() == model.nv(),
        "centre-of-mass Jacobian must be 3 x nv"
    );
    j.fill(0.0);
    for i in joints.clone() {
        let inertia = &model.joints()[i].inertia;
        data.subtree_mass[i] = inertia.mass;
        data.subtree_mass_com[i] = data.joint_placements[i].act_point(&inertia.com) * inertia.mass;
    }
    let mut total = 0.0;
    let mut sum = Vector3::zeros();
    for i in joints.clone().rev() {
        match model.joints()[i].parent {
            Some(p) => {
                let (m, c) = (data.subtree_mass[i], data.subtree_mass_com[i]);
                data.subtree_mass[p.index()] += m;
                data.subtree_mass_com[p.index()] += c;
            }
            None => {
                total += data.subtree_mass[i];
                sum += data.subtree_mass_com[i];
            }
        }
    }
    if total <= 0.0 {
        data.com = Vector3::zeros();
        return data.com;
    }
    for i in joints {
        let joint = &model.joints()[i];
        let (col, multiplier) = model.velocity_column(joint);
        let scale = multiplier / total;
        if data.subtree_mass[i] == 0.0 {
            continue;
        }
        subtree_moment_columns(model, data, i, |c, v| {
            for r in 0..3 {
                j[(r, col + c)] += v[r] * scale;
            }
        });
    }
    data.com = sum / total;
    data.com
}

/// The columns of joint `i` in the Jacobian of the mass-weighted centre `Σ m c` of the
/// subtree it carries (world frame, kg·m per unit of the joint's velocity): `add(k, d)` for
/// the joint's k-th velocity coordinate, unscaled by a mimic's multiplier. Reads the
/// subtree masses and mass-weighted centres in `data` (a joint axis `w` through `p` moves
/// them by `w × (Σ m c − m p)`).
pub(crate) fn subtree_moment_columns(
    model: &Model,
    data: &Data,
    i: usize,
    mut add: impl FnMut(usize, Vector3<f64>),
) {
    let x = &data.joint_placements[i];
    let m = data.subtree_mass[i];
    // Mass-weighted lever arm from the joint origin to the subtree centre of mass.
    let arm = data.subtree_mass_com[i] - x.translation * m;
    match model.joints()[i].kind {
        JointKind::Revolute { axis } | JointKind::Continuous { axis } => {
            add(0, (x.rotation * axis).cross(&arm));
        }
        JointKind::Prismatic { axis } => add(0, x.rotation * axis * m),
        JointKind::Planar => {
            add(0, x.rotation.column(0) * m);
            add(1, x.rotation.column(1) * m);
            add(2, x.rotation.column(2).cross(&arm));
        }
        JointKind::FreeFlyer => {
            for k in 0..3 {
                let e = x.rotation.column(k).into_owned();
                add(k, e * m);
                add(3 + k, e.cross(&arm));
            }
        }
    }
}
