//! `agimus compile TASK -o DIR`: write the artifact, graph.dot and graph.svg.

use agimus_compiler::emit::{write_artifact, EmitOptions};
use agimus_compiler::prune::{prune_auto, PruneSettings};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::{Feasibility, PruningReport};
use serde::Serialize;

use crate::cli::{CompileArgs, Format, PruneMode};
use crate::commands::check::load_task;
use crate::commands::output_dir::OutputDir;
use crate::output::outln;
use crate::Failure;

#[derive(Serialize)]
struct Output<'a> {
    artifact: String,
    dot: Option<String>,
    svg: Option<String>,
    summary: &'a agimus_compiler::CompileSummary,
    #[serde(skip_serializing_if = "Option::is_none")]
    pruning: Option<&'a PruningReport>,
}

/// Runs `agimus compile`.
pub fn run(args: &CompileArgs) -> Result<(), Failure> {
    let task = load_task(&args.task, &args.input, Format::Text)?;
    let cannot = |e: Box<dyn std::error::Error + Send + Sync>| {
        Failure::error(format!("cannot compile `{}`", args.task.display()), e)
    };
    let compiled = match args.prune {
        PruneMode::None => {
            compile(&task, &CompileOptions::default()).map_err(|e| cannot(e.into()))?
        }
        PruneMode::Auto => {
            let settings = PruneSettings {
                seed: args.prune_seed,
                tries_per_state: args.prune_tries,
            };
            prune_auto(&task, &CompileOptions::default(), &settings)
                .map_err(|e| cannot(e.into()))?
        }
    };
    let out = OutputDir::claim(&args.output, None)?;
    let files = write_artifact(&compiled, out.path(), &EmitOptions::default())
        .map_err(Failure::caused_by)?;
    match args.format {
        Format::Text => {
            if let Some(report) = &compiled.pruning {
                print_pruning(report)?;
            }
            outln!("{}", compiled.summary);
            outln!("wrote {}", files.artifact.display());
            for path in files.dot.iter().chain(files.svg.iter()) {
                outln!("wrote {}", path.display());
            }
        }
        Format::Json => {
            let output = Output {
                artifact: files.artifact.display().to_string(),
                dot: files.dot.as_ref().map(|p| p.display().to_string()),
                svg: files.svg.as_ref().map(|p| p.display().to_string()),
                summary: &compiled.summary,
                pruning: compiled.pruning.as_ref(),
            };
            let text = serde_json::to_string_pretty(&output)
                .map_err(|e| Failure::error("cannot write the summary as JSON", e))?;
            outln!("{text}");
        }
    }
    Ok(())
}

/// The evidence of `--prune auto`: one line per state, the removed ones with the pairs that
/// collided most.
fn print_pruning(report: &PruningReport) -> Result<(), Failure> {
    outln!(
        "automatic pruning (seed {}, up to {} projections per state): {} of {} grasp states removed",
        report.seed,
        report.tries_per_state,
        report.pruned.len(),
        report.states.len()
    );
    for s in &report.states {
        match s.verdict {
            Feasibility::Feasible => outln!(
                "  kept     {}  (collision-free after {} tries)",
                s.state,
                s.tries
            ),
            Feasibility::Infeasible => {
                outln!(
                    "  REMOVED  {}  ({} tries: {} projections failed, {} in collision)",
                    s.state,
                    s.tries,
                    s.projection_failures,
                    s.collisions
                );
                for (pair, n) in &s.colliding_pairs {
                    outln!("             {n:4} x {pair}");
                }
            }
            Feasibility::ImpliedInfeasible => outln!(
                "  REMOVED  {}  (holds the grasps of `{}`)",
                s.state,
                s.implied_by.as_deref().unwrap_or("?")
            ),
        }
    }
    Ok(())
}
