//! `agimus explain TASK (--grasps ... | --state ... | --transition ...)`.

use agimus_compiler::explain::{explain_absent, explain_state, explain_transition, grasp_vector};
use agimus_compiler::factory::{StateId, TransitionId};
use agimus_compiler::spec::closest_names;
use agimus_compiler::{compile, CompileOptions};
use serde::Serialize;

use crate::cli::{ExplainArgs, Format};
use crate::commands::check::load_task;
use crate::output::outln;
use crate::Failure;

fn print<T: Serialize + std::fmt::Display>(value: &T, format: Format) -> Result<(), Failure> {
    match format {
        Format::Text => outln!("{value}"),
        Format::Json => outln!(
            "{}",
            serde_json::to_string_pretty(value)
                .map_err(|e| Failure::Error(format!("cannot write JSON: {e}")))?
        ),
    }
    Ok(())
}

fn unknown(kind: &str, name: &str, known: impl IntoIterator<Item = String>) -> Failure {
    let known: Vec<String> = known.into_iter().collect();
    let close = closest_names(name, known.iter().map(String::as_str));
    let hint = if close.is_empty() {
        String::new()
    } else {
        format!(
            "; did you mean {}?",
            close
                .iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    Failure::Error(format!("no {kind} named `{name}`{hint}"))
}

/// Runs `agimus explain`.
pub fn run(args: &ExplainArgs) -> Result<(), Failure> {
    if args.grasps.is_none() && args.state.is_none() && args.transition.is_none() {
        return Err(Failure::Error(
            "say what to explain: --grasps GRIPPER=HANDLE,..., --state NAME or --transition NAME"
                .into(),
        ));
    }
    let task = load_task(&args.task, &args.input, Format::Text)?;
    if let Some(grasps) = &args.grasps {
        let ir = task.get();
        let mut pairs = Vec::new();
        for (g, h) in &grasps.0 {
            if !ir.grippers.iter().any(|x| &x.name == g) {
                return Err(unknown(
                    "gripper",
                    g,
                    ir.grippers.iter().map(|x| x.name.clone()),
                ));
            }
            if !ir.handles.iter().any(|x| &x.name == h) {
                return Err(unknown(
                    "handle",
                    h,
                    ir.handles.iter().map(|x| x.name.clone()),
                ));
            }
            pairs.push((g.as_str(), h.as_str()));
        }
        let vector = grasp_vector(ir, &pairs).map_err(Failure::Error)?;
        let absence =
            explain_absent(task.get(), &vector).map_err(|e| Failure::Error(e.to_string()))?;
        print(&absence, args.format)?;
    }
    if args.state.is_none() && args.transition.is_none() {
        return Ok(());
    }
    let compiled = compile(&task, &CompileOptions::default())
        .map_err(|e| Failure::Error(format!("cannot compile `{}`: {e}", args.task.display())))?;
    let names = || {
        compiled
            .graph
            .states
            .iter()
            .enumerate()
            .map(|(i, _)| compiled.graph.state_name(StateId(i as u32)).to_string())
            .collect::<Vec<_>>()
    };
    if let Some(name) = &args.state {
        let report =
            explain_state(&compiled, name).ok_or_else(|| unknown("state", name, names()))?;
        print(&report, args.format)?;
    }
    if let Some(name) = &args.transition {
        let report = explain_transition(&compiled, name).ok_or_else(|| {
            unknown(
                "transition",
                name,
                compiled.graph.transitions.iter().enumerate().map(|(i, _)| {
                    compiled
                        .graph
                        .transition_name(TransitionId(i as u32))
                        .to_string()
                }),
            )
        })?;
        print(&report, args.format)?;
    }
    Ok(())
}
