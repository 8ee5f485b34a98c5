//! [`constraint_from_definition`]: the runtime constraint of one artifact
//! [`ConstraintDef`].
//!
//! Mapping (see [`crate::artifact::ConstraintKind`]): grasp, pregrasp and grasp complement
//! are masked relative transformations gripper -> handle (a pregrasp moves the handle frame
//! back by the clearance along its x axis); placement, preplacement and placement
//! complement act on the contact polygons of the artifact, the supports inset by
//! [`SUPPORT_INSET_M`] so that planned placements keep clear of their edges; locked joints, centre of mass
//! between the feet and feet poses are the balance and locking constraints. Complements,
//! locked joints and feet poses are *parametric*: their right-hand side is taken from a
//! configuration (the start of an edge, or the initial configuration). Frames are model
//! frames by qualified name; lengths in m.

use std::sync::Arc;

use nalgebra::Vector3;

use crate::artifact::{Artifact, ConstraintDef, ConstraintKind};
use crate::constraints::{
    AttachedFrame, ComBetweenFeet, Constraint, ConstraintError, ContactPairs, ContactPolygon,
    LockedJoint, Placement, PlacementComplement, RelativeTransformation, WorldPoses,
};
use crate::math::Se3;
use crate::model::Model;

/// How far inside the edges of a support (m) the planner places an object's face centre:
/// execution lands objects up to ~2 cm from where they were planned, and an object whose
/// centre is over the edge falls. At most half the support's inradius
/// ([`ContactPolygon::inset`]).
pub const SUPPORT_INSET_M: f64 = 0.03;

fn frame(model: &Model, constraint: &str, name: &str) -> Result<AttachedFrame, ConstraintError> {
    let id = model
        .frame_id(name)
        .ok_or_else(|| ConstraintError::UnknownFrame {
            constraint: constraint.to_owned(),
            frame: name.to_owned(),
        })?;
    Ok(AttachedFrame::new(Some(id), Se3::identity()))
}

fn polygons(
    model: &Model,
    artifact: &Artifact,
    constraint: &str,
    names: &[String],
) -> Result<Vec<ContactPolygon>, ConstraintError> {
    names
        .iter()
        .map(|n| {
            let c = artifact
                .contacts
                .iter()
                .find(|c| &c.name == n)
                .ok_or_else(|| ConstraintError::UnknownContact {
                    constraint: constraint.to_owned(),
                    contact: n.clone(),
                })?;
            let f = model
                .frame_id(&c.link)
                .ok_or_else(|| ConstraintError::UnknownFrame {
                    constraint: constraint.to_owned(),
                    frame: c.link.clone(),
                })?;
            ContactPolygon::new(&c.name, f, &c.points)
        })
        .collect()
}

fn contact_pairs(
    model: &Model,
    artifact: &Artifact,
    constraint: &str,
    object: &[String],
    environment: &[String],
) -> Result<ContactPairs, ConstraintError> {
    let o = polygons(model, artifact, constraint, object)?;
    let e: Vec<ContactPolygon> = polygons(model, artifact, constraint, environment)?
        .iter()
        .map(|p| p.inset(SUPPORT_INSET_M))
        .collect();
    if o.is_empty() || e.is_empty() {
        return Err(ConstraintError::Empty {
            constraint: constraint.to_owned(),
            what: "contact polygons",
        });
    }
    Ok(ContactPairs::new(o, e))
}

fn feet_frames(
    model: &Model,
    constraint: &str,
    feet: &[String],
) -> Result<Vec<AttachedFrame>, ConstraintError> {
    feet.iter().map(|f| frame(model, constraint, f)).collect()
}

/// The constraint defined by `def`, for `model` (whose frames include the grippers and
/// handles of `artifact`).
pub fn constraint_from_definition(
    model: &Model,
    artifact: &Artifact,
    def: &ConstraintDef,
) -> Result<Constraint, ConstraintError> {
    let name = def.name.as_str();
    Ok(match &def.kind {
        ConstraintKind::Grasp {
            gripper,
            handle,
            mask,
        } => Constraint::new(Arc::new(RelativeTransformation::new(
            name,
            model,
            frame(model, name, gripper)?,
            frame(model, name, handle)?,
            *mask,
        ))),
        ConstraintKind::GraspComplement {
            gripper,
            handle,
            mask,
        } => Constraint::parametric(Arc::new(RelativeTransformation::new(
            name,
            model,
            frame(model, name, gripper)?,
            frame(model, name, handle)?,
            *mask,
        ))),
        ConstraintKind::Pregrasp {
            gripper,
            handle,
            mask,
            clearance_m,
        } => {
            let h = frame(model, name, handle)?;
            let moved = AttachedFrame::new(
                h.frame(),
                Se3::from_translation(Vector3::new(-clearance_m, 0.0, 0.0)),
            );
            Constraint::new(Arc::new(RelativeTransformation::new(
                name,
                model,
                frame(model, name, gripper)?,
                moved,
                *mask,
            )))
        }
        ConstraintKind::Placement {
            object_contacts,
            environment_contacts,
            margin_m,
            ..
        } => {
            let pairs =
                contact_pairs(model, artifact, name, object_contacts, environment_contacts)?;
            Constraint::new(Arc::new(Placement::new(name, model, pairs, *margin_m)))
        }
        ConstraintKind::Preplacement {
            object_contacts,
            environment_contacts,
            margin_m,
            distance_m,
            ..
        } => {
            let pairs =
                contact_pairs(model, artifact, name, object_contacts, environment_contacts)?;
            Constraint::new(Arc::new(Placement::new(
                name,
                model,
                pairs,
                margin_m + distance_m,
            )))
        }
        ConstraintKind::PlacementComplement {
            object_contacts,
            environment_contacts,
            ..
        } => {
            let pairs =
                contact_pairs(model, artifact, name, object_contacts, environment_contacts)?;
            Constraint::parametric(Arc::new(PlacementComplement::new(name, model, pairs)))
        }
        ConstraintKind::LockedJoint { joint } => {
            let id = model
                .joint_id(joint)
                .ok_or_else(|| ConstraintError::UnknownJoint {
                    constraint: name.to_owned(),
                    joint: joint.clone(),
                })?;
            Constraint::parametric(Arc::new(LockedJoint::new(name, model, id)?))
        }
        ConstraintKind::BalanceCom { robot, feet } => {
            let body = model
                .body_id(robot)
                .ok_or_else(|| ConstraintError::UnknownBody {
                    constraint: name.to_owned(),
                    body: robot.clone(),
                })?;
            Constraint::new(Arc::new(ComBetweenFeet::new(
                name,
                model,
                body,
                feet_frames(model, name, feet)?,
            )?))
        }
        ConstraintKind::BalanceFeet { feet, .. } => Constraint::parametric(Arc::new(
            WorldPoses::new(name, model, feet_frames(model, name, feet)?),
        )),
    })
}
