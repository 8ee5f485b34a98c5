//! Command-line arguments (clap derive). Each subcommand's `--help` is its user manual.

use std::path::PathBuf;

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
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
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
    /// Print a robot model (URDF or task file): joint tree, frames, limits, nq/nv, and
    /// optionally frame poses at a configuration.
    Model(ModelArgs),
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

/// Options shared by every command that reads a task file.
#[derive(Debug, Args)]
pub struct TaskInput {
    /// Extra directories searched for `package://NAME/...` URIs (after ROS_PACKAGE_PATH and
    /// AMENT_PREFIX_PATH). May be repeated.
    #[arg(long = "package-path", value_name = "DIR")]
    pub package_paths: Vec<PathBuf>,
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
    /// Format of the summary printed on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    #[command(flatten)]
    pub input: TaskInput,
}

/// `agimus explain`.
#[derive(Debug, Args)]
pub struct ExplainArgs {
    /// The task file (it is compiled in memory).
    pub task: PathBuf,
    /// Why is this grasp combination absent (or present)? Written `GRIPPER=HANDLE,...`,
    /// e.g. `talos/left_gripper=box/h1,talos/right_gripper=box/h2`.
    #[arg(long, value_name = "GRASPS")]
    pub grasps: Option<String>,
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
