//! `agimus serve TASK|ARTIFACT -o DIR`: the runtime as a ROS 2 node — estimates from the
//! robot's joint states and the tracker's poses, plans the task's problem, executes every
//! segment with its compiled controller on the robot over DDS, publishes what a user
//! watches; writes the outputs of `agimus run` into DIR. Exit status 0 only when the task
//! succeeded; 1 on a failed task or a lost robot (commands zeroed), 2 on bad input.

use std::path::PathBuf;
use std::time::Duration;

use agimus_runtime::exec::output::RunRecorder;
use agimus_runtime::exec::system::{recorder_options, RunOptions};
use agimus_runtime::exec::SensorSettings;
use agimus_runtime::planner::PlannerSettings;
use clap::Args;

use crate::cli::{positive_seconds, Format, TaskInput};
use crate::commands::artifact_input::{artifact_file, load_input};
use crate::commands::deployment::{load_wiring, DeploymentArgs};
use crate::commands::output_dir::OutputDir;
use crate::commands::run::{outputs_complete, verdict};
use crate::output::{errln, outln};
use crate::Failure;

/// `agimus serve`.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// A task file (.yaml, compiled first, its artifact written into DIR) or a compiled
    /// artifact (artifact.json or the directory holding it). The goal is the task's
    /// `problem.goal`.
    pub input: PathBuf,
    /// Output directory (created if missing): plan.json, trajectory.csv, run.mcap,
    /// report.json, report.html.
    #[arg(short, long, value_name = "DIR", default_value = "agimus-serve")]
    pub output: PathBuf,
    /// Seed of the planner.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Largest number of re-plans after a failure.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub max_replans: usize,
    /// Wall-clock budget of each planning request (s, finite and positive).
    #[arg(long, value_name = "SECONDS", default_value = "60", value_parser = positive_seconds, allow_negative_numbers = true)]
    pub plan_budget: Duration,
    /// Format of the report printed on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub deployment: DeploymentArgs,
    #[command(flatten)]
    pub task_input: TaskInput,
}

/// Runs `agimus serve`.
pub fn run(args: &ServeArgs) -> Result<(), Failure> {
    let out = OutputDir::claim(&args.output, artifact_file(&args.input).as_deref())?;
    let loaded = load_input(&args.input, &args.task_input, out.path())?;
    let wiring = load_wiring(&args.deployment, &args.input, &loaded)?;
    let mut options = RunOptions {
        seed: args.seed,
        ..RunOptions::default()
    };
    options.supervisor.max_replans = args.max_replans;
    options.planner = PlannerSettings::for_artifact(&loaded.artifact.planner);
    options.planner.time_budget = args.plan_budget;
    options.stop = crate::signals::install();
    let mut recorder = RunRecorder::create(
        out.path(),
        recorder_options(&loaded.artifact, &loaded.model),
    )
    .map_err(Failure::caused_by)?;
    errln!(
        "agimus serve: node /agimus_serve on DDS domain {}{}, waiting for `{}`",
        wiring.domain_id,
        if wiring.deployment.loopback_only {
            " (loopback only)"
        } else {
            ""
        },
        wiring.deployment.topics.joint_states
    );
    let camera_rate_hz = SensorSettings::default().camera_rate_hz;
    let report = agimus_ros::serve::serve(
        &loaded.artifact,
        loaded.model.clone(),
        &wiring,
        &options,
        camera_rate_hz,
        &mut recorder,
    );
    let write_error = recorder.take_error();
    drop(recorder);
    let report = report.map_err(|e| match e {
        agimus_ros::RosError::NoRobot(m) => Failure::Failed(m),
        e => Failure::error("the node could not run", e),
    })?;
    outputs_complete(write_error, &args.output)?;
    match args.format {
        Format::Text => {
            outln!("{}", report.summary());
            outln!(
                "path through the graph: {}",
                report.visited_states.join(" -> ")
            );
            for f in &report.failures {
                outln!("failure at t = {:.3} s: {:?}: {}", f.t_s, f.kind, f.reason);
            }
        }
        Format::Json => {
            let text = serde_json::to_string_pretty(&report)
                .map_err(|e| Failure::error("cannot write the report as JSON", e))?;
            outln!("{text}");
        }
    }
    verdict(&report, &args.output)
}
