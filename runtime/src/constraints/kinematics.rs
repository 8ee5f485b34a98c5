//! [`update_kinematics`]: brings a [`Data`] up to date at q for the [`Requirements`] of a set
//! of functions (forward kinematics once; subtree masses and mass-weighted centres for the
//! centre of mass).
//!
//! Conventions: after the update, `data.joint_placements` hold `X_WJ`; with
//! `requirements.center_of_mass`, `data.subtree_mass[j]` is the mass (kg) of everything moved
//! by joint j (its subtree) and `data.subtree_mass_com[j]` the mass-weighted sum of their
//! world centres of mass (kg·m). Does not allocate.

use super::Requirements;
use crate::model::{forward_kinematics, Data, Model};

/// Brings `data` up to date at `q` for `requirements`.
///
/// # Panics
/// If `q.len() != model.nq()` or `data` was made for another model (as the model's
/// algorithms do).
pub fn update_kinematics(model: &Model, data: &mut Data, q: &[f64], requirements: Requirements) {
    if requirements.kinematics || requirements.center_of_mass {
        forward_kinematics(model, data, q);
    }
    if requirements.center_of_mass {
        update_subtree_masses(model, data);
    }
}

/// The centre-of-mass part of [`update_kinematics`] alone: subtree masses and mass-weighted
/// centres from `data.joint_placements`, which must be up to date.
pub fn update_subtree_masses(model: &Model, data: &mut Data) {
    {
        for (j, joint) in model.joints().iter().enumerate() {
            let x = &data.joint_placements[j];
            data.subtree_mass[j] = joint.inertia.mass;
            data.subtree_mass_com[j] = x.act_point(&joint.inertia.com) * joint.inertia.mass;
        }
        // Joints are in topological order: children after parents.
        for (j, joint) in model.joints().iter().enumerate().rev() {
            if let Some(p) = joint.parent {
                let (m, mc) = (data.subtree_mass[j], data.subtree_mass_com[j]);
                data.subtree_mass[p.index()] += m;
                data.subtree_mass_com[p.index()] += mc;
            }
        }
    }
}
