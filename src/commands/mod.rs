//! One file per subcommand.

pub mod artifact_input;
pub mod check;
pub mod compile;
pub mod deployment;
pub mod diff_graph;
pub mod explain;
pub mod graph;
pub mod manual;
pub mod model;
pub mod output_dir;
pub mod plan;
pub mod run;
pub mod serve;
pub mod sim_robot;
