//! `agimus explain TASK (--grasps ... | --state ... | --transition ...)`.
//!
//! A name the task does not know is an error with the closest known names; under
//! `--format json` the error is a JSON document on stdout too (`{"error": {...}}`), so a
//! script reading stdout always gets JSON.

use agimus_compiler::explain::{
    explain_absent, explain_state, explain_transition, grasp_vector, UnknownName,
};
use agimus_compiler::factory::{StateId, TransitionId};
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
                .map_err(|e| Failure::error("cannot write JSON", e))?
        ),
    }
    Ok(())
}

/// An error of `explain`, as text on stderr or, under `--format json`, as JSON on stdout.
fn error(format: Format, kind: &str, message: String, unknown: Option<&UnknownName>) -> Failure {
    if format == Format::Text {
        return Failure::message(message);
    }
    let doc = serde_json::json!({
        "error": {
            "kind": kind,
            "message": message,
            "name": unknown.map(|u| u.name.clone()),
            "suggestions": unknown.map(|u| u.suggestions.clone()).unwrap_or_default(),
        }
    });
    println!(
        "{}",
        serde_json::to_string_pretty(&doc).unwrap_or_else(|_| doc.to_string())
    );
    eprintln!("agimus: error: {message}");
    Failure::InvalidInput
}

fn unknown_error(format: Format, unknown: &UnknownName) -> Failure {
    error(
        format,
        &format!("unknown_{}", unknown.kind),
        unknown.to_string(),
        Some(unknown),
    )
}

/// Runs `agimus explain`.
pub fn run(args: &ExplainArgs) -> Result<(), Failure> {
    let format = args.format;
    if args.grasps.is_none() && args.state.is_none() && args.transition.is_none() {
        return Err(error(
            format,
            "nothing_to_explain",
            "say what to explain: --grasps GRIPPER=HANDLE,..., --state NAME or --transition NAME"
                .into(),
            None,
        ));
    }
    let task = load_task(&args.task, &args.input, Format::Text)?;
    if let Some(grasps) = &args.grasps {
        let ir = task.get();
        let mut pairs = Vec::new();
        for (g, h) in &grasps.0 {
            pairs.push((g.as_str(), h.as_str()));
        }
        let vector = grasp_vector(ir, &pairs).map_err(|u| unknown_error(format, &u))?;
        let absence = explain_absent(task.get(), &vector)
            .map_err(|e| error(format, "factory", e.to_string(), None))?;
        print(&absence, format)?;
    }
    if args.state.is_none() && args.transition.is_none() {
        return Ok(());
    }
    let compiled = compile(&task, &CompileOptions::default()).map_err(|e| {
        error(
            format,
            "compile",
            format!("cannot compile `{}`: {e}", args.task.display()),
            None,
        )
    })?;
    let graph = &compiled.graph;
    if let Some(name) = &args.state {
        let report = explain_state(&compiled, name).ok_or_else(|| {
            let names: Vec<&str> = (0..graph.states.len())
                .map(|i| graph.state_name(StateId(i as u32)))
                .collect();
            unknown_error(format, &UnknownName::new("state", name, names))
        })?;
        print(&report, format)?;
    }
    if let Some(name) = &args.transition {
        let report = explain_transition(&compiled, name).ok_or_else(|| {
            let names: Vec<&str> = (0..graph.transitions.len())
                .map(|i| graph.transition_name(TransitionId(i as u32)))
                .collect();
            unknown_error(format, &UnknownName::new("transition", name, names))
        })?;
        print(&report, format)?;
    }
    Ok(())
}
