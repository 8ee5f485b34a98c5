//! [`Controller::from_definition`]: instantiate the controller definition of a transition
//! (from the compiled artifact) over a model.
//!
//! Mapping of the artifact's task kinds:
//! - `CenterOfMass { robot, feet }` → [`CenterOfMassTask`] on the robot's (x, y), with the
//!   support polygon of the feet soles at the segment start;
//! - `FootPose { foot }` → [`RelativePoseTask`] of the foot frame in the world (6 rows);
//! - `RelativePose { frame, relative_to, mask }` → [`RelativePoseTask`] of `frame` in
//!   `relative_to`;
//! - `GripperClose` / `GripperOpen { joints }` → [`PostureTask`] on the finger joints whose
//!   reference moves at the reference's `speed` toward the lower (closing) or upper (opening)
//!   joint limit until the contact event; `GripperOpen` records `X_GO` (object root in the
//!   gripper) at separation;
//! - `ContactNormal { environment_contacts, distance_m, away }` →
//!   [`TranslationAlongAxisTask`] of the gripper frame along the world normal of the first
//!   support polygon; it tracks the planned path, or goes to `±distance_m` from its start
//!   with another reference;
//! - `ObjectPose { object, mask }` → [`RelativePoseTask`] of the object's root frame in the
//!   world; the object is held, so it moves through its carrier (an attachment, set by the
//!   caller);
//! - `Posture { robots }` → [`PostureTask`] on every joint of those robots but their roots and
//!   the finger joints of the artifact's grippers.
//!
//! Reference sources: `PlannedPath`, `SegmentStart` and `Measured` (→ `MeasuredPath`) map one
//! to one; `Force` drives the
//! finger joints (see [`ReferenceSource::Finger`]). Names are qualified `<body>/<name>`; a
//! frame given unqualified is also looked up under the task's robot.

use nalgebra::Vector3;

use crate::artifact::{Artifact, ControllerDef, Reference, TaskKind};
use crate::model::{FrameId, JointId, Model};

use super::{
    CenterOfMassTask, ControlError, Controller, ControllerSettings, PostureTask, ReferenceSource,
    RelativePoseTask, StackTask, Task, TranslationAlongAxisTask,
};

fn frame(model: &Model, name: &str, owner: Option<&str>) -> Result<FrameId, ControlError> {
    model
        .frame_id(name)
        .or_else(|| owner.and_then(|o| model.frame_id(&format!("{o}/{name}"))))
        .ok_or_else(|| ControlError::UnknownFrame {
            name: name.to_owned(),
        })
}

fn joint(model: &Model, name: &str) -> Result<JointId, ControlError> {
    model
        .joint_id(name)
        .ok_or_else(|| ControlError::UnknownJoint {
            name: name.to_owned(),
        })
}

/// The frame of an object's root joint (`<object>/root_joint`, a free-flyer).
fn object_root_frame(model: &Model, object: &str) -> Result<FrameId, ControlError> {
    let name = format!("{object}/root_joint");
    let root = model
        .joint_id(&name)
        .ok_or(ControlError::UnknownJoint { name })?;
    Ok(model.joint(root).child_link)
}

impl Controller {
    /// Builds the controller of `definition`, resolving its names in `model` and, for
    /// grippers, objects and contact surfaces, in `artifact`.
    pub fn from_definition(
        definition: &ControllerDef,
        artifact: &Artifact,
        model: &Model,
        settings: ControllerSettings,
    ) -> Result<Controller, ControlError> {
        let nv = model.nv();
        let fingers: Vec<JointId> = artifact
            .grippers
            .iter()
            .flat_map(|g| &g.joints)
            .filter_map(|j| model.joint_id(j))
            .collect();
        let mut grippers: Vec<String> = Vec::new();
        let mut feet_of_com = Vec::new();
        let mut record = Vec::new();
        let mut levels = Vec::with_capacity(definition.levels.len());
        for level in &definition.levels {
            let mut tasks = Vec::with_capacity(level.len());
            for def in level {
                let mut source = match &def.reference {
                    Reference::PlannedPath => ReferenceSource::PlannedPath,
                    Reference::Measured => ReferenceSource::MeasuredPath,
                    Reference::SegmentStart => ReferenceSource::SegmentStart,
                    Reference::Force { .. } => ReferenceSource::SegmentStart,
                };
                let mut recorded = None;
                let task = match &def.task {
                    TaskKind::CenterOfMass { robot, feet } => {
                        let body =
                            model
                                .body_id(robot)
                                .ok_or_else(|| ControlError::UnknownBody {
                                    name: robot.clone(),
                                })?;
                        let feet = feet
                            .iter()
                            .map(|f| frame(model, f, Some(robot)))
                            .collect::<Result<Vec<_>, _>>()?;
                        feet_of_com.push(feet);
                        Task::CenterOfMass(CenterOfMassTask::new(
                            Some(body),
                            [true, true, false],
                            nv,
                        ))
                    }
                    TaskKind::FootPose { robot, foot } => {
                        let f = frame(model, foot, Some(robot))?;
                        Task::RelativePose(RelativePoseTask::new(f, None, [true; 6], nv))
                    }
                    TaskKind::RelativePose {
                        frame: a,
                        relative_to,
                        mask,
                        ..
                    } => {
                        let fa = frame(model, a, None)?;
                        let fb = frame(model, relative_to, None)?;
                        Task::RelativePose(RelativePoseTask::new(fa, Some(fb), *mask, nv))
                    }
                    TaskKind::ObjectPose { object, mask, .. } => {
                        let root = object_root_frame(model, object)?;
                        Task::RelativePose(RelativePoseTask::new(root, None, *mask, nv))
                    }
                    TaskKind::GripperClose {
                        gripper, joints, ..
                    }
                    | TaskKind::GripperOpen {
                        gripper, joints, ..
                    } => {
                        let closing = matches!(def.task, TaskKind::GripperClose { .. });
                        let ids = joints
                            .iter()
                            .map(|j| joint(model, j))
                            .collect::<Result<Vec<_>, _>>()?;
                        let index = match grippers.iter().position(|g| g == gripper) {
                            Some(i) => i,
                            None => {
                                grippers.push(gripper.clone());
                                grippers.len() - 1
                            }
                        };
                        let speed = match def.reference {
                            Reference::Force { speed, .. } => speed,
                            _ => 0.0,
                        };
                        source = ReferenceSource::Finger {
                            gripper: index,
                            closing,
                            speed,
                        };
                        if let TaskKind::GripperOpen { object, .. } = &def.task {
                            let g = frame(model, gripper, None)?;
                            recorded = Some((g, object_root_frame(model, object)?));
                        }
                        Task::Posture(PostureTask::new(model, &ids))
                    }
                    TaskKind::ContactNormal {
                        gripper,
                        environment_contacts,
                        distance_m,
                        away,
                        ..
                    } => {
                        let g = frame(model, gripper, None)?;
                        let first = environment_contacts.first().ok_or_else(|| {
                            ControlError::UnknownContact {
                                name: String::new(),
                            }
                        })?;
                        let contact = artifact
                            .contacts
                            .iter()
                            .find(|c| &c.name == first)
                            .ok_or_else(|| ControlError::UnknownContact {
                                name: first.clone(),
                            })?;
                        // The support's normal in the world, at the model's neutral placement
                        // of its link (environment contacts do not move during a segment).
                        let link = frame(model, &contact.link, None)?;
                        let mut data = crate::model::Data::new(model);
                        crate::model::forward_kinematics(
                            model,
                            &mut data,
                            model.neutral().as_slice(),
                        );
                        let x = crate::model::frame_placement(model, &mut data, link);
                        let n = x.act_vector(&Vector3::from(contact.normal));
                        if source != ReferenceSource::PlannedPath {
                            source = ReferenceSource::Displacement {
                                target_m: if *away { *distance_m } else { -*distance_m },
                            };
                        }
                        Task::TranslationAlongAxis(TranslationAlongAxisTask::new(
                            g,
                            n,
                            Vector3::zeros(),
                            nv,
                        ))
                    }
                    TaskKind::Posture { robots } => {
                        let mut ids = Vec::new();
                        for r in robots {
                            let body = model
                                .body_id(r)
                                .map(|b| model.body(b))
                                .ok_or_else(|| ControlError::UnknownBody { name: r.clone() })?;
                            // Every joint of the robot but its root (free-flyer or planar)
                            // and the fingers, which the gripper tasks drive.
                            for i in body.joints.clone() {
                                let id = JointId::new(i);
                                if Some(id) != body.root_joint && !fingers.contains(&id) {
                                    ids.push(id);
                                }
                            }
                        }
                        Task::Posture(PostureTask::new(model, &ids))
                    }
                };
                record.push(recorded);
                tasks.push(StackTask {
                    name: def.name.clone(),
                    task,
                    gain_per_s: def.gain,
                    end: def.end.clone(),
                    reference: source,
                });
            }
            levels.push(tasks);
        }
        Controller::new(
            &definition.name,
            levels,
            grippers,
            feet_of_com,
            record,
            model,
            settings,
        )
    }
}
