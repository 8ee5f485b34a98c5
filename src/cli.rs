//! Command-line arguments (clap derive). Each subcommand's `--help` is its user manual.
//!
//! Values are checked here, before any file is touched: durations are finite and positive,
//! distances and angles finite and non-negative, counts of tries at least 1; negative
//! numbers reach these checks (`--budget -1` is refused as negative, not taken for an
//! option). A bad value exits with status 2.

use std::path::PathBuf;
use std::time::Duration;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// agimus: compile a manipulation task into a constraint graph and controllers, then plan
/// and execute it.
///
/// A task file (YAML) names the robots (URDF/SRDF), their grippers, the objects with their
/// handles and contact surfaces, the environment, rules that forbid grasp combinations, and
/// the problem (initial configuration and goal).
#[derive(Debug, Parser)]
#[command(name = "agimus", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// Colour in diagnostics: `auto` (when stderr is a terminal and `NO_COLOR` is unset or
    /// empty), `always` or `never`.
    #[arg(long, global = true, value_enum, default_value_t, value_name = "WHEN")]
    pub color: ColorChoice,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// `--color`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum ColorChoice {
    /// Colour when stderr is a terminal and `NO_COLOR` is unset or empty.
    #[default]
    Auto,
    /// Always colour (also into a file or a pipe).
    Always,
    /// Never colour.
    Never,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a task file and report every problem found (exit status 2 when invalid).
    Check(CheckArgs),
    /// Compile a task file into an artifact directory: artifact.json, graph.dot, graph.svg.
    Compile(CompileArgs),
    /// Explain the graph: why a grasp combination is absent, the transitions of a state,
    /// the controller stack of a transition.
    Explain(ExplainArgs),
    /// Print the constraint graph of a task; `--format json` writes a canonical, diffable
    /// description (states, transitions, waypoints, constraint names; no models or hashes)
    /// to keep as a golden file.
    Graph(GraphArgs),
    /// Compare the graph of a task with a description (from `agimus graph --format json`
    /// or HPP's graph export); prints the differences, exit status 1 when they differ.
    DiffGraph(DiffGraphArgs),
    /// Plan the problem of a task or artifact (Manipulation-RRT, random shortcut, time
    /// parameterisation); writes plan.json, or the per-transition diagnostics when no plan
    /// is found (exit status 1).
    Plan(PlanArgs),
    /// Estimate, plan and execute the problem in the simulated world (physical by default)
    /// at 1 kHz with failure detection and re-planning; writes plan.json, trajectory.csv,
    /// run.mcap, report.json and report.html. Exit status 0 only when the task succeeded.
    Run(RunArgs),
    /// Run the task on a robot over ROS 2 (DDS): estimate from its joint states and tracked
    /// poses, plan, execute every segment with its compiled controller, publish what a user
    /// watches. Exit status 0 only when the task succeeded.
    Serve(crate::commands::serve::ServeArgs),
    /// The simulated world as a ROS 2 node (a ros2_control robot with forward velocity and
    /// gripper command controllers, and a fiducial tracker) for `agimus serve`.
    SimRobot(crate::commands::sim_robot::SimRobotArgs),
    /// Print a robot model (URDF or task file): joint tree, frames, limits, nq/nv, and
    /// optionally frame poses at a configuration.
    Model(ModelArgs),
    /// Print the shell completion script of agimus for SHELL on stdout (e.g. `agimus
    /// completions bash > ~/.local/share/bash-completion/completions/agimus`).
    Completions(CompletionsArgs),
    /// Print the manual page of agimus (roff) on stdout (e.g. `agimus man | man -l -`).
    Man,
}

/// `agimus completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// Output format of results and diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable text (diagnostics with source snippets).
    #[default]
    Text,
    /// Machine-readable JSON on stdout.
    Json,
}

/// The simulated world `agimus run` executes in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum World {
    /// Rigid-body dynamics of the objects: grasps can break, released objects fall and
    /// settle on whatever face physics gives, robot links push objects.
    #[default]
    Physical,
    /// Objects attached rigidly to the hand and snapped onto the support below on release
    /// (faster; nothing is pushed, tips over or falls off).
    Kinematic,
}

/// Options shared by every command that reads a task file.
#[derive(Debug, Args)]
pub struct TaskInput {
    /// Extra directories searched for `package://NAME/...` URIs (before ROS_PACKAGE_PATH and
    /// AMENT_PREFIX_PATH). May be repeated.
    #[arg(long = "package-path", value_name = "DIR")]
    pub package_paths: Vec<PathBuf>,
}

impl TaskInput {
    /// The package resolver: the `--package-path` directories, then the environment's.
    pub fn resolver(&self) -> agimus_runtime::model::PackageResolver {
        self.package_paths.iter().fold(
            agimus_runtime::model::PackageResolver::from_env(),
            |r, p| r.with_package_path(p.clone()),
        )
    }
}

/// `agimus check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The task file.
    pub task: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub input: TaskInput,
}

/// `agimus compile`.
#[derive(Debug, Args)]
pub struct CompileArgs {
    /// The task file.
    pub task: PathBuf,
    /// Output directory (created if missing): artifact.json, graph.dot, graph.svg.
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Remove grasp states with no collision-free configuration (`auto`: seeded random
    /// projections per state; the evidence is printed and recorded in the artifact).
    #[arg(long, value_enum, default_value_t)]
    pub prune: PruneMode,
    /// Seed of `--prune auto`.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub prune_seed: u64,
    /// Projections tried per state by `--prune auto` before it is declared infeasible
    /// (at least 1).
    #[arg(long, value_name = "N", default_value = "200", value_parser = at_least_one)]
    pub prune_tries: usize,
    /// Format of the summary printed on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub input: TaskInput,
}

/// Pruning of infeasible grasp states.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum PruneMode {
    /// Keep every state the rules allow.
    #[default]
    None,
    /// Test every grasp state and remove those with no collision-free configuration.
    Auto,
}

/// `agimus explain`.
#[derive(Debug, Args)]
pub struct ExplainArgs {
    /// The task file (it is compiled in memory).
    pub task: PathBuf,
    /// Why is this grasp combination absent (or present)? Written `GRIPPER=HANDLE,...`,
    /// e.g. `talos/left_gripper=box/h1,talos/right_gripper=box/h2`.
    #[arg(long, value_name = "GRASPS", value_parser = grasp_pairs)]
    pub grasps: Option<GraspPairs>,
    /// List the transitions into and out of this state (its full name).
    #[arg(long, value_name = "STATE")]
    pub state: Option<String>,
    /// Print the controller stack of this transition (its full name).
    #[arg(long, value_name = "TRANSITION")]
    pub transition: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub input: TaskInput,
}

/// `agimus graph`.
#[derive(Debug, Args)]
pub struct GraphArgs {
    /// The task file (it is compiled in memory).
    pub task: PathBuf,
    /// Output format: `json` is the canonical description.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub input: TaskInput,
}

/// `agimus diff-graph`.
#[derive(Debug, Args)]
pub struct DiffGraphArgs {
    /// The expected graph: a JSON description written by `agimus graph --format json`, or
    /// HPP's graph export (states with `numerical_constraints`, transitions with `from`,
    /// `to`, `weight`, ...).
    pub expected: PathBuf,
    /// The task file whose graph is compared (it is compiled in memory).
    pub task: PathBuf,
    #[command(flatten)]
    pub input: TaskInput,
}

/// `agimus model`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// A URDF file or a task file (.yaml / .yml: the composed system model).
    pub file: PathBuf,
    /// Print frame poses at a configuration: `neutral`, `initial` / `goal` (task files), or
    /// an SRDF group state name (e.g. `half_sitting`).
    #[arg(long, value_name = "CONFIG")]
    pub fk: Option<String>,
    /// Root joint when FILE is a URDF.
    #[arg(long, value_enum, default_value_t)]
    pub root_joint: RootJointArg,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub input: TaskInput,
}

/// Root joint of a URDF read on its own.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum RootJointArg {
    /// Fixed to the world.
    #[default]
    Fixed,
    /// Free-flyer (x y z qx qy qz qw).
    Freeflyer,
    /// Planar (x y cos sin).
    Planar,
}

/// `agimus plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// A task file (.yaml, compiled first, its artifact written into DIR) or a compiled
    /// artifact (artifact.json or the directory holding it).
    pub input: PathBuf,
    /// Output directory (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Seed of the planner's random processes (same seed, same plan).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Wall-clock budget of the search (s, finite and positive).
    #[arg(long, value_name = "SECONDS", default_value = "60", value_parser = positive_seconds, allow_negative_numbers = true)]
    pub budget: Duration,
    /// Iteration budget of the search (at least 1; default: the task's
    /// `planner.max_iterations`, else 5000).
    #[arg(long, value_name = "N", value_parser = at_least_one)]
    pub max_iterations: Option<usize>,
    #[command(flatten)]
    pub threads: ThreadArgs,
    /// No progress spinner.
    #[arg(short, long)]
    pub quiet: bool,
    /// Format of the summary printed on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Write plan.json indented (default: compact, one line).
    #[arg(long)]
    pub pretty: bool,
    /// Also write the plan in another form; may be repeated. `joint-trajectory`: one
    /// `trajectory.<robot>.json` per robot, shaped as ROS 2 `trajectory_msgs/JointTrajectory`.
    #[arg(long, value_enum, value_name = "FORM")]
    pub export: Vec<Export>,
    #[command(flatten)]
    pub task_input: TaskInput,
}

/// The threads of the search (`agimus plan`, `run`, `serve`).
#[derive(Debug, Args)]
pub struct ThreadArgs {
    /// Threads the search spreads each iteration's extensions over (at least 1; default:
    /// the machine's cores, at most 4). The plan is the same on any number.
    #[arg(long, value_name = "N", value_parser = at_least_one)]
    pub threads: Option<usize>,
}

impl ThreadArgs {
    /// Puts the number asked for into `settings`.
    pub fn apply(&self, settings: &mut agimus_runtime::planner::PlannerSettings) {
        if let Some(n) = self.threads {
            settings.search_threads = n;
        }
    }
}

/// A form `agimus plan --export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Export {
    /// `trajectory.<robot>.json` per robot: `trajectory_msgs/JointTrajectory` in JSON.
    JointTrajectory,
}

/// The simulated world of `run` and `sim-robot`: its kind, the start's perturbation and
/// the injected faults.
#[derive(Debug, Args)]
pub struct WorldArgs {
    /// Inject a fault; may be repeated: `calibration:M` (gripper offset of M metres),
    /// `noise:M` (marker noise sigma), `bias:M` (marker bias), `slip:K` (the held object
    /// slips during executed segment K), `miss-grasp:K` (the grasp of segment K misses).
    #[arg(long, value_name = "FAULT")]
    pub inject: Vec<String>,
    /// Largest random offset of the resting objects' start poses in their support plane (m,
    /// finite, >= 0).
    #[arg(long, value_name = "M", default_value = "0.01", value_parser = non_negative, allow_negative_numbers = true)]
    pub start_offset: f64,
    /// Largest random yaw of the resting objects' start poses (rad, finite, >= 0).
    #[arg(long, value_name = "RAD", default_value = "0.1", value_parser = non_negative, allow_negative_numbers = true)]
    pub start_yaw: f64,
    /// The simulated world.
    #[arg(long, value_enum, default_value_t)]
    pub world: World,
}

/// `agimus run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// A task file (.yaml, compiled first, its artifact written into DIR) or a compiled
    /// artifact (artifact.json or the directory holding it).
    pub input: PathBuf,
    /// Output directory (created if missing).
    #[arg(short, long, value_name = "DIR", default_value = "agimus-run")]
    pub output: PathBuf,
    /// Seed of every random process of the run (sensor noise, start perturbation, faults,
    /// planner).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub world: WorldArgs,
    /// Largest number of re-plans after a failure.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub max_replans: usize,
    /// Wall-clock budget of each planning request (s, finite and positive).
    #[arg(long, value_name = "SECONDS", default_value = "60", value_parser = positive_seconds, allow_negative_numbers = true)]
    pub plan_budget: Duration,
    #[command(flatten)]
    pub threads: ThreadArgs,
    /// No progress bars.
    #[arg(short, long)]
    pub quiet: bool,
    /// Format of the report printed on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Write plan.json (and `plan.<N>.json`) indented (default: compact, one line).
    #[arg(long)]
    pub pretty: bool,
    /// Serve the run live to Foxglove over WebSocket on 127.0.0.1 while it executes (in
    /// Foxglove: Open connection, Foxglove WebSocket, `ws://127.0.0.1:PORT`); the simulated
    /// time is paced to the wall clock.
    #[arg(long)]
    pub live: bool,
    /// Port of the live view on 127.0.0.1 (0: any free port; the URL is printed on stderr).
    #[arg(long, value_name = "PORT", default_value_t = 8765, requires = "live")]
    pub live_port: u16,
    /// Pace of the live view: simulated seconds per wall second (finite, > 0; 1 is real
    /// time).
    #[arg(long, value_name = "FACTOR", default_value = "1", value_parser = positive_factor, allow_negative_numbers = true, requires = "live")]
    pub live_speed: f64,
    /// With --live: start the run only once a viewer subscribed to `/joint_states`.
    #[arg(long, requires = "live")]
    pub live_wait: bool,
    #[command(flatten)]
    pub task_input: TaskInput,
}

/// The largest accepted pace factor of the live view.
const MAX_LIVE_SPEED: f64 = 1000.0;

/// A finite pace factor in (0, 1000].
fn positive_factor(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !x.is_finite() || x <= 0.0 || x > MAX_LIVE_SPEED {
        return Err(format!("`{text}` is not a factor in (0, {MAX_LIVE_SPEED}]"));
    }
    Ok(x)
}

/// The longest accepted time budget: a year (s).
const MAX_SECONDS: f64 = 365.0 * 24.0 * 3600.0;

/// A finite, positive number of seconds of at most a year.
pub(crate) fn positive_seconds(text: &str) -> Result<Duration, String> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number of seconds"))?;
    if !x.is_finite() || x <= 0.0 {
        return Err(format!(
            "`{text}` is not a positive finite number of seconds"
        ));
    }
    if x > MAX_SECONDS {
        return Err(format!(
            "`{text}` s is more than a year; give at most {MAX_SECONDS} s"
        ));
    }
    Ok(Duration::from_secs_f64(x))
}

/// A finite number >= 0.
pub(crate) fn non_negative(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !x.is_finite() || x < 0.0 {
        return Err(format!("`{text}` is not a finite number >= 0"));
    }
    Ok(x)
}

/// A count of at least 1.
fn at_least_one(text: &str) -> Result<usize, String> {
    let n: usize = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number"))?;
    if n == 0 {
        return Err("0 would try nothing; give at least 1".into());
    }
    Ok(n)
}

/// `GRIPPER=HANDLE` pairs of `explain --grasps`, in the order written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GraspPairs(pub Vec<(String, String)>);

/// Parses `GRIPPER=HANDLE,...`: each item has one `=` with a name on each side.
fn grasp_pairs(text: &str) -> Result<GraspPairs, String> {
    let mut pairs = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let mut parts = item.split('=').map(str::trim);
        match (parts.next(), parts.next(), parts.next()) {
            (Some(g), Some(h), None) if !g.is_empty() && !h.is_empty() => {
                pairs.push((g.to_owned(), h.to_owned()));
            }
            _ => {
                return Err(format!(
                    "`{item}` is not GRIPPER=HANDLE (one `=` between two qualified names, e.g. `ur5/gripper=box/handle`)"
                ))
            }
        }
    }
    if pairs.is_empty() {
        return Err("give at least one GRIPPER=HANDLE pair".into());
    }
    Ok(GraspPairs(pairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_must_be_finite_and_positive() {
        assert_eq!(positive_seconds("1.5"), Ok(Duration::from_millis(1500)));
        for bad in ["-1", "0", "nan", "inf", "-inf", "1e300", "x", ""] {
            assert!(positive_seconds(bad).is_err(), "{bad}");
        }
        assert!(non_negative("nan").is_err() && non_negative("-0.1").is_err());
        assert_eq!(non_negative("0"), Ok(0.0));
        assert!(at_least_one("0").is_err() && at_least_one("-1").is_err());
    }

    #[test]
    fn grasp_pairs_need_one_equal_sign_between_names() {
        assert_eq!(
            grasp_pairs("ur5/gripper=box/handle, a/b = c/d").unwrap().0,
            vec![
                ("ur5/gripper".to_owned(), "box/handle".to_owned()),
                ("a/b".to_owned(), "c/d".to_owned())
            ]
        );
        for bad in ["a=b=c", "ur5/gripper=", "=box/h", "abc", ","] {
            let e = grasp_pairs(bad).unwrap_err();
            assert!(!e.is_empty(), "{bad}");
        }
    }

    #[test]
    fn a_negative_budget_is_refused_as_negative() {
        use clap::Parser;
        let e = Cli::try_parse_from(["agimus", "plan", "t.yaml", "-o", "out", "--budget", "-1"])
            .unwrap_err();
        let text = e.to_string();
        assert!(text.contains("positive"), "{text}");
        assert_eq!(e.exit_code(), 2);
    }
}
