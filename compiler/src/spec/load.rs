//! [`load`]: read, parse, deserialize and validate a task file in one call.

use std::path::Path;

use agimus_runtime::files::{read_text, InputKind, ReadError};

use super::de::{from_node, Context};
use super::diagnostic::{Code, Diagnostic};
use super::options::LoadOptions;
use super::source::SourceFile;
use super::task_file::TaskFile;
use super::validate::validate;
use super::yaml::parse_yaml;
use crate::ir::{TaskIr, Validated};

/// The result of loading: the validated task with its warnings, or every diagnostic found
/// (errors and warnings, in source order) when there is at least one error.
pub type LoadResult = Result<(Validated<TaskIr>, Vec<Diagnostic>), Vec<Diagnostic>>;

/// Loads the task file at `path`: reads it, parses the YAML, checks the format and the
/// models it names, and builds the IR.
pub fn load(path: &Path, options: &LoadOptions) -> LoadResult {
    match read_task_file(path) {
        Ok(source) => load_source(&source, options),
        Err(d) => Err(vec![*d]),
    }
}

/// Reads a task file within its bounds (a regular file of at most 64 MiB of UTF-8 text; a
/// byte-order mark is dropped), or the diagnostic saying why it cannot be read.
pub fn read_task_file(path: &Path) -> Result<SourceFile, Box<Diagnostic>> {
    match read_text(path, InputKind::Task) {
        Ok(text) => Ok(SourceFile::new(path, text)),
        Err(e) => {
            let mut d = Diagnostic::error(Code::Io, format!("cannot read the task file: {e}"))
                .with_help(e.hint())
                .in_file(path);
            if let ReadError::NotUtf8 { line, column, .. } = e {
                d.line = Some(line);
                d.column = Some(column);
            }
            Err(Box::new(d))
        }
    }
}

/// Loads a task file already in memory (`source.path()` locates the relative model paths).
pub fn load_source(source: &SourceFile, options: &LoadOptions) -> LoadResult {
    if let Some(d) = xml_instead_of_task(source) {
        return Err(vec![d]);
    }
    let (file, mut diagnostics, root) = parse_source(source);
    let (Some(file), Some(root)) = (file, root) else {
        sort(&mut diagnostics);
        return Err(diagnostics);
    };
    let (ir, more) = validate(&file, source, &root, options);
    diagnostics.extend(more);
    sort(&mut diagnostics);
    match ir {
        Some(ir) if !diagnostics.iter().any(Diagnostic::is_error) => {
            Ok((Validated::new_unchecked(ir), diagnostics))
        }
        _ => Err(diagnostics),
    }
}

/// Parses and deserializes a task file without looking at its models: the file as written
/// (`None` when the YAML or its top level is unusable) and the diagnostics found so far.
pub fn parse_task(source: &SourceFile) -> (Option<TaskFile>, Vec<Diagnostic>) {
    let (file, mut diagnostics, _) = parse_source(source);
    sort(&mut diagnostics);
    (file, diagnostics)
}

/// The error for a robot description (URDF, SRDF, xacro: XML) given where a task file is
/// expected, instead of the YAML syntax error it would give.
fn xml_instead_of_task(source: &SourceFile) -> Option<Diagnostic> {
    let text = source.text().trim_start_matches('\u{feff}').trim_start();
    if !text.starts_with('<') {
        return None;
    }
    let root = roxmltree::Document::parse(text)
        .ok()
        .map(|d| d.root_element().tag_name().name().to_owned());
    let what = match root.as_deref() {
        Some("robot") => {
            let ext = source
                .path()
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("");
            match ext {
                "srdf" => "an SRDF (a robot's semantic description)",
                "xacro" => "a xacro robot description",
                _ => "a URDF (a robot description)",
            }
        }
        _ => "an XML document",
    };
    Some(
        Diagnostic::error(
            Code::YamlSyntax,
            format!("`{}` is {what}, not a task file", source.path().display()),
        )
        .with_label("XML, not YAML")
        .with_help("a task file is YAML that names its models (`robots: {r: {urdf: FILE}}`); `agimus model FILE` prints a URDF's joints and frames")
        .located(source, Some(super::source::Span::new(0, 0))),
    )
}

fn parse_source(
    source: &SourceFile,
) -> (Option<TaskFile>, Vec<Diagnostic>, Option<super::yaml::Node>) {
    let mut diagnostics = Vec::new();
    let root = match parse_yaml(source, &mut diagnostics) {
        Ok(root) => root,
        Err(d) => {
            diagnostics.push(d);
            return (None, diagnostics, None);
        }
    };
    let ctx = Context::new(source);
    let file: Option<TaskFile> = if root.is_null() {
        None
    } else {
        from_node(&root, &ctx)
    };
    diagnostics.extend(ctx.into_diagnostics());
    if root.is_null() {
        diagnostics.push(
            Diagnostic::error(Code::MissingField, "the task file is empty")
                .with_help("start the file with `version: 1`")
                .located(source, Some(super::source::Span::new(0, 0))),
        );
    }
    (file, diagnostics, Some(root))
}

/// Source order (by span start), diagnostics without a span first; stable otherwise.
fn sort(diagnostics: &mut [Diagnostic]) {
    diagnostics.sort_by_key(|d| d.span.map_or(0, |s| s.start));
}
