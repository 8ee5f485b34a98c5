//! [`set_joint_limit_bounds`]: velocity bounds that keep joints inside their position and
//! velocity limits over the next time step.
//!
//! For a scalar joint (revolute, prismatic) with position `q`, limits `[q_min, q_max]` and
//! velocity limit `v_max`: `q̇ ∈ [k (q_min − q) / dt, k (q_max − q) / dt] ∩ [−v_max, v_max]`,
//! with `k ∈ (0, 1]` the fraction of the remaining distance one step may cover (so the limit is
//! approached geometrically, never crossed by the explicit Euler step `q + dt q̇`). Other
//! coordinates (free-flyer, planar, continuous joints) only get their velocity limits, and
//! none when the model gives `+∞`. Units: rad, m, s.

use crate::model::{JointKind, Model};

use super::{ControlError, VelocityBounds};

/// Writes into `bounds` (length nv) the velocity bounds of every coordinate at `q` for a
/// step of `dt` seconds and a fraction `k` (clamped to `(0, 1]`). Does not allocate.
pub fn set_joint_limit_bounds(
    model: &Model,
    q: &[f64],
    dt: f64,
    k: f64,
    bounds: &mut VelocityBounds,
) -> Result<(), ControlError> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(ControlError::InvalidTimeStep { dt_s: dt });
    }
    if q.len() != model.nq() {
        return Err(ControlError::VectorSize {
            what: "q",
            found: q.len(),
            expected: model.nq(),
        });
    }
    bounds.validate_len(model.nv())?;
    let k = k.clamp(f64::MIN_POSITIVE, 1.0);
    let vmax = model.velocity_limits();
    for i in 0..model.nv() {
        bounds.lower[i] = -vmax[i];
        bounds.upper[i] = vmax[i];
    }
    let lower = model.lower_limits();
    let upper = model.upper_limits();
    for joint in model.joints() {
        if joint.mimic.is_some() || joint.nq != 1 || joint.nv != 1 {
            continue;
        }
        if !matches!(
            joint.kind,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. }
        ) {
            continue;
        }
        let (iq, iv) = (joint.idx_q, joint.idx_v);
        bounds.set_from_position_limits(iv, q[iq], lower[iq], upper[iq], vmax[iv], dt, k);
    }
    Ok(())
}
