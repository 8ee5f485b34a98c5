//! `agimus graph TASK [--format json]`: the constraint graph of a task as a canonical,
//! diffable description (states with their constraints, transitions with their structure;
//! no models, no hashes), for golden files kept beside a task.

use agimus_compiler::graph_file::describe;
use agimus_compiler::{compile, CompileOptions};

use crate::cli::{Format, GraphArgs};
use crate::commands::check::load_task;
use crate::Failure;

/// Runs `agimus graph`.
pub fn run(args: &GraphArgs) -> Result<(), Failure> {
    // Diagnostics go to stderr as text: stdout holds only the description.
    let task = load_task(&args.task, &args.input, Format::Text)?;
    let compiled = compile(&task, &CompileOptions::default())
        .map_err(|e| Failure::error(format!("cannot compile `{}`", args.task.display()), e))?;
    let d = describe(&task.name, &compiled.graph);
    match args.format {
        Format::Json => print!("{}", d.to_json()),
        Format::Text => {
            println!(
                "{}: {} states ({} grasp states, {} waypoint states), {} transitions",
                task.name,
                d.counts.states,
                d.counts.grasp_states,
                d.counts.waypoint_states,
                d.counts.transitions
            );
            for s in &d.states {
                println!("state {}: {}", s.name, s.numerical_constraints.join(", "));
            }
            for t in &d.transitions {
                println!(
                    "transition {}: {} -> {} (weight {}, in {})",
                    t.name, t.from, t.to, t.weight, t.containing_state
                );
            }
        }
    }
    Ok(())
}
