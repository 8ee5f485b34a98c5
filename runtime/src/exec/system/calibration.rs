//! Applying a gripper calibration correction to an artifact: `X_LG := X_LG · C` for the
//! gripper's placement in its link, in the gripper definition and, when the gripper is also
//! an extra frame of the system description, there too, so that a model rebuilt from the
//! artifact puts the gripper where the end-effector marker saw it.
//!
//! Conventions: `C` is expressed in the gripper frame (`X_WG_true ≈ X_WG_model · C`).

use crate::artifact::{build_model, Artifact};
use crate::exec::ExecError;
use crate::math::Se3;
use crate::model::{Model, PackageResolver};

/// Applies `correction` to gripper `gripper` of `artifact`; returns whether it exists.
pub fn apply_gripper_correction(artifact: &mut Artifact, gripper: &str, correction: &Se3) -> bool {
    let Some(g) = artifact.grippers.iter_mut().find(|g| g.name == gripper) else {
        return false;
    };
    g.placement = (g.placement.to_se3() * correction).to_pose();
    let robot = g.robot.clone();
    let local = gripper
        .strip_prefix(&format!("{robot}/"))
        .unwrap_or(gripper)
        .to_string();
    for body in artifact
        .system
        .bodies
        .iter_mut()
        .filter(|b| b.name == robot)
    {
        for f in body.extra_frames.iter_mut().filter(|f| f.name == local) {
            f.placement = (f.placement.to_se3() * correction).to_pose();
        }
    }
    true
}

/// Applies `correction` to gripper `gripper` of `artifact` and rebuilds the artifact's model
/// (its models and collision meshes are embedded). On an error (no such gripper, the model
/// does not build) `artifact` is left as it was.
pub fn corrected_model(
    artifact: &mut Artifact,
    gripper: &str,
    correction: &Se3,
) -> Result<Model, ExecError> {
    let mut corrected = artifact.clone();
    if !apply_gripper_correction(&mut corrected, gripper, correction) {
        return Err(ExecError::UnknownGripper {
            gripper: gripper.to_string(),
        });
    }
    let model = build_model(&corrected, &PackageResolver::from_env()).map_err(|source| {
        ExecError::CalibratedModel {
            gripper: gripper.to_string(),
            source: Box::new(source),
        }
    })?;
    *artifact = corrected;
    Ok(model)
}
