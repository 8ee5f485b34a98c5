//! [`Diagnostic`]: one error or warning about a task file, with its place in the source.
//!
//! A diagnostic names the file, the byte span, the 1-based line and column (columns count
//! characters), the path in the document (`objects.box.handles.h1.link`) and, for unknown
//! names, the closest known names. It renders graphically through [`miette::Diagnostic`],
//! as plain text through [`render_plain`] (no colour, for snapshots and logs) and as JSON
//! through `serde` (for `agimus check --format json`).

use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, NamedSource, SourceCode};
use serde::Serialize;

use super::source::{SourceFile, Span};

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The task file is usable; something looks unintended.
    Warning,
    /// The task file cannot be compiled.
    Error,
}

macro_rules! codes {
    ($($(#[doc = $doc:literal])* $variant:ident => $text:literal,)*) => {
        /// Stable identifier of a kind of diagnostic, written `agimus::spec::<kind>`.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[non_exhaustive]
        pub enum Code {
            $($(#[doc = $doc])* $variant,)*
        }

        impl Code {
            /// Every code, in documentation order.
            pub const ALL: &'static [Code] = &[$(Code::$variant,)*];

            /// The code as written in diagnostics, e.g. `agimus::spec::unknown_link`.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Code::$variant => concat!("agimus::spec::", $text),)*
                }
            }
        }
    };
}

codes! {
    /// The file cannot be read.
    Io => "io",
    /// The YAML is malformed.
    YamlSyntax => "yaml_syntax",
    /// A mapping has the same key twice.
    DuplicateKey => "duplicate_key",
    /// A key that the format does not know.
    UnknownKey => "unknown_key",
    /// A value of the wrong type (a string where a number is expected, ...).
    InvalidType => "invalid_type",
    /// A required field is missing.
    MissingField => "missing_field",
    /// A value of the right type but not acceptable (negative clearance, bad mask, ...).
    InvalidValue => "invalid_value",
    /// `version` is not a supported version.
    UnsupportedVersion => "unsupported_version",
    /// A URDF or SRDF file does not exist.
    MissingFile => "missing_file",
    /// A `package://` URI names a package found on no package path.
    UnresolvedPackage => "unresolved_package",
    /// A xacro file was given where a URDF is expected.
    XacroFile => "xacro_file",
    /// A URDF cannot be parsed.
    InvalidUrdf => "invalid_urdf",
    /// An SRDF cannot be parsed.
    InvalidSrdf => "invalid_srdf",
    /// A link name that the body's URDF does not have.
    UnknownLink => "unknown_link",
    /// A joint name that the body's URDF does not have (or a joint without one value).
    UnknownJoint => "unknown_joint",
    /// A body (robot, object, environment) name that is not declared.
    UnknownBody => "unknown_body",
    /// A gripper name that is not declared.
    UnknownGripper => "unknown_gripper",
    /// A handle name that is not declared.
    UnknownHandle => "unknown_handle",
    /// A named SRDF group state that does not exist.
    UnknownGroupState => "unknown_group_state",
    /// One name used for two things (two bodies, a gripper and a handle, ...).
    DuplicateName => "duplicate_name",
    /// A gripper, handle or contact defined both in YAML and in the SRDF, differently.
    ConflictingDefinition => "conflicting_definition",
    /// The same definition in YAML and in the SRDF (harmless, redundant).
    RedundantDefinition => "redundant_definition",
    /// A rule pattern is not a valid regular expression.
    InvalidRegex => "invalid_regex",
    /// A rule pattern matches no gripper or handle.
    PatternMatchesNothing => "pattern_matches_nothing",
    /// A contact polygon with fewer than 3 points or of zero area.
    DegeneratePolygon => "degenerate_polygon",
    /// A contact polygon whose points are not in one plane.
    NonPlanarPolygon => "non_planar_polygon",
    /// A contact polygon that is not convex.
    NonConvexPolygon => "non_convex_polygon",
    /// A quaternion that is not of unit norm (it is normalised).
    NonUnitQuaternion => "non_unit_quaternion",
    /// A joint value outside the joint's limits.
    OutOfLimits => "out_of_limits",
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

/// One error or warning about a task file.
#[derive(Clone, Debug, Serialize, thiserror::Error)]
#[error("{message}")]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// Kind of diagnostic.
    pub code: Code,
    /// What is wrong, in one sentence.
    pub message: String,
    /// The file the span points into.
    pub file: PathBuf,
    /// Byte span in [`Diagnostic::file`] (`None` when the problem has no place, e.g. a file
    /// that cannot be read).
    pub span: Option<Span>,
    /// 1-based line of the span start.
    pub line: Option<usize>,
    /// 1-based column (in characters) of the span start.
    pub column: Option<usize>,
    /// Path in the document, e.g. `objects.box.handles.h1.link` (`None` at the top level).
    pub path: Option<String>,
    /// Short text shown under the span.
    pub label: Option<String>,
    /// Advice: how to fix it, with "did you mean ..." for unknown names.
    pub help: Option<String>,
    /// The closest known names for an unknown one, best first.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub suggestions: Vec<String>,
    /// The spanned source text.
    pub snippet: Option<String>,
    #[serde(skip)]
    source_code: Option<Arc<NamedSource<Arc<str>>>>,
}

impl Diagnostic {
    /// A new diagnostic with no place yet.
    pub fn new(severity: Severity, code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity,
            code,
            message: message.into(),
            file: PathBuf::new(),
            span: None,
            line: None,
            column: None,
            path: None,
            label: None,
            help: None,
            suggestions: Vec::new(),
            snippet: None,
            source_code: None,
        }
    }

    /// A new error.
    pub fn error(code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Error, code, message)
    }

    /// A new warning.
    pub fn warning(code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Warning, code, message)
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// Sets the document path.
    pub fn with_path(mut self, path: impl Into<String>) -> Diagnostic {
        let path = path.into();
        self.path = (!path.is_empty()).then_some(path);
        self
    }

    /// Sets the label under the span.
    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = Some(label.into());
        self
    }

    /// Sets the help text.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Sets the suggestions and, when there are some, a "did you mean" help text (appended
    /// to an existing help text).
    pub fn with_suggestions(mut self, suggestions: Vec<String>) -> Diagnostic {
        if let Some(text) = super::suggest::did_you_mean(&suggestions) {
            self.help = Some(match self.help.take() {
                Some(h) => format!("{text} {h}"),
                None => text,
            });
        }
        self.suggestions = suggestions;
        self
    }

    /// Places the diagnostic at `span` of `source` (line, column, snippet, source code).
    pub fn located(mut self, source: &SourceFile, span: Option<Span>) -> Diagnostic {
        self.file = source.path().to_path_buf();
        self.source_code = Some(Arc::new(NamedSource::new(
            source.path().display().to_string(),
            source.shared_text(),
        )));
        if let Some(span) = span {
            let span = source.clamp_span(span);
            let (line, column) = source.line_col(span.start);
            self.span = Some(span);
            self.line = Some(line);
            self.column = Some(column);
            self.snippet = Some(source.slice(span).to_string());
        }
        self
    }

    /// Attaches a file without a place in it (e.g. a file that cannot be read).
    pub fn in_file(mut self, file: impl Into<PathBuf>) -> Diagnostic {
        self.file = file.into();
        self
    }

    /// The message prefixed with the document path, as rendered.
    fn headline(&self) -> String {
        match &self.path {
            Some(p) => format!("{}: {}", p, self.message),
            None => self.message.clone(),
        }
    }
}

impl miette::Diagnostic for Diagnostic {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.code.as_str()))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.severity {
            Severity::Warning => miette::Severity::Warning,
            Severity::Error => miette::Severity::Error,
        })
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h.as_str()) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        match (&self.source_code, self.span) {
            (Some(s), Some(_)) => Some(s.as_ref() as &dyn SourceCode),
            _ => None,
        }
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.span?;
        let label = LabeledSpan::new_primary_with_span(
            Some(self.label.clone().unwrap_or_else(|| "here".to_string())),
            (span.start, span.len()),
        );
        Some(Box::new(std::iter::once(label)))
    }
}

/// A diagnostic rendered for display: the path-prefixed headline over the source excerpt.
struct Rendered<'a>(&'a Diagnostic, String);

impl fmt::Debug for Rendered<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.1)
    }
}

impl fmt::Display for Rendered<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.1)
    }
}

impl std::error::Error for Rendered<'_> {}

impl miette::Diagnostic for Rendered<'_> {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        miette::Diagnostic::code(self.0)
    }
    fn severity(&self) -> Option<miette::Severity> {
        miette::Diagnostic::severity(self.0)
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        miette::Diagnostic::help(self.0)
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        miette::Diagnostic::source_code(self.0)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        miette::Diagnostic::labels(self.0)
    }
}

/// Renders diagnostics as plain Unicode text without colour (for snapshots and logs),
/// each headline prefixed with its document path, separated by blank lines, with a
/// closing count line `N error(s), M warning(s)`.
pub fn render_plain(diagnostics: &[Diagnostic]) -> String {
    let handler = GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
        .with_width(100)
        .with_links(false);
    let mut out = String::new();
    for d in diagnostics {
        let rendered = Rendered(d, d.headline());
        if handler.render_report(&mut out, &rendered).is_err() {
            out.push_str(&d.headline());
            out.push('\n');
        }
        out.push('\n');
    }
    let errors = diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = diagnostics.len() - errors;
    out.push_str(&format!(
        "{errors} error{}, {warnings} warning{}\n",
        if errors == 1 { "" } else { "s" },
        if warnings == 1 { "" } else { "s" }
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_prefixed_and_distinct() {
        let mut seen = std::collections::HashSet::new();
        for code in Code::ALL {
            assert!(code.as_str().starts_with("agimus::spec::"));
            assert!(seen.insert(code.as_str()));
        }
    }

    #[test]
    fn renders_span_line_and_help() {
        let src = SourceFile::new("task.yaml", "version: 2\nname: x\n");
        let d = Diagnostic::error(Code::UnsupportedVersion, "unsupported version 2")
            .with_path("version")
            .with_help("the only version is 1")
            .located(&src, Some(Span::new(9, 10)));
        assert_eq!((d.line, d.column), (Some(1), Some(10)));
        let text = render_plain(&[d]);
        assert!(text.contains("agimus::spec::unsupported_version"), "{text}");
        assert!(text.contains("version: unsupported version 2"), "{text}");
        assert!(text.contains("task.yaml:1:10"), "{text}");
        assert!(text.contains("the only version is 1"), "{text}");
        assert!(text.ends_with("1 error, 0 warnings\n"), "{text}");
    }
}
