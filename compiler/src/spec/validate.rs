//! Validation: a deserialized [`TaskFile`] checked against its models and turned into the
//! [`TaskIr`], with every problem found reported as a [`Diagnostic`]. This file is the
//! driver; each construct has its file in `validate/`: the bodies and their models
//! (`bodies.rs`), the frames of grippers, handles and contacts (`frames.rs`), who may
//! hold what (`grasp_rules.rs`), the graph settings, joints, planner settings and the
//! problem. They share one [`Checker`](checker::Checker), which places each diagnostic in
//! the source.
//!
//! Checks run as far as they can: a body whose URDF cannot be read is skipped by the link
//! and joint checks (its own error is reported), an invalid item of a map is skipped (its
//! error came from deserialization), so one mistake does not cascade into many. The IR is
//! returned only when no error was found, after the system was built as `plan` and `run`
//! build it.

use std::path::{Path, PathBuf};

use super::diagnostic::{Code, Diagnostic};
use super::models::SrdfInfo;
use super::options::LoadOptions;
use super::path::DocPath;
use super::source::SourceFile;
use super::suggest::closest_names;
use super::task_file::{MimicJoints, TaskFile};
use super::tolerant::Tolerant;
use super::yaml::Node;
use crate::ir::TaskIr;
use bodies::Body;
use checker::{valid, Checker};

mod bodies;
mod checker;
mod collision;
mod frames;
mod grasp_rules;
mod handle_masks;
mod joints;
mod meshes;
mod model_files;
mod patterns;
mod physics;
mod planner;
mod problem;
mod selection;
mod settings;
mod srdf_pairs;
mod weights;

/// Validates a deserialized task file; `root` is its YAML tree (for spans), `source` its
/// text. Returns the IR when no error was found, and all diagnostics (errors and warnings).
pub fn validate(
    file: &TaskFile,
    source: &SourceFile,
    root: &Node,
    options: &LoadOptions,
) -> (Option<TaskIr>, Vec<Diagnostic>) {
    let dir = source
        .path()
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let mut c = Checker {
        source,
        root,
        dir,
        resolver: options.resolver(),
        xacro: options.xacro.clone(),
        diagnostics: Vec::new(),
    };
    let top = DocPath::root();
    // version
    match &file.version {
        None => c.report(
            Diagnostic::error(Code::MissingField, "missing required key `version`")
                .with_label("task file starts here")
                .with_help("start the file with `version: 1`"),
            &top,
        ),
        Some(Tolerant::Valid(1)) | Some(Tolerant::Invalid) => {}
        Some(Tolerant::Valid(v)) => c.report(
            Diagnostic::error(
                Code::UnsupportedVersion,
                format!("unsupported task-file version {v}"),
            )
            .with_label("unsupported")
            .with_help("this agimus reads version 1"),
            &top.key("version"),
        ),
    }
    if file.robots.is_none() {
        c.report(
            Diagnostic::error(Code::MissingField, "missing required key `robots`")
                .with_label("task file starts here")
                .with_help("declare at least one robot under `robots:`"),
            &top,
        );
    }
    let name = valid(&file.name).cloned().unwrap_or_else(|| {
        source
            .path()
            .file_stem()
            .map_or_else(|| "task".to_string(), |s| s.to_string_lossy().into_owned())
    });

    let mut bodies = bodies::read_bodies(&mut c, file);
    let frames = frames::collect(&mut c, &mut bodies);
    let (mut gripper_names, handle_names) = grasp_rules::declared_names(&bodies);
    let mut grippers = c.order_grippers(
        file.grippers.as_deref(),
        frames.grippers,
        &mut gripper_names,
    );
    grasp_rules::possible_grasps(&mut c, &bodies, &mut grippers, &handle_names);
    let (rules, rules_written_at) =
        grasp_rules::check_rules(&mut c, file, &gripper_names, &handle_names)
            .map_or((None, Vec::new()), |(r, at)| (Some(r), at));
    let settings = settings::graph_settings(&mut c, file);
    if let Some(choice) = valid(&file.settings).and_then(|s| s.mimic_joints) {
        if choice == MimicJoints::Independent {
            for body in &mut bodies {
                joints::drop_mimic_tags(body);
            }
        }
    }
    let planner = planner::planner_settings(&mut c, valid(&file.planner));
    let (locked_joints, joint_bounds) = joints::locks_and_bounds(&mut c, &bodies);

    let mut problem = problem::problem(
        &mut c,
        file,
        &bodies,
        &grippers,
        &gripper_names,
        &handle_names,
    );
    if let Some(rules) = &rules {
        if !c.diagnostics.iter().any(Diagnostic::is_error) {
            grasp_rules::check_problem_states_allowed(
                &mut c,
                rules,
                &rules_written_at,
                &gripper_names,
                &problem,
            );
        }
    }
    joints::apply_locks(&mut c, &mut problem, &locked_joints);
    joints::check_start_bounds(&mut c, &bodies, &problem, &joint_bounds);
    let meshes = meshes::collision_meshes(&c, &bodies);

    if c.diagnostics.iter().any(Diagnostic::is_error) {
        return (None, c.diagnostics);
    }
    let contacts = frames
        .objects
        .iter()
        .flat_map(|o| o.contacts.iter())
        .chain(frames.environment_contacts.iter());
    let Some((system, geometry)) = bodies::build_system(&mut c, bodies, &meshes, contacts) else {
        return (None, c.diagnostics);
    };
    let ir = TaskIr {
        name,
        system,
        grippers,
        objects: frames.objects,
        handles: frames.handles,
        environment_contacts: frames.environment_contacts,
        rules,
        balance: frames.balance,
        settings,
        problem,
        locked_joints,
        joint_bounds,
        planner,
        meshes,
        convex_parts: geometry.convex_parts(),
    };
    (Some(ir), c.diagnostics)
}
