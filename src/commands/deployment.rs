//! The deployment file of `agimus serve` and `agimus sim-robot`: the options that choose it,
//! reading it with the task file's diagnostics (file, line, column, document path, closest
//! names), and its resolution against the artifact's model and scene.

use std::path::{Path, PathBuf};

use agimus_compiler::spec::{closest_names, did_you_mean, Diagnostic, DocPath, Document};
use agimus_ros::{Deployment, PathStep, Wiring};
use agimus_runtime::exec::system::{start_configuration, ModelKinematics};
use agimus_runtime::exec::Scene;
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::planner::PlannerSettings;
use clap::Args;

use crate::cli::Format;
use crate::commands::artifact_input::{is_task_file, LoadedArtifact};
use crate::output::errln;
use crate::Failure;

/// Options choosing the deployment.
#[derive(Debug, Args)]
pub struct DeploymentArgs {
    /// The deployment file (YAML: topics, QoS, namespace, domain, joint and frame names);
    /// default: `<task>.deployment.yaml` next to a task file when it exists, else the
    /// defaults (README, "Running on ROS 2").
    #[arg(long, value_name = "FILE")]
    pub deployment: Option<PathBuf>,
    /// DDS domain id (overrides the file and `ROS_DOMAIN_ID`).
    #[arg(long, value_name = "ID")]
    pub domain_id: Option<u16>,
    /// Use the loopback interface only (overrides the file).
    #[arg(long)]
    pub loopback: bool,
}

/// The deployment file `args` name for `input`, if any.
fn deployment_file(args: &DeploymentArgs, input: &Path) -> Option<PathBuf> {
    if let Some(f) = &args.deployment {
        return Some(f.clone());
    }
    if !is_task_file(input) {
        return None;
    }
    let stem = input.file_stem()?.to_string_lossy().into_owned();
    let next = input.with_file_name(format!("{stem}.deployment.yaml"));
    next.is_file().then_some(next)
}

/// Reads the deployment and resolves it against `loaded`'s model and scene; a bad file is
/// reported with its places (exit status 2).
pub fn load_wiring(
    args: &DeploymentArgs,
    input: &Path,
    loaded: &LoadedArtifact,
) -> Result<Wiring, Failure> {
    let file = deployment_file(args, input);
    let (mut deployment, document) = match &file {
        Some(path) => {
            let document = Document::read(path, "the deployment file").map_err(report)?;
            let d: Deployment = document.deserialize().map_err(report)?;
            (d, Some(document))
        }
        None => (Deployment::default(), None),
    };
    if let Some(id) = args.domain_id {
        deployment.domain_id = Some(id);
    }
    if args.loopback {
        deployment.loopback_only = true;
    }
    let graph = ConstraintGraph::from_artifact(&loaded.artifact)
        .map_err(|e| Failure::error("cannot build the graph of the artifact", e))?;
    let settings = PlannerSettings::for_artifact(&loaded.artifact.planner);
    let q0 = start_configuration(&loaded.model, &loaded.artifact, &graph, &settings)
        .map_err(|e| Failure::error("the run could not start", e))?;
    let mut kin = ModelKinematics::new(loaded.model.clone());
    let scene = Scene::from_artifact(&loaded.artifact, &mut kin, &q0)
        .map_err(|e| Failure::error("the run could not start", e))?;
    let robots: Vec<&str> = (loaded.artifact.grippers.iter())
        .map(|g| g.robot.as_str())
        .collect();
    let env_domain = std::env::var("ROS_DOMAIN_ID")
        .ok()
        .and_then(|s| s.trim().parse().ok());
    let problems = match deployment.resolve(&loaded.model, &scene, &robots, env_domain) {
        Ok(w) => return Ok(w),
        Err(p) => p,
    };
    let diagnostics = problems
        .into_iter()
        .map(|p| {
            let suggestions = closest_names(&p.name, p.known.iter().map(String::as_str));
            let help = did_you_mean(&suggestions);
            let d = match &document {
                Some(doc) => doc.error_at(&doc_path(&p.path), p.key, p.message),
                None => Diagnostic::error(agimus_compiler::spec::Code::InvalidValue, p.message),
            };
            let d = d.with_suggestions(suggestions);
            match help {
                Some(h) => d.with_help(h),
                None => d,
            }
        })
        .collect::<Vec<_>>();
    Err(report(diagnostics))
}

fn doc_path(steps: &[PathStep]) -> DocPath {
    steps.iter().fold(DocPath::root(), |p, s| match s {
        PathStep::Key(k) => p.key(k.clone()),
        PathStep::Index(i) => p.index(*i),
    })
}

/// Prints the diagnostics of a bad deployment file.
fn report(diagnostics: Vec<Diagnostic>) -> Failure {
    let file = diagnostics
        .first()
        .map(|d| d.file.clone())
        .unwrap_or_default();
    if let Err(e) = crate::diagnostics::print(&file, &diagnostics, false, Format::Text) {
        return e;
    }
    errln!("agimus: the deployment file is invalid");
    Failure::InvalidInput
}
