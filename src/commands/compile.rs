//! `agimus compile TASK -o DIR`: write the artifact, graph.dot and graph.svg.

use agimus_compiler::emit::{write_artifact, EmitOptions};
use agimus_compiler::{compile, CompileOptions};
use serde::Serialize;

use crate::cli::{CompileArgs, Format};
use crate::commands::check::load_task;
use crate::Failure;

#[derive(Serialize)]
struct Output<'a> {
    artifact: String,
    dot: Option<String>,
    svg: Option<String>,
    summary: &'a agimus_compiler::CompileSummary,
}

/// Runs `agimus compile`.
pub fn run(args: &CompileArgs) -> Result<(), Failure> {
    let task = load_task(&args.task, &args.input, Format::Text)?;
    let compiled = compile(&task, &CompileOptions::default())
        .map_err(|e| Failure::Error(format!("cannot compile `{}`: {e}", args.task.display())))?;
    let files = write_artifact(&compiled, &args.output, &EmitOptions::default())
        .map_err(|e| Failure::Error(e.to_string()))?;
    match args.format {
        Format::Text => {
            println!("{}", compiled.summary);
            println!("wrote {}", files.artifact.display());
            for path in files.dot.iter().chain(files.svg.iter()) {
                println!("wrote {}", path.display());
            }
        }
        Format::Json => {
            let output = Output {
                artifact: files.artifact.display().to_string(),
                dot: files.dot.as_ref().map(|p| p.display().to_string()),
                svg: files.svg.as_ref().map(|p| p.display().to_string()),
                summary: &compiled.summary,
            };
            let text = serde_json::to_string_pretty(&output)
                .map_err(|e| Failure::Error(format!("cannot write the summary as JSON: {e}")))?;
            println!("{text}");
        }
    }
    Ok(())
}
