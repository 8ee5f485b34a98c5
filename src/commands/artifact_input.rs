//! The input of `agimus plan` and `agimus run`: a task file (compiled first, its artifact
//! written into the output directory) or a compiled artifact (`artifact.json`, or the
//! directory holding it). The model is built from the artifact's embedded texts and
//! collision meshes; a mesh it does not embed resolves through `--package-path`,
//! `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`, as for `check` and `compile`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use agimus_compiler::emit::{write_artifact, EmitOptions};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::{build_model, load_artifact, sha256_bytes_hex, Artifact};
use agimus_runtime::model::Model;

use crate::cli::{Format, TaskInput};
use crate::commands::check::load_task;
use crate::output::errln;
use crate::Failure;

/// A loaded artifact with its model and the sha256 of its file.
pub struct LoadedArtifact {
    /// Where the artifact was read from.
    pub path: PathBuf,
    /// The artifact.
    pub artifact: Artifact,
    /// The system model built from the artifact.
    pub model: Arc<Model>,
    /// sha256 of the artifact file (hex).
    pub sha256: String,
}

/// Whether `path` names a task file (by its extension, in any case: `task.YAML` too).
pub fn is_task_file(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"))
}

/// The artifact file an input names, when it names one (not a task file).
pub fn artifact_file(input: &Path) -> Option<PathBuf> {
    if is_task_file(input) {
        None
    } else if input.is_dir() {
        Some(input.join("artifact.json"))
    } else {
        Some(input.to_path_buf())
    }
}

/// Loads the artifact named by `input`; a task file is compiled and its artifact written
/// into `output` first (`artifact.json`, `graph.dot`, `graph.svg`), so that the run's
/// directory holds everything it used.
pub fn load_input(
    input: &Path,
    task_input: &TaskInput,
    output: &Path,
) -> Result<LoadedArtifact, Failure> {
    let artifact_path = if is_task_file(input) {
        let task = load_task(input, task_input, Format::Text)?;
        let compiled = compile(&task, &CompileOptions::default())
            .map_err(|e| Failure::error(format!("cannot compile `{}`", input.display()), e))?;
        let files = write_artifact(&compiled, output, &EmitOptions::default())
            .map_err(Failure::caused_by)?;
        errln!(
            "compiled {}: {}",
            input.display(),
            compiled
                .summary
                .to_string()
                .lines()
                .next()
                .unwrap_or_default()
        );
        files.artifact
    } else {
        artifact_file(input).unwrap_or_else(|| input.to_path_buf())
    };
    let artifact = load_artifact(&artifact_path).map_err(|e| {
        Failure::error(
            format!("cannot load the artifact `{}`", artifact_path.display()),
            e,
        )
    })?;
    // A task without a `problem:` section has nothing to start from nor to reach; an empty
    // `goal: {}` beside an initial configuration is met where the run starts.
    let (initial, goal) = (&artifact.problem.initial, &artifact.problem.goal);
    if goal.joints.is_empty()
        && goal.poses.is_empty()
        && artifact.problem.goal_state.is_none()
        && initial.joints.is_empty()
        && initial.poses.is_empty()
    {
        return Err(Failure::message(format!(
            "`{}` has no goal to plan for: give the task file a `problem:` section with a `goal:` (grasps, joint values or body poses); `check` and `compile` accept a task without one",
            input.display()
        )));
    }
    let model = build_model(&artifact, &task_input.resolver()).map_err(|e| {
        Failure::error(
            format!("cannot build the model of `{}`", artifact_path.display()),
            e,
        )
    })?;
    let sha256 = std::fs::read(&artifact_path)
        .map(|bytes| sha256_bytes_hex(&bytes))
        .map_err(|e| {
            Failure::error(
                format!("cannot read the artifact `{}`", artifact_path.display()),
                e,
            )
        })?;
    Ok(LoadedArtifact {
        path: artifact_path,
        artifact,
        model: Arc::new(model),
        sha256,
    })
}
