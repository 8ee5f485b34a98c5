//! `agimus`: the command-line tool. It parses arguments, reads and writes files and prints
//! progress; every computation lives in `agimus-compiler` and `agimus-runtime`.
//!
//! Exit status: 0 on success, 1 when a task or run fails, 2 on invalid input (a task file
//! with errors, bad arguments, unreadable files, an output directory in use), 128 + N when
//! stopped by signal N (130 for SIGINT, 143 for SIGTERM) after finishing the outputs.

mod cli;
mod colour;
mod commands;
mod diagnostics;
mod failure;
mod output;
mod signals;

use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
pub use crate::failure::Failure;
use crate::output::errln;

/// Restores the default action of SIGPIPE (end the process quietly), as command-line tools
/// do: `agimus plan ... | head -1` must not end in a "broken pipe" panic. Rust's runtime
/// ignores the signal, which turns every later `println!` into a panic.
#[cfg(unix)]
fn quiet_broken_pipe() {
    // SAFETY: called once at start-up before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        let _ = libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn quiet_broken_pipe() {}

fn main() -> ExitCode {
    quiet_broken_pipe();
    let cli = Cli::parse();
    colour::set(cli.color);
    let result = match &cli.command {
        Command::Check(args) => commands::check::run(args),
        Command::Compile(args) => commands::compile::run(args),
        Command::Explain(args) => commands::explain::run(args),
        Command::Graph(args) => commands::graph::run(args),
        Command::DiffGraph(args) => commands::diff_graph::run(args),
        Command::Model(args) => commands::model::run(args),
        Command::Plan(args) => commands::plan::run(args),
        Command::Run(args) => commands::run::run(args),
        Command::Serve(args) => commands::serve::run(args),
        Command::SimRobot(args) => commands::sim_robot::run(args),
        Command::Completions(args) => commands::manual::completions(args),
        Command::Man => commands::manual::man(),
    };
    let status = match result {
        Ok(()) => 0,
        Err(Failure::InvalidInput) => 2,
        Err(Failure::Failed(message)) => {
            errln!("agimus: {message}");
            1
        }
        Err(Failure::Error(e)) => {
            errln!("agimus: error: {}", e.report());
            2
        }
    };
    match signals::received() {
        // Stopped by a signal: the outputs are finished; the status says which signal.
        Some(signal) => {
            errln!("agimus: stopped by signal {signal}");
            ExitCode::from(u8::try_from(128 + signal).unwrap_or(u8::MAX))
        }
        None => ExitCode::from(status),
    }
}
