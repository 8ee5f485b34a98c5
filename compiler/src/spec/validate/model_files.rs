//! Model files named by a task: resolution (`package://`, `file://`, relative paths),
//! reading, and xacro expansion.
//!
//! A file that needs xacro ([`agimus_runtime::model::is_xacro`]: named `*.xacro`, or using
//! xacro elements or `${...}` substitutions; a plain URDF that keeps the xacro namespace
//! declaration does not) is expanded by the `xacro` program when it is on `PATH`, and
//! refused with that hint otherwise. An expanded description is embedded as text, so its
//! relative mesh paths resolve against the current directory, not the xacro file's (ROS
//! descriptions name their meshes `package://`).

use std::path::PathBuf;

use agimus_runtime::files::{read_text, InputKind};
use agimus_runtime::model::is_xacro;

use super::super::xacro::{expand, XacroFailure};
use super::{Checker, Code, Diagnostic, DocPath};
use crate::spec::options::{resolve_with, Unresolved};

/// A model file read for the task.
pub(super) struct ModelFile {
    /// The resolved path.
    pub path: PathBuf,
    /// Its text (expanded when it was a xacro file).
    pub text: String,
    /// Whether `text` is the output of xacro (then it is not the file's content).
    pub expanded: bool,
}

impl Checker<'_> {
    /// Resolves, reads and checks a model file named `uri` at `path` of the task (`what`:
    /// `"URDF"` or `"SRDF"`); reports what goes wrong and returns `None` then.
    pub(super) fn read_model_file(
        &mut self,
        uri: &str,
        what: &str,
        path: &DocPath,
    ) -> Option<ModelFile> {
        let file = match resolve_with(&self.resolver, uri, &self.dir) {
            Ok(f) => f,
            Err(Unresolved::Package { package, searched }) => {
                let searched: Vec<String> =
                    searched.iter().map(|p| p.display().to_string()).collect();
                let help = if searched.is_empty() {
                    "no package directory is configured: pass --package-path or set ROS_PACKAGE_PATH / AMENT_PREFIX_PATH".to_string()
                } else {
                    format!("searched: {}; pass --package-path or set ROS_PACKAGE_PATH / AMENT_PREFIX_PATH", searched.join(", "))
                };
                self.report(
                    Diagnostic::error(
                        Code::UnresolvedPackage,
                        format!("package `{package}` of `{uri}` not found"),
                    )
                    .with_label("unresolved package")
                    .with_help(help),
                    path,
                );
                return None;
            }
            Err(Unresolved::Unsupported) => {
                self.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("`{uri}` is not a file path, `file://` or `package://` URI"),
                    )
                    .with_label("unsupported URI"),
                    path,
                );
                return None;
            }
        };
        let text = match read_text(&file, InputKind::Model) {
            Ok(t) => t,
            Err(e) if e.is_not_found() => {
                self.report(
                    Diagnostic::error(
                        Code::MissingFile,
                        format!("{what} file `{uri}` does not exist"),
                    )
                    .with_label("no such file")
                    .with_help(format!(
                        "looked for {} (relative paths are relative to the task file)",
                        file.display()
                    )),
                    path,
                );
                return None;
            }
            Err(e) => {
                self.report(
                    Diagnostic::error(Code::Io, format!("cannot read {what} file `{uri}`: {e}"))
                        .with_label("unreadable")
                        .with_help(e.hint()),
                    path,
                );
                return None;
            }
        };
        if !is_xacro(Some(&file), &text) {
            return Some(ModelFile {
                path: file,
                text,
                expanded: false,
            });
        }
        match expand(self.xacro.as_deref(), &file) {
            Ok(text) => Some(ModelFile {
                path: file,
                text,
                expanded: true,
            }),
            Err(failure) => {
                let (message, help) = match failure {
                    XacroFailure::NotInstalled => (
                        format!("`{uri}` is a xacro file and the `xacro` program is not on PATH"),
                        format!(
                            "install it (`pip install xacro`, or ROS's xacro) so agimus expands it, or expand it yourself (`xacro {uri} > {}`) and name the result",
                            if what == "SRDF" { "out.srdf" } else { "out.urdf" }
                        ),
                    ),
                    XacroFailure::Spawn(e) => (
                        format!("`{uri}` is a xacro file and `xacro` cannot be started: {e}"),
                        "check the `xacro` program on PATH".to_string(),
                    ),
                    XacroFailure::Failed { status, message } => (
                        format!(
                            "xacro failed on `{uri}` (exit status {}): {message}",
                            status.map_or_else(|| "none".to_string(), |s| s.to_string())
                        ),
                        "run `xacro` on the file to see the whole message".to_string(),
                    ),
                    XacroFailure::NotText => (
                        format!("xacro's output for `{uri}` is not UTF-8 text"),
                        "check the file's encoding".to_string(),
                    ),
                };
                self.report(
                    Diagnostic::error(Code::XacroFile, message)
                        .with_label("xacro file")
                        .with_help(help),
                    path,
                );
                None
            }
        }
    }
}
