//! `agimus model FILE [--fk CONFIG]`: print a model's joint tree, frames, limits and sizes.

use std::path::Path;

use agimus_runtime::math::Pose;
use agimus_runtime::model::{
    configuration_from_named, forward_kinematics, update_frame_placements, BodyDescription,
    BuildOptions, Data, FrameKind, JointKind, Model, RootJoint, SystemDescription, UrdfSource,
};
use serde::Serialize;

use crate::cli::{Format, ModelArgs, RootJointArg};
use crate::commands::check::load_task;
use crate::output::outln;
use crate::Failure;

#[derive(Serialize)]
struct JointRow {
    name: String,
    kind: &'static str,
    parent: Option<String>,
    idx_q: usize,
    nq: usize,
    idx_v: usize,
    nv: usize,
    lower: Vec<f64>,
    upper: Vec<f64>,
    velocity: Vec<f64>,
    mimic: Option<String>,
}

#[derive(Serialize)]
struct FrameRow {
    name: String,
    kind: &'static str,
    joint: Option<String>,
    /// World placement at the configuration of `--fk`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pose: Option<Pose>,
}

#[derive(Serialize)]
struct ModelReport {
    nq: usize,
    nv: usize,
    total_mass_kg: f64,
    bodies: Vec<String>,
    joints: Vec<JointRow>,
    frames: Vec<FrameRow>,
    #[serde(skip_serializing_if = "Option::is_none")]
    configuration: Option<(String, Vec<f64>)>,
}

fn kind_name(kind: &JointKind) -> &'static str {
    match kind {
        JointKind::Revolute { .. } => "revolute",
        JointKind::Continuous { .. } => "continuous",
        JointKind::Prismatic { .. } => "prismatic",
        JointKind::Planar => "planar",
        JointKind::FreeFlyer => "freeflyer",
        _ => "other",
    }
}

/// The configuration named by `--fk`: `neutral`, `initial`/`goal` of a task, or an SRDF
/// group state of any body.
fn named_configuration(
    model: &Model,
    name: &str,
    task: Option<&agimus_compiler::ir::TaskIr>,
) -> Result<Vec<f64>, Failure> {
    let mut q = vec![0.0; model.nq()];
    let fit = |joints: &[(String, f64)], poses: &[(String, Pose)], q: &mut [f64]| {
        configuration_from_named(model, joints, poses, q).map_err(Failure::caused_by)
    };
    match (name, task) {
        ("neutral", _) => fit(&[], &[], &mut q)?,
        ("initial", Some(t)) => fit(&t.problem.initial.joints, &t.problem.initial.poses, &mut q)?,
        ("goal", Some(t)) => fit(&t.problem.goal.joints, &t.problem.goal.poses, &mut q)?,
        _ => {
            let mut joints = Vec::new();
            let mut found = false;
            for body in model.bodies() {
                let Some(srdf) = &body.srdf else { continue };
                for state in srdf.group_states.iter().filter(|s| s.name == name) {
                    found = true;
                    for jv in &state.joints {
                        if jv.values.len() == 1 {
                            joints.push((format!("{}/{}", body.name, jv.joint), jv.values[0]));
                        }
                    }
                }
            }
            if !found {
                return Err(Failure::message(format!(
                    "unknown configuration `{name}`: use `neutral`{}, or an SRDF group state",
                    if task.is_some() {
                        ", `initial`, `goal`"
                    } else {
                        ""
                    }
                )));
            }
            fit(&joints, &[], &mut q)?;
        }
    }
    Ok(q)
}

/// Runs `agimus model`.
pub fn run(args: &ModelArgs) -> Result<(), Failure> {
    let is_task = crate::commands::artifact_input::is_task_file(&args.file);
    let (model, task) = if is_task {
        let task = load_task(&args.file, &args.input, Format::Text)?.into_inner();
        let model = Model::build_with_meshes(
            &task.system,
            &args.input.resolver(),
            &BuildOptions::default(),
            &task.mesh_store(),
        )
        .map_err(Failure::caused_by)?;
        (model, Some(task))
    } else {
        (urdf_model(&args.file, args)?, None)
    };
    let mut report = ModelReport {
        nq: model.nq(),
        nv: model.nv(),
        total_mass_kg: model.total_mass(),
        bodies: model.bodies().iter().map(|b| b.name.clone()).collect(),
        joints: model
            .joints()
            .iter()
            .map(|j| JointRow {
                name: j.name.clone(),
                kind: kind_name(&j.kind),
                parent: j.parent.map(|p| model.joint(p).name.clone()),
                idx_q: j.idx_q,
                nq: j.nq,
                idx_v: j.idx_v,
                nv: j.nv,
                lower: model.lower_limits().as_slice()[j.idx_q..j.idx_q + j.nq].to_vec(),
                upper: model.upper_limits().as_slice()[j.idx_q..j.idx_q + j.nq].to_vec(),
                velocity: model.velocity_limits().as_slice()[j.idx_v..j.idx_v + j.nv].to_vec(),
                mimic: j.mimic.map(|m| {
                    format!(
                        "{} x {} + {}",
                        m.multiplier,
                        model.joint(m.joint).name,
                        m.offset
                    )
                }),
            })
            .collect(),
        frames: model
            .frames()
            .iter()
            .map(|f| FrameRow {
                name: f.name.clone(),
                kind: match f.kind {
                    FrameKind::Link => "link",
                    FrameKind::Extra => "extra",
                    _ => "other",
                },
                joint: f.parent_joint.map(|j| model.joint(j).name.clone()),
                pose: None,
            })
            .collect(),
        configuration: None,
    };
    if let Some(name) = &args.fk {
        let q = named_configuration(&model, name, task.as_ref())?;
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q);
        update_frame_placements(&model, &mut data);
        for (row, placement) in report.frames.iter_mut().zip(&data.frame_placements) {
            row.pose = Some(placement.to_pose());
        }
        report.configuration = Some((name.clone(), q));
    }
    match args.format {
        Format::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&report)
                .map_err(|e| Failure::error("cannot write JSON", e))?
        ),
        Format::Text => print_text(&report)?,
    }
    Ok(())
}

fn urdf_model(path: &Path, args: &ModelArgs) -> Result<Model, Failure> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("robot")
        .to_string();
    let system = SystemDescription {
        bodies: vec![BodyDescription {
            name,
            urdf: UrdfSource::File(path.to_path_buf()),
            srdf: None,
            root_joint: match args.root_joint {
                RootJointArg::Fixed => RootJoint::Fixed,
                RootJointArg::Freeflyer => RootJoint::Freeflyer,
                RootJointArg::Planar => RootJoint::Planar,
            },
            base_pose: Pose::IDENTITY,
            extra_frames: Vec::new(),
            translation_bounds: None,
            collision: Default::default(),
        }],
    };
    Model::build(&system, &args.input.resolver()).map_err(Failure::caused_by)
}

fn print_text(r: &ModelReport) -> Result<(), Failure> {
    outln!(
        "nq = {}, nv = {}, mass = {:.3} kg, bodies: {}",
        r.nq,
        r.nv,
        r.total_mass_kg,
        r.bodies.join(", ")
    );
    outln!("\njoints ({}):", r.joints.len());
    for j in &r.joints {
        let limits: Vec<String> = j
            .lower
            .iter()
            .zip(&j.upper)
            .map(|(l, u)| format!("[{l:.4}, {u:.4}]"))
            .collect();
        outln!(
            "  {:<40} {:<10} q[{}..{}] v[{}..{}] {}{}",
            j.name,
            j.kind,
            j.idx_q,
            j.idx_q + j.nq,
            j.idx_v,
            j.idx_v + j.nv,
            limits.join(" "),
            j.mimic
                .as_ref()
                .map(|m| format!(" mimic {m}"))
                .unwrap_or_default()
        );
    }
    outln!("\nframes ({}):", r.frames.len());
    for f in &r.frames {
        match &f.pose {
            Some(p) => {
                outln!(
                "  {:<48} {:<5} xyz [{:.6}, {:.6}, {:.6}] quat_xyzw [{:.6}, {:.6}, {:.6}, {:.6}]",
                f.name, f.kind, p.xyz[0], p.xyz[1], p.xyz[2], p.quat_xyzw[0], p.quat_xyzw[1],
                p.quat_xyzw[2], p.quat_xyzw[3]
            )
            }
            None => outln!(
                "  {:<48} {:<5} on {}",
                f.name,
                f.kind,
                f.joint.as_deref().unwrap_or("world")
            ),
        }
    }
    Ok(())
}
