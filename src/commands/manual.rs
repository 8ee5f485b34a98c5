//! `agimus completions SHELL` and `agimus man`: the shell completion script and the manual
//! page, both generated from the clap definitions of [`crate::cli`] (so they never drift
//! from `--help`), written on stdout.

use std::io::Write;

use clap::CommandFactory;

use crate::cli::{Cli, CompletionsArgs};
use crate::Failure;

fn stdout_failure(e: std::io::Error) -> Failure {
    Failure::error("cannot write to standard output", e)
}

/// Prints the completion script of `args.shell`.
pub fn completions(args: &CompletionsArgs) -> Result<(), Failure> {
    let mut text = Vec::new();
    clap_complete::generate(args.shell, &mut Cli::command(), "agimus", &mut text);
    let mut out = std::io::stdout().lock();
    out.write_all(&text)
        .and_then(|()| out.flush())
        .map_err(stdout_failure)
}

/// Prints the manual page `agimus(1)` (roff).
pub fn man() -> Result<(), Failure> {
    let mut page = Vec::new();
    clap_mangen::Man::new(Cli::command())
        .render(&mut page)
        .map_err(stdout_failure)?;
    let mut out = std::io::stdout().lock();
    out.write_all(&page)
        .and_then(|()| out.flush())
        .map_err(stdout_failure)
}
