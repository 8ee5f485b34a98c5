//! [`to_artifact`], [`artifact_json`], [`write_artifact`]: the compiled task as the
//! runtime's artifact document.
//!
//! Self-contained: every URDF given as a file is read and embedded as text
//! ([`UrdfSource::Text`]), SRDFs are already text; the sha256 of each embedded text is
//! recorded and checked by the runtime on load. The collision meshes the URDFs use are
//! embedded too (base64, with their sha256), so the artifact runs without the packages.
//! Deterministic: lists follow the task's declaration order and the factory's
//! creation order, and JSON maps keep insertion order.

use std::path::{Path, PathBuf};

use agimus_runtime::artifact::{
    model_hashes, Artifact, ConfigurationDef, ConstraintDef, ConstraintKind, ContactDef,
    ControllerDef, EndCondition, GripperDef, HandleDef, JointBoundsDef, LevelSetDef,
    LockedJointDef, MeshDef, ObjectDef, PlannerDef, ProblemDef, Reference, RuleStatistics,
    RuleVerdictCount, StateDef, TaskDef, TaskKind, TransitionDef, WaypointDef, FORMAT_VERSION,
};
use agimus_runtime::model::UrdfSource;

use super::{Compiled, EmitError};
use crate::controllers::{ControllerSettings, TaskSpec};
use crate::factory::{
    FactoryConstraint, Graph, PoolRange, StateId, StateKind, TransitionId, NO_HANDLE,
};
use crate::ir::{ContactIr, HandleIr, TaskIr};

/// What [`write_artifact`] writes besides `artifact.json`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EmitOptions {
    /// Also write `graph.dot`.
    pub dot: bool,
    /// Also write `graph.svg`.
    pub svg: bool,
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions {
            dot: true,
            svg: true,
        }
    }
}

/// The files [`write_artifact`] wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WrittenFiles {
    /// `<dir>/artifact.json`.
    pub artifact: PathBuf,
    /// `<dir>/graph.dot`, if written.
    pub dot: Option<PathBuf>,
    /// `<dir>/graph.svg`, if written.
    pub svg: Option<PathBuf>,
}

fn normal(points: &[[f64; 3]]) -> [f64; 3] {
    if points.len() < 3 {
        return [0.0, 0.0, 0.0];
    }
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let (u, v) = (sub(points[1], points[0]), sub(points[2], points[1]));
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if len == 0.0 {
        n
    } else {
        [n[0] / len, n[1] / len, n[2] / len]
    }
}

fn contact_def(c: &ContactIr) -> ContactDef {
    ContactDef {
        name: c.name.clone(),
        owner: c.owner.clone(),
        link: c.link.clone(),
        points: c.points.clone(),
        normal: normal(&c.points),
    }
}

fn names(graph: &Graph, range: PoolRange) -> Vec<String> {
    graph
        .constraint_list(range)
        .iter()
        .map(|&c| graph.constraints.name(c).to_owned())
        .collect()
}

fn constraint_kind(task: &TaskIr, kind: FactoryConstraint) -> ConstraintKind {
    let object_contacts = |o: usize| {
        task.objects[o]
            .contacts
            .iter()
            .map(|c| c.name.clone())
            .collect()
    };
    let env_contacts = || {
        task.environment_contacts
            .iter()
            .map(|c| c.name.clone())
            .collect()
    };
    match kind {
        FactoryConstraint::Grasp(g, h) => ConstraintKind::Grasp {
            gripper: task.grippers[g.index()].name.clone(),
            handle: task.handles[h.index()].name.clone(),
            mask: task.handles[h.index()].mask,
        },
        FactoryConstraint::GraspComplement(g, h) => ConstraintKind::GraspComplement {
            gripper: task.grippers[g.index()].name.clone(),
            handle: task.handles[h.index()].name.clone(),
            mask: task.handles[h.index()].mask.map(|m| !m),
        },
        FactoryConstraint::Pregrasp(g, h) => ConstraintKind::Pregrasp {
            gripper: task.grippers[g.index()].name.clone(),
            handle: task.handles[h.index()].name.clone(),
            mask: task.handles[h.index()].mask,
            clearance_m: task.grippers[g.index()].clearance + task.handles[h.index()].clearance,
        },
        FactoryConstraint::Placement(o) => ConstraintKind::Placement {
            object: task.objects[o.index()].name.clone(),
            object_contacts: object_contacts(o.index()),
            environment_contacts: env_contacts(),
            margin_m: task.settings.placement_margin,
        },
        FactoryConstraint::PlacementComplement(o) => ConstraintKind::PlacementComplement {
            object: task.objects[o.index()].name.clone(),
            object_contacts: object_contacts(o.index()),
            environment_contacts: env_contacts(),
        },
        FactoryConstraint::Preplacement(o) => ConstraintKind::Preplacement {
            object: task.objects[o.index()].name.clone(),
            object_contacts: object_contacts(o.index()),
            environment_contacts: env_contacts(),
            margin_m: task.settings.placement_margin,
            distance_m: task.settings.preplacement_distance,
        },
        FactoryConstraint::LockedRoot(o) => ConstraintKind::LockedJoint {
            joint: format!("{}/root_joint", task.objects[o.index()].name),
        },
        FactoryConstraint::BalanceCom(b) => ConstraintKind::BalanceCom {
            robot: task.balance[b as usize].robot.clone(),
            feet: task.balance[b as usize].feet.clone(),
        },
        FactoryConstraint::BalanceFeet(b) => ConstraintKind::BalanceFeet {
            robot: task.balance[b as usize].robot.clone(),
            feet: task.balance[b as usize].feet.clone(),
        },
    }
}

fn robots(task: &TaskIr) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in task
        .grippers
        .iter()
        .map(|g| &g.robot)
        .chain(task.balance.iter().map(|b| &b.robot))
    {
        if !out.contains(r) {
            out.push(r.clone());
        }
    }
    out
}

/// The artifact task of a [`TaskSpec`].
/// The pose of gripper `g` relative to `relative_to` (the handle `h`, or the gripper holding
/// its object), on the handle's mask: the task of holding, approaching and leaving `h`.
fn gripper_on_handle(g: &str, h: &HandleIr, relative_to: String) -> TaskKind {
    TaskKind::RelativePose {
        frame: g.to_owned(),
        relative_to,
        mask: h.mask,
        gripper: g.to_owned(),
        handle: h.name.clone(),
    }
}

pub(crate) fn task_def(task: &TaskIr, s: &ControllerSettings, spec: TaskSpec) -> TaskDef {
    let path_end = EndCondition::PathEnd {
        error_threshold: s.error_threshold,
        timeout_s: s.timeout_s,
    };
    let servo_end = EndCondition::PathEnd {
        error_threshold: s.servo_threshold,
        timeout_s: s.timeout_s,
    };
    match spec {
        TaskSpec::CenterOfMass { balance } => {
            let b = &task.balance[balance as usize];
            TaskDef {
                name: format!("{} com", b.robot),
                task: TaskKind::CenterOfMass {
                    robot: b.robot.clone(),
                    feet: b.feet.clone(),
                },
                gain: s.balance_gain,
                end: EndCondition::Persistent,
                reference: Reference::PlannedPath,
            }
        }
        TaskSpec::FootPose { balance, foot } => {
            let b = &task.balance[balance as usize];
            TaskDef {
                name: format!("{} fixed", b.feet[foot as usize]),
                task: TaskKind::FootPose {
                    robot: b.robot.clone(),
                    foot: b.feet[foot as usize].clone(),
                },
                gain: s.balance_gain,
                end: EndCondition::Persistent,
                reference: Reference::SegmentStart,
            }
        }
        TaskSpec::HoldGrasp {
            gripper,
            handle,
            relative_to,
        } => {
            let g = &task.grippers[gripper.index()].name;
            let h = &task.handles[handle.index()];
            let (name, relative) = match relative_to {
                None => (format!("{g} holds {}", h.name), h.name.clone()),
                Some(other) => {
                    let o = &task.grippers[other.index()].name;
                    (format!("{g} holds {} relative to {o}", h.name), o.clone())
                }
            };
            TaskDef {
                name,
                task: gripper_on_handle(g, h, relative),
                gain: s.grasp_gain,
                end: EndCondition::Persistent,
                reference: Reference::PlannedPath,
            }
        }
        TaskSpec::Approach { gripper, handle } => {
            let g = &task.grippers[gripper.index()].name;
            let h = &task.handles[handle.index()];
            TaskDef {
                name: format!("{g} approaches {}", h.name),
                task: gripper_on_handle(g, h, h.name.clone()),
                gain: s.servo_gain,
                end: servo_end,
                reference: Reference::Measured,
            }
        }
        TaskSpec::Retreat { gripper, handle } => {
            let g = &task.grippers[gripper.index()].name;
            let h = &task.handles[handle.index()];
            TaskDef {
                name: format!("{g} retreats from {}", h.name),
                task: gripper_on_handle(g, h, h.name.clone()),
                gain: s.grasp_gain,
                end: path_end,
                reference: Reference::PlannedPath,
            }
        }
        TaskSpec::ObjectPose { gripper, handle } => {
            let h = &task.handles[handle.index()];
            TaskDef {
                name: format!("{} pose", h.object),
                task: TaskKind::ObjectPose {
                    object: h.object.clone(),
                    gripper: task.grippers[gripper.index()].name.clone(),
                    mask: [true; 6],
                },
                gain: s.servo_gain,
                end: servo_end,
                reference: Reference::Measured,
            }
        }
        TaskSpec::GripperClose { gripper, handle } => {
            let g = &task.grippers[gripper.index()];
            let h = &task.handles[handle.index()].name;
            TaskDef {
                name: format!("{} closes on {h}", g.name),
                task: TaskKind::GripperClose {
                    gripper: g.name.clone(),
                    handle: h.clone(),
                    joints: g.joints.clone(),
                },
                gain: s.gripper_gain,
                end: EndCondition::Contact {
                    force_threshold_n: s.contact_force_n,
                    timeout_s: s.timeout_s,
                },
                reference: Reference::Force {
                    force_n: s.contact_force_n,
                    speed: s.gripper_speed,
                },
            }
        }
        TaskSpec::GripperOpen { gripper, handle } => {
            let g = &task.grippers[gripper.index()];
            let h = &task.handles[handle.index()];
            TaskDef {
                name: format!("{} releases {}", g.name, h.name),
                task: TaskKind::GripperOpen {
                    gripper: g.name.clone(),
                    handle: h.name.clone(),
                    joints: g.joints.clone(),
                    object: h.object.clone(),
                },
                gain: s.gripper_gain,
                end: EndCondition::ContactBreak {
                    force_threshold_n: s.release_force_n,
                    timeout_s: s.timeout_s,
                },
                reference: Reference::Force {
                    force_n: 0.0,
                    speed: s.gripper_speed,
                },
            }
        }
        TaskSpec::ContactNormal {
            gripper,
            handle,
            away,
        } => {
            let h = &task.handles[handle.index()];
            TaskDef {
                name: format!("{} {}", h.object, if away { "lift" } else { "lower" }),
                task: TaskKind::ContactNormal {
                    object: h.object.clone(),
                    gripper: task.grippers[gripper.index()].name.clone(),
                    environment_contacts: task
                        .environment_contacts
                        .iter()
                        .map(|c| c.name.clone())
                        .collect(),
                    distance_m: task.settings.preplacement_distance,
                    away,
                },
                gain: s.contact_normal_gain,
                end: EndCondition::Persistent,
                reference: Reference::PlannedPath,
            }
        }
        TaskSpec::Posture => TaskDef {
            name: "posture".to_owned(),
            task: TaskKind::Posture {
                robots: robots(task),
            },
            gain: s.posture_gain,
            end: path_end,
            reference: Reference::PlannedPath,
        },
    }
}

/// The controller definition (gains, ends, references expanded) of a transition, if it
/// has a controller.
pub fn controller_def_of(compiled: &Compiled, t: TransitionId) -> Option<ControllerDef> {
    let c = compiled.controllers.of_transition(t)?;
    let name = compiled.graph.transition_name(t).to_owned();
    Some(ControllerDef {
        name: name.clone(),
        transition: name,
        step: c.step,
        levels: compiled
            .controllers
            .levels_of(c)
            .map(|level| {
                level
                    .iter()
                    .map(|&spec| task_def(&compiled.task, &compiled.options.controllers, spec))
                    .collect()
            })
            .collect(),
    })
}

fn state_def(compiled: &Compiled, id: StateId) -> StateDef {
    let g = &compiled.graph;
    let task = &compiled.task;
    let s = g.state(id);
    StateDef {
        name: g.state_name(id).to_owned(),
        grasps: g
            .state_grasps(id)
            .iter()
            .map(|&h| (h != NO_HANDLE).then(|| task.handles[h as usize].name.clone()))
            .collect(),
        constraints: names(g, s.constraints),
        is_waypoint: matches!(s.kind, StateKind::Waypoint { .. }),
        waypoint: match s.kind {
            StateKind::Grasp => None,
            StateKind::Waypoint { transition, kind } => Some(WaypointDef {
                transition: g.transition_name(transition).to_owned(),
                kind,
            }),
        },
    }
}

fn transition_def(compiled: &Compiled, id: TransitionId) -> TransitionDef {
    let g = &compiled.graph;
    let task = &compiled.task;
    let t = g.transition(id);
    TransitionDef {
        name: g.transition_name(id).to_owned(),
        kind: t.kind,
        from: g.state_name(t.from).to_owned(),
        to: g.state_name(t.to).to_owned(),
        weight: i32::from(t.weight),
        containing_state: g.state_name(t.containing).to_owned(),
        short: t.short,
        waypoints: g
            .sub_transitions(id)
            .iter()
            .map(|&s| g.transition_name(s).to_owned())
            .collect(),
        path_constraints: names(g, t.path_constraints),
        level_set: t.level_set.map(|(c, p)| LevelSetDef {
            condition: names(g, c),
            parameter: names(g, p),
        }),
        gripper: t
            .grasp
            .map(|(gr, _)| task.grippers[gr.index()].name.clone()),
        handle: t.grasp.map(|(_, h)| task.handles[h.index()].name.clone()),
        controller: compiled
            .controllers
            .of_transition(id)
            .map(|_| g.transition_name(id).to_owned()),
    }
}

fn configuration(c: &crate::ir::ConfigurationIr) -> ConfigurationDef {
    ConfigurationDef {
        joints: c.joints.clone(),
        poses: c.poses.clone(),
    }
}

/// Builds the artifact of a compiled task, reading the URDF files to embed them.
pub fn to_artifact(compiled: &Compiled) -> Result<Artifact, EmitError> {
    let task = &compiled.task;
    let g = &compiled.graph;
    let mut system = task.system.clone();
    for body in &mut system.bodies {
        if let UrdfSource::File(path) = &body.urdf {
            let text =
                agimus_runtime::files::read_text(path, agimus_runtime::files::InputKind::Model)
                    .map_err(|source| EmitError::ReadModel {
                        body: body.name.clone(),
                        path: path.clone(),
                        source,
                    })?;
            body.urdf = UrdfSource::Text(text);
        }
    }
    let model_hashes = model_hashes(&system);
    let mut meshes = Vec::with_capacity(task.meshes.len());
    for m in &task.meshes {
        let bytes =
            agimus_runtime::files::read_bytes(&m.path, agimus_runtime::files::InputKind::Mesh)
                .map_err(|source| EmitError::ReadModel {
                    body: m.body.clone(),
                    path: m.path.clone(),
                    source,
                })?;
        meshes.push(MeshDef::new(&m.body, &m.uri, &bytes));
    }
    let summary = &compiled.summary;
    Ok(Artifact {
        format_version: FORMAT_VERSION,
        name: task.name.clone(),
        system,
        model_hashes,
        meshes,
        convex_parts: task.convex_parts.clone(),
        locked_joints: task
            .locked_joints
            .iter()
            .map(|(joint, value)| LockedJointDef {
                joint: joint.clone(),
                value: *value,
            })
            .collect(),
        joint_bounds: task
            .joint_bounds
            .iter()
            .map(|(joint, lower, upper)| JointBoundsDef {
                joint: joint.clone(),
                lower: *lower,
                upper: *upper,
            })
            .collect(),
        planner: PlannerDef {
            error_threshold: task.planner.error_threshold,
            max_projection_iterations: task.planner.max_projection_iterations,
            max_iterations: task.planner.max_iterations,
            path_projection_step: task.planner.path_projection_step,
            state_guidance: task.planner.state_guidance,
            sequence_walk: task.planner.sequence_walk,
        },
        grippers: task
            .grippers
            .iter()
            .map(|gr| GripperDef {
                name: gr.name.clone(),
                robot: gr.robot.clone(),
                link: gr.link.clone(),
                placement: gr.placement,
                clearance_m: gr.clearance,
                joints: gr.joints.clone(),
            })
            .collect(),
        handles: task
            .handles
            .iter()
            .map(|h| HandleDef {
                name: h.name.clone(),
                object: h.object.clone(),
                link: h.link.clone(),
                placement: h.placement,
                clearance_m: h.clearance,
                mask: h.mask,
            })
            .collect(),
        objects: task
            .objects
            .iter()
            .map(|o| ObjectDef {
                name: o.name.clone(),
                handles: o
                    .handles
                    .iter()
                    .map(|&i| task.handles[i].name.clone())
                    .collect(),
                contacts: o.contacts.iter().map(|c| c.name.clone()).collect(),
                physics: o.physics.clone(),
            })
            .collect(),
        contacts: task
            .objects
            .iter()
            .flat_map(|o| o.contacts.iter())
            .chain(task.environment_contacts.iter())
            .map(contact_def)
            .collect(),
        constraints: g
            .constraints
            .iter()
            .map(|(id, kind)| ConstraintDef {
                name: g.constraints.name(id).to_owned(),
                kind: constraint_kind(task, kind),
            })
            .collect(),
        states: (0..g.states.len())
            .map(|i| state_def(compiled, StateId(i as u32)))
            .collect(),
        transitions: (0..g.transitions.len())
            .map(|i| transition_def(compiled, TransitionId(i as u32)))
            .collect(),
        controllers: (0..g.transitions.len())
            .filter_map(|i| controller_def_of(compiled, TransitionId(i as u32)))
            .collect(),
        problem: ProblemDef {
            initial: configuration(&task.problem.initial),
            goal: configuration(&task.problem.goal),
            initial_state: compiled.initial_state.map(|s| g.state_name(s).to_owned()),
            goal_state: compiled.goal_state.map(|s| g.state_name(s).to_owned()),
        },
        rule_statistics: RuleStatistics {
            vectors_considered: summary.vectors_considered,
            vectors_kept: summary.grasp_states,
            rules: summary
                .rules
                .iter()
                .map(|r| RuleVerdictCount {
                    rule: r.rule,
                    allow: r.allow,
                    decided: r.decided,
                })
                .collect(),
            refused_no_rule_applies: summary.refused_no_rule_applies,
            refused_possible_grasps: summary.refused_possible_grasps,
        },
        pruning: compiled.pruning.clone(),
    })
}

/// The artifact as pretty JSON (with a final newline).
pub fn artifact_json(artifact: &Artifact) -> Result<String, EmitError> {
    let mut text =
        serde_json::to_string_pretty(artifact).map_err(|source| EmitError::Json { source })?;
    text.push('\n');
    Ok(text)
}

fn write(path: PathBuf, text: &str) -> Result<PathBuf, EmitError> {
    agimus_runtime::files::write_atomic(&path, text.as_bytes()).map_err(|source| {
        EmitError::Write {
            path: path.clone(),
            source,
        }
    })?;
    Ok(path)
}

/// Writes `artifact.json` (and `graph.dot` / `graph.svg` as `options` ask) into `dir`,
/// creating it if needed.
pub fn write_artifact(
    compiled: &Compiled,
    dir: &Path,
    options: &EmitOptions,
) -> Result<WrittenFiles, EmitError> {
    std::fs::create_dir_all(dir).map_err(|source| EmitError::Write {
        path: dir.to_owned(),
        source,
    })?;
    let artifact = to_artifact(compiled)?;
    let artifact = write(dir.join("artifact.json"), &artifact_json(&artifact)?)?;
    let dot = if options.dot {
        Some(write(dir.join("graph.dot"), &super::to_dot(compiled))?)
    } else {
        None
    };
    let svg = if options.svg {
        Some(write(dir.join("graph.svg"), &super::to_svg(compiled))?)
    } else {
        None
    };
    Ok(WrittenFiles { artifact, dot, svg })
}
