//! [`Document`]: a YAML document of another format than the task file (a deployment file),
//! read with the task file's machinery, so its diagnostics are the same: every unknown key
//! with the closest known names, every type error and missing field, each with its file,
//! line, column and document path.
//!
//! Invariant: a [`Document`] holds the parsed tree of its source; every diagnostic it makes
//! is placed in that source (at the node of a document path, or its deepest existing
//! ancestor).

use std::path::Path;

use agimus_runtime::files::{read_text, InputKind, ReadError};
use serde::de::DeserializeOwned;

use super::de::{from_node, Context};
use super::diagnostic::{Code, Diagnostic};
use super::path::DocPath;
use super::source::{SourceFile, Span};
use super::yaml::{parse_yaml, Node};

/// A parsed YAML document and its source.
pub struct Document {
    source: SourceFile,
    root: Node,
}

impl Document {
    /// Reads and parses the document at `path` (`what` names it in messages, e.g. "the
    /// deployment file").
    pub fn read(path: &Path, what: &str) -> Result<Document, Vec<Diagnostic>> {
        let text = read_text(path, InputKind::Task).map_err(|e| {
            let mut d = Diagnostic::error(Code::Io, format!("cannot read {what}: {e}"))
                .with_help(e.hint())
                .in_file(path);
            if let ReadError::NotUtf8 { line, column, .. } = e {
                d.line = Some(line);
                d.column = Some(column);
            }
            vec![d]
        })?;
        Document::parse(SourceFile::new(path, text), what)
    }

    /// Parses `source` (duplicate keys and syntax errors are diagnostics).
    pub fn parse(source: SourceFile, what: &str) -> Result<Document, Vec<Diagnostic>> {
        let mut diagnostics = Vec::new();
        let root = match parse_yaml(&source, &mut diagnostics) {
            Ok(root) => root,
            Err(d) => {
                diagnostics.push(d);
                return Err(diagnostics);
            }
        };
        if root.is_null() {
            diagnostics.push(
                Diagnostic::error(Code::MissingField, format!("{what} is empty"))
                    .with_help("start the file with `version: 1`")
                    .located(&source, Some(Span::new(0, 0))),
            );
        }
        if diagnostics.iter().any(Diagnostic::is_error) {
            return Err(diagnostics);
        }
        Ok(Document { source, root })
    }

    /// The document as a `T`, or every diagnostic its deserialization found.
    pub fn deserialize<T: DeserializeOwned>(&self) -> Result<T, Vec<Diagnostic>> {
        let ctx = Context::new(&self.source);
        let value: Option<T> = from_node(&self.root, &ctx);
        let diagnostics = ctx.into_diagnostics();
        match value {
            Some(v) if !diagnostics.iter().any(Diagnostic::is_error) => Ok(v),
            _ => Err(diagnostics),
        }
    }

    /// An error about the node at `path` (its key when `key`), placed in the source.
    pub fn error_at(&self, path: &DocPath, key: bool, message: impl Into<String>) -> Diagnostic {
        let (span, _) = self.root.locate(path, key);
        Diagnostic::error(Code::InvalidValue, message)
            .with_path(path.to_string())
            .located(&self.source, Some(span))
    }

    /// The source.
    pub fn source(&self) -> &SourceFile {
        &self.source
    }
}
