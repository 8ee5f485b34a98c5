//! `agimus diff-graph EXPECTED TASK`: compares the graph of a task with a description
//! written by `agimus graph --format json` or exported by HPP (the format of
//! `../shared/hpp-golden/*.json`); prints the differences and exits with status 1 when the
//! graphs differ.

use agimus_compiler::graph_file::{describe, diff, read_description};
use agimus_compiler::{compile, CompileOptions};

use crate::cli::{DiffGraphArgs, Format};
use crate::commands::check::load_task;
use crate::Failure;

/// Runs `agimus diff-graph`.
pub fn run(args: &DiffGraphArgs) -> Result<(), Failure> {
    let text = std::fs::read_to_string(&args.expected)
        .map_err(|e| Failure::error(format!("cannot read `{}`", args.expected.display()), e))?;
    let expected = read_description(&text).map_err(|e| {
        Failure::error(
            format!(
                "`{}` is not a graph description (agimus graph --format json, or HPP's graph export)",
                args.expected.display()
            ),
            e,
        )
    })?;
    let task = load_task(&args.task, &args.input, Format::Text)?;
    let compiled = compile(&task, &CompileOptions::default())
        .map_err(|e| Failure::error(format!("cannot compile `{}`", args.task.display()), e))?;
    let actual = describe(&task.name, &compiled.graph);
    let d = diff(&expected, &actual);
    print!("{d}");
    if d.is_empty() {
        Ok(())
    } else {
        Err(Failure::Failed(format!(
            "the graph of `{}` differs from `{}`",
            args.task.display(),
            args.expected.display()
        )))
    }
}
