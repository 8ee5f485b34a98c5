//! Frame placements `X_WF = X_WJ · X_JF` from the joint placements of forward kinematics.
//!
//! Both functions read `data.joint_placements`: call [`super::forward_kinematics`] first.

use super::{Data, FrameId, Model};
use crate::math::Se3;

/// Updates `data.frame_placements` for every frame. Does not allocate.
pub fn update_frame_placements(model: &Model, data: &mut Data) {
    for (k, f) in model.frames().iter().enumerate() {
        data.frame_placements[k] = match f.parent_joint {
            Some(j) => data.joint_placements[j.index()] * f.placement,
            None => f.placement,
        };
    }
}

/// Computes, stores in `data.frame_placements` and returns `X_WF` of one frame.
pub fn frame_placement(model: &Model, data: &mut Data, frame: FrameId) -> Se3 {
    let f = model.frame(frame);
    let x = match f.parent_joint {
        Some(j) => data.joint_placements[j.index()] * f.placement,
        None => f.placement,
    };
    data.frame_placements[frame.index()] = x;
    x
}
