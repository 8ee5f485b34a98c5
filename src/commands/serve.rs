//! `agimus serve TASK|ARTIFACT -o DIR`: the runtime as a ROS 2 node — estimates from the
//! robot's joint states and the tracker's poses, plans the task's problem, executes every
//! segment with its compiled controller on the robot over DDS, publishes what a user
//! watches; writes the outputs of `agimus run` into DIR. Exit status 0 only when the task
//! succeeded; 1 on a failed task or a lost robot (commands zeroed), 2 on bad input.
//!
//! With `--goals`: serves goals on the `agimus_msgs/action/ExecuteTask` action instead, until
//! SIGINT or `--max-goals`; goal k's outputs go to `DIR/goal-<k>/`, one line per goal on stdout.
//! Exit status 0 when every goal executed succeeded.

use std::path::{Path, PathBuf};
use std::time::Duration;

use agimus_runtime::exec::output::RunRecorder;
use agimus_runtime::exec::system::{recorder_options, RunOptions};
use agimus_runtime::exec::SensorSettings;
use agimus_runtime::planner::PlannerSettings;
use clap::Args;

use crate::cli::{positive_seconds, Format, TaskInput};
use crate::commands::artifact_input::{artifact_file, load_input, LoadedArtifact};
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
    #[command(flatten)]
    pub threads: crate::cli::ThreadArgs,
    /// Format of the report printed on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Serve goals on the `ExecuteTask` action (the deployment's `topics.execute_task`,
    /// default `agimus/execute_task`) instead of running the task's problem once.
    #[arg(long)]
    pub goals: bool,
    /// With `--goals`: stop after this many goals (default: until SIGINT or SIGTERM).
    #[arg(long, value_name = "N", requires = "goals")]
    pub max_goals: Option<usize>,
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
    args.threads.apply(&mut options.planner);
    options.stop = crate::signals::install();
    errln!(
        "agimus serve: node /agimus_serve on {}, waiting for `{}`",
        wiring.domain_label(),
        wiring.deployment.topics.joint_states
    );
    let camera_rate_hz = SensorSettings::default().camera_rate_hz;
    if args.goals {
        return serve_goals(args, &loaded, &wiring, &options, out.path(), camera_rate_hz);
    }
    let mut recorder = RunRecorder::create(
        out.path(),
        recorder_options(&loaded.artifact, &loaded.model),
    )
    .map_err(Failure::caused_by)?;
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
    let report = report.map_err(no_robot)?;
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

/// `agimus serve --goals`: the node serving goals (see the module documentation).
fn serve_goals(
    args: &ServeArgs,
    loaded: &LoadedArtifact,
    wiring: &agimus_ros::Wiring,
    options: &RunOptions,
    out: &Path,
    camera_rate_hz: f64,
) -> Result<(), Failure> {
    use agimus_ros::goal_server::GoalEnd;
    use agimus_ros::serve::GoalNode;
    let mut node = GoalNode::open(
        &loaded.artifact,
        loaded.model.clone(),
        wiring,
        options,
        camera_rate_hz,
    )
    .map_err(no_robot)?;
    errln!(
        "agimus serve: serving goals on `{}` (agimus_msgs/action/ExecuteTask)",
        wiring.deployment.topics.execute_task
    );
    let mut failed = 0usize;
    let mut k = 0usize;
    while args.max_goals.is_none_or(|n| k < n) {
        let Some(goal) = node.wait_goal(&options.stop).map_err(no_robot)? else {
            break;
        };
        k += 1;
        let run = match node.prepare(&goal, &loaded.artifact, &loaded.model, wiring) {
            Err(refused) => Ok(refused),
            Ok(task) => execute_goal(&mut node, &goal, &task, loaded, options, out, k),
        };
        let run = run?;
        if run.end != GoalEnd::Succeeded {
            failed += 1;
        }
        match args.format {
            Format::Text => outln!(
                "goal {k} ({}): {:?}{}{}",
                run.id,
                run.end,
                if run.result.visited_states.is_empty() {
                    String::new()
                } else {
                    format!(", path {}", run.result.visited_states.join(" -> "))
                },
                if run.result.message.is_empty() {
                    String::new()
                } else {
                    format!(": {}", run.result.message)
                }
            ),
            Format::Json => outln!(
                "{}",
                serde_json::json!({
                    "goal": k,
                    "id": run.id,
                    "end": format!("{:?}", run.end).to_lowercase(),
                    "success": run.result.success,
                    "message": run.result.message,
                    "visited_states": run.result.visited_states,
                    "transitions": run.result.transitions,
                    "outputs": run.report.is_some().then(|| out.join(format!("goal-{k}"))),
                })
            ),
        }
        if options.stop.is_raised() {
            break;
        }
    }
    if failed > 0 {
        return Err(Failure::Failed(format!(
            "{failed} of {k} goal(s) did not succeed; outputs in `{}`",
            out.display()
        )));
    }
    Ok(())
}

/// Executes goal `k` with its outputs in `out/goal-<k>/`.
fn execute_goal(
    node: &mut agimus_ros::serve::GoalNode,
    goal: &agimus_ros::goal_server::AcceptedGoal,
    task: &agimus_runtime::artifact::Artifact,
    loaded: &LoadedArtifact,
    options: &RunOptions,
    out: &Path,
    k: usize,
) -> Result<agimus_ros::serve::GoalRun, Failure> {
    let dir = out.join(format!("goal-{k}"));
    std::fs::create_dir_all(&dir)
        .map_err(|e| Failure::error(format!("cannot create `{}`", dir.display()), e))?;
    let mut recorder = RunRecorder::create(&dir, recorder_options(&loaded.artifact, &loaded.model))
        .map_err(Failure::caused_by)?;
    let run = node.execute(goal, task, loaded.model.clone(), options, &mut recorder);
    let write_error = recorder.take_error();
    drop(recorder);
    let run = run.map_err(no_robot)?;
    outputs_complete(write_error, &dir)?;
    Ok(run)
}

/// A robot that stopped answering is a failed task (status 1); anything else an error.
fn no_robot(e: agimus_ros::RosError) -> Failure {
    match e {
        agimus_ros::RosError::NoRobot(m) => Failure::Failed(m),
        e => Failure::error("the node could not run", e),
    }
}
