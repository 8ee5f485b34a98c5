//! `agimus sim-robot TASK|ARTIFACT`: the simulated world as a ROS 2 node that behaves as a
//! ros2_control robot (forward velocity command controller, gripper controller) plus a
//! fiducial tracker, for `agimus serve` to run against on one machine. Runs until SIGINT /
//! SIGTERM or `--max-duration`; prints what it did (ticks, commands, command latency).

use std::path::PathBuf;
use std::time::Duration;

use agimus_ros::sim_robot::{run_sim_robot, SimRobotOptions};
use clap::Args;

use crate::cli::{positive_seconds, Format, TaskInput, WorldArgs};
use crate::commands::artifact_input::{artifact_file, load_input};
use crate::commands::deployment::{load_wiring, DeploymentArgs};
use crate::commands::output_dir::OutputDir;
use crate::commands::run::world_options;
use crate::output::{errln, outln};
use crate::Failure;

/// `agimus sim-robot`.
#[derive(Debug, Args)]
pub struct SimRobotArgs {
    /// A task file (.yaml, compiled first, its artifact written into DIR) or a compiled
    /// artifact (artifact.json or the directory holding it).
    pub input: PathBuf,
    /// Directory of the compiled artifact of a task file (created if missing).
    #[arg(short, long, value_name = "DIR", default_value = "agimus-sim-robot")]
    pub output: PathBuf,
    /// Seed of the simulated world (sensor noise, start perturbation, faults).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub world: WorldArgs,
    /// Longest run (s of wall time, finite and positive).
    #[arg(long, value_name = "SECONDS", default_value = "3600", value_parser = positive_seconds, allow_negative_numbers = true)]
    pub max_duration: Duration,
    /// Age after which the last velocity command is replaced by zero (s).
    #[arg(long, value_name = "SECONDS", default_value = "0.1", value_parser = positive_seconds, allow_negative_numbers = true)]
    pub command_timeout: Duration,
    /// Fault: stop publishing the joint states and tracked poses this long after the first
    /// non-zero velocity command (s), still taking commands (a silent robot).
    #[arg(long, value_name = "SECONDS", value_parser = positive_seconds, allow_negative_numbers = true)]
    pub silent_after: Option<Duration>,
    /// Format of the summary printed on stdout at the end.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub deployment: DeploymentArgs,
    #[command(flatten)]
    pub task_input: TaskInput,
}

/// Runs `agimus sim-robot`.
pub fn run(args: &SimRobotArgs) -> Result<(), Failure> {
    let run = world_options(&args.world, args.seed)?;
    let out = OutputDir::claim(&args.output, artifact_file(&args.input).as_deref())?;
    let loaded = load_input(&args.input, &args.task_input, out.path())?;
    let wiring = load_wiring(&args.deployment, &args.input, &loaded)?;
    let stop = crate::signals::install();
    let options = SimRobotOptions {
        run,
        max_duration_s: args.max_duration.as_secs_f64(),
        command_timeout_s: args.command_timeout.as_secs_f64(),
        silent_after_s: args.silent_after.map(|d| d.as_secs_f64()),
        stop,
    };
    errln!(
        "agimus sim-robot: node /agimus_sim_robot on {}, publishing `{}`",
        wiring.domain_label(),
        wiring.deployment.topics.joint_states
    );
    let summary = run_sim_robot(&loaded.artifact, &loaded.model, &wiring, &options)
        .map_err(|e| Failure::error("the simulated robot could not run", e))?;
    let latency = summary.command_latency_us;
    let age = summary.command_age_us;
    // The world's events on stderr: what a failure of the node serving it is diagnosed from.
    for e in &summary.world_events {
        errln!("world at t = {:.3} s: {:?}", e.t_s, e.kind);
    }
    match args.format {
        Format::Text => {
            outln!(
                "sim-robot: {} ticks ({} late), {:.3} s simulated, {} commands received; stopped: {}",
                summary.ticks,
                summary.late_ticks,
                summary.simulated_s,
                summary.commands,
                summary.stopped
            );
            if let Some(l) = latency {
                outln!(
                    "command latency (DDS source timestamp to arrival): median {:.1} us, p99 {:.1} us, max {:.1} us over {} commands",
                    l.median, l.p99, l.max, l.ticks
                );
            }
            if let Some(a) = age {
                outln!(
                    "command age when applied (latency + wait for the period): median {:.1} us, p99 {:.1} us, max {:.1} us",
                    a.median, a.p99, a.max
                );
            }
        }
        Format::Json => {
            let value = serde_json::json!({
                "ticks": summary.ticks,
                "late_ticks": summary.late_ticks,
                "simulated_s": summary.simulated_s,
                "commands": summary.commands,
                "stopped": summary.stopped,
                "last_command": summary.last_command,
                "command_latency_us": latency.map(|l| serde_json::json!({
                    "count": l.ticks, "median": l.median, "p99": l.p99, "max": l.max
                })),
                "command_age_us": age.map(|a| serde_json::json!({
                    "count": a.ticks, "median": a.median, "p99": a.p99, "max": a.max
                })),
            });
            outln!("{value}");
        }
    }
    Ok(())
}
