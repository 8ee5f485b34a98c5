//! `agimus check TASK`: validate a task file, report every diagnostic.

use std::path::Path;

use agimus_compiler::ir::{TaskIr, Validated};
use agimus_compiler::spec::{self, LoadOptions};

use crate::cli::{CheckArgs, Format, TaskInput};
use crate::output::outln;
use crate::{diagnostics, Failure};

/// Runs `agimus check`.
pub fn run(args: &CheckArgs) -> Result<(), Failure> {
    let task = load_task(&args.task, &args.input, args.format)?;
    if args.format == Format::Text {
        let ir = task.get();
        outln!(
            "{}: valid task `{}`: {} bodies, {} gripper(s), {} object(s), {} handle(s), {} rule(s)",
            args.task.display(),
            ir.name,
            ir.system.bodies.len(),
            ir.grippers.len(),
            ir.objects.len(),
            ir.handles.len(),
            ir.rules.as_ref().map_or(0, Vec::len),
        );
    }
    Ok(())
}

/// Loads and validates a task file for any command: prints its diagnostics (warnings too)
/// and fails with [`Failure::InvalidInput`] when it has errors. With `Format::Json` the
/// diagnostics are printed as JSON only by `check`; other commands print them as text on
/// stderr so their stdout stays their own result.
pub fn load_task(
    path: &Path,
    input: &TaskInput,
    format: Format,
) -> Result<Validated<TaskIr>, Failure> {
    let options = LoadOptions {
        package_paths: input.package_paths.clone(),
        ..LoadOptions::default()
    };
    match spec::load(path, &options) {
        Ok((task, warnings)) => {
            diagnostics::print(path, &warnings, true, format)?;
            Ok(task)
        }
        Err(errors) => {
            diagnostics::print(path, &errors, false, format)?;
            Err(Failure::InvalidInput)
        }
    }
}
