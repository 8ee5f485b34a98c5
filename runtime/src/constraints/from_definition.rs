//! [`from_definition`]: the constraint an artifact's [`ConstraintDef`] describes, built on the
//! system [`Model`].
//!
//! Mapping (see [`ConstraintKind`] for the definitions):
//! - `Grasp` → [`RelativeTransformation`] gripper G → handle H, the mask's rows, rhs 0;
//! - `GraspComplement` → the same with the complement's rows, parametric;
//! - `Pregrasp` → the same with the handle moved back along its x axis by the clearance,
//!   `X_HH' = translation(-clearance_m, 0, 0)`, rhs 0;
//! - `Placement` / `Preplacement` → [`Placement`] with gap `margin_m` / `margin_m +
//!   distance_m`, rhs 0; `PlacementComplement` → [`PlacementComplement`], parametric;
//! - `LockedJoint` → [`LockedJoint`], parametric;
//! - `BalanceCom` → [`ComBetweenFeet`], rhs 0; `BalanceFeet` → [`WorldPoses`] of the feet,
//!   parametric (the feet poses of the configuration the rhs is taken from).
//!
//! Contact names resolve through the artifact's contact list ([`ContactDef`]); the
//! environment's polygons (the supports) are inset by `support_inset_m` (m), the margin the
//! planner keeps from support edges. This is the one builder of constraints from
//! definitions: the planner, the tests and the benches all build through it.

use std::sync::Arc;

use nalgebra::Vector3;

use super::{
    AttachedFrame, ComBetweenFeet, Constraint, ConstraintError, ConstraintSet, ContactPairs,
    ContactPolygon, LockedJoint, Placement, PlacementComplement, RelativeTransformation,
    WorldPoses,
};
use crate::artifact::{ConstraintDef, ConstraintKind, ContactDef};
use crate::math::Se3;
use crate::model::Model;

/// Builds the constraint of `def` on `model`; `contacts` are the artifact's contact surfaces,
/// the supports among them inset by `support_inset_m` (m).
pub fn from_definition(
    model: &Model,
    contacts: &[ContactDef],
    def: &ConstraintDef,
    support_inset_m: f64,
) -> Result<Constraint, ConstraintError> {
    let name = def.name.as_str();
    let frame = |f: &str| -> Result<AttachedFrame, ConstraintError> {
        let id = model
            .frame_id(f)
            .ok_or_else(|| ConstraintError::UnknownFrame {
                constraint: name.to_owned(),
                frame: f.to_owned(),
            })?;
        Ok(AttachedFrame::new(Some(id), Se3::identity()))
    };
    let length = |parameter: &'static str, value_m: f64| {
        if value_m.is_finite() && value_m >= 0.0 {
            Ok(value_m)
        } else {
            Err(ConstraintError::InvalidLength {
                constraint: name.to_owned(),
                parameter,
                value_m,
            })
        }
    };
    let pairs = |object: &[String], environment: &[String]| {
        contact_pairs(model, contacts, name, object, environment, support_inset_m)
    };
    let body = |b: &str| {
        model
            .body_id(b)
            .ok_or_else(|| ConstraintError::UnknownBody {
                constraint: name.to_owned(),
                body: b.to_owned(),
            })
    };
    let grasp = |gripper: &str, handle: AttachedFrame, mask: [bool; 6]| {
        if !mask.iter().any(|&m| m) {
            return Err(ConstraintError::Empty {
                constraint: name.to_owned(),
                what: "mask rows",
            });
        }
        Ok(Arc::new(RelativeTransformation::new(
            name,
            model,
            frame(gripper)?,
            handle,
            mask,
        )))
    };
    Ok(match &def.kind {
        ConstraintKind::Grasp {
            gripper,
            handle,
            mask,
        } => Constraint::new(grasp(gripper, frame(handle)?, *mask)?),
        ConstraintKind::GraspComplement {
            gripper,
            handle,
            mask,
        } => Constraint::parametric(grasp(gripper, frame(handle)?, *mask)?),
        ConstraintKind::Pregrasp {
            gripper,
            handle,
            mask,
            clearance_m,
        } => {
            let c = length("clearance_m", *clearance_m)?;
            let h = frame(handle)?;
            let moved =
                AttachedFrame::new(h.frame(), Se3::from_translation(Vector3::new(-c, 0.0, 0.0)));
            Constraint::new(grasp(gripper, moved, *mask)?)
        }
        ConstraintKind::Placement {
            object_contacts,
            environment_contacts,
            margin_m,
            ..
        } => {
            let gap = length("margin_m", *margin_m)?;
            let p = pairs(object_contacts, environment_contacts)?;
            Constraint::new(Arc::new(Placement::new(name, model, p, gap)))
        }
        ConstraintKind::Preplacement {
            object_contacts,
            environment_contacts,
            margin_m,
            distance_m,
            ..
        } => {
            let gap = length("margin_m", *margin_m)? + length("distance_m", *distance_m)?;
            let p = pairs(object_contacts, environment_contacts)?;
            Constraint::new(Arc::new(Placement::new(name, model, p, gap)))
        }
        ConstraintKind::PlacementComplement {
            object_contacts,
            environment_contacts,
            ..
        } => {
            let p = pairs(object_contacts, environment_contacts)?;
            Constraint::parametric(Arc::new(PlacementComplement::new(name, model, p)))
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
            let feet = feet
                .iter()
                .map(|f| frame(f))
                .collect::<Result<Vec<_>, _>>()?;
            Constraint::new(Arc::new(ComBetweenFeet::new(
                name,
                model,
                body(robot)?,
                feet,
            )?))
        }
        ConstraintKind::BalanceFeet { robot, feet } => {
            body(robot)?;
            if feet.is_empty() {
                return Err(ConstraintError::Empty {
                    constraint: name.to_owned(),
                    what: "feet",
                });
            }
            let feet = feet
                .iter()
                .map(|f| frame(f))
                .collect::<Result<Vec<_>, _>>()?;
            Constraint::parametric(Arc::new(WorldPoses::new(name, model, feet)))
        }
    })
}

/// A one-level set of the constraints `defs` (threshold `threshold` on the norm of the
/// stacked error), supports inset by `support_inset_m` (m).
pub fn set_from_definitions<'a>(
    model: &Model,
    contacts: &[ContactDef],
    defs: impl IntoIterator<Item = &'a ConstraintDef>,
    threshold: f64,
    support_inset_m: f64,
) -> Result<ConstraintSet, ConstraintError> {
    let mut set = ConstraintSet::new(model);
    let level = set.add_level(threshold);
    for def in defs {
        set.push(
            level,
            from_definition(model, contacts, def, support_inset_m)?,
        )?;
    }
    Ok(set)
}

fn contact_pairs(
    model: &Model,
    contacts: &[ContactDef],
    constraint: &str,
    object: &[String],
    environment: &[String],
    support_inset_m: f64,
) -> Result<ContactPairs, ConstraintError> {
    let polygons = |names: &[String], what: &'static str| {
        if names.is_empty() {
            return Err(ConstraintError::Empty {
                constraint: constraint.to_owned(),
                what,
            });
        }
        names
            .iter()
            .map(|n| {
                let def = contacts.iter().find(|c| &c.name == n).ok_or_else(|| {
                    ConstraintError::UnknownContact {
                        constraint: constraint.to_owned(),
                        contact: n.clone(),
                    }
                })?;
                let frame =
                    model
                        .frame_id(&def.link)
                        .ok_or_else(|| ConstraintError::UnknownFrame {
                            constraint: constraint.to_owned(),
                            frame: def.link.clone(),
                        })?;
                ContactPolygon::new(&def.name, frame, &def.points)
            })
            .collect::<Result<Vec<_>, _>>()
    };
    let mut supports = polygons(environment, "environment contacts")?;
    if support_inset_m > 0.0 {
        supports = supports.iter().map(|p| p.inset(support_inset_m)).collect();
    }
    Ok(ContactPairs::new(
        polygons(object, "object contacts")?,
        supports,
    ))
}
