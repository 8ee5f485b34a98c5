//! [`forward_kinematics`]: the world placement `X_WJ` of every joint.
//!
//! `X_WJ = X_WP · X_PJ · X_J(q_J)` in topological order; a mimic joint uses the value
//! `multiplier · q_mimicked + offset`. Does not allocate.

use super::joint::placed_motion;
use super::{Data, Model};
use crate::math::Se3;

/// Computes `data.joint_placements` (and `data.joint_values`) for configuration `q`
/// (length nq).
///
/// # Panics
/// If `q.len() != model.nq()` or `data` was made for another model.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    forward_kinematics_of_joints(model, data, q, 0..model.joints().len());
}

/// Recomputes the placements of the joints whose indices are in `joints` only, from `q`; the
/// placements of their parents outside the range must be up to date (e.g. after
/// [`forward_kinematics`], for the joints of one body after its coordinates changed).
///
/// # Panics
/// If `q.len() != model.nq()`, `data` was made for another model, or the range exceeds the
/// joints.
pub fn forward_kinematics_of_joints(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    joints: std::ops::Range<usize>,
) {
    data.check(model, q);
    for i in joints {
        let joint = &model.joints()[i];
        let local: Se3 = match joint.mimic {
            Some(m) => {
                let src = model.joint(m.joint);
                let value = m.multiplier * q[src.idx_q] + m.offset;
                data.joint_values[i] = value;
                placed_motion(&joint.kind, &joint.placement, &[value])
            }
            None => {
                let qj = &q[joint.idx_q..joint.idx_q + joint.nq];
                data.joint_values[i] = if joint.nq == 1 { qj[0] } else { 0.0 };
                placed_motion(&joint.kind, &joint.placement, qj)
            }
        };
        data.joint_placements[i] = match joint.parent {
            Some(p) => data.joint_placements[p.index()] * local,
            None => local,
        };
    }
}
