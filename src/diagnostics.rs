//! Printing task-file diagnostics: on stderr in the style [`crate::colour`] chose
//! (graphical, in colour or not, or plain lines), or one JSON document on stdout for
//! `--format json`.

use agimus_compiler::spec::{render_plain, Diagnostic};
use miette::{GraphicalReportHandler, GraphicalTheme};
use serde::Serialize;

use crate::cli::Format;
use crate::colour::{stderr_style, Style};
use crate::output::{errln, errprint, outln};
use crate::Failure;

/// The JSON form of a check: `{"valid": bool, "errors": n, "warnings": n, "diagnostics": [...]}`.
#[derive(Serialize)]
struct Report<'a> {
    file: String,
    valid: bool,
    errors: usize,
    warnings: usize,
    diagnostics: &'a [Diagnostic],
}

/// Prints `diagnostics` about `file` in `format`; `valid` says whether the task loaded.
pub fn print(
    file: &std::path::Path,
    diagnostics: &[Diagnostic],
    valid: bool,
    format: Format,
) -> Result<(), Failure> {
    match format {
        Format::Json => {
            let errors = diagnostics.iter().filter(|d| d.is_error()).count();
            let report = Report {
                file: file.display().to_string(),
                valid,
                errors,
                warnings: diagnostics.len() - errors,
                diagnostics,
            };
            match serde_json::to_string_pretty(&report) {
                Ok(text) => outln!("{text}"),
                Err(e) => errln!("agimus: cannot write the diagnostics as JSON: {e}"),
            }
        }
        Format::Text => {
            if diagnostics.is_empty() {
                return Ok(());
            }
            if let Style::Graphical { colour } = stderr_style() {
                let theme = if colour {
                    GraphicalTheme::unicode()
                } else {
                    GraphicalTheme::unicode_nocolor()
                };
                let handler = GraphicalReportHandler::new_themed(theme);
                let mut out = String::new();
                for d in diagnostics {
                    if handler.render_report(&mut out, d).is_err() {
                        out.push_str(&d.to_string());
                    }
                    out.push('\n');
                }
                errprint!("{out}");
            } else {
                errprint!("{}", render_plain(diagnostics));
            }
        }
    }
    Ok(())
}
