//! [`Diagnostic`]: one error or warning about a task file, with its place in the source.
//!
//! A diagnostic names the file, the byte span, the 1-based line and column (columns count
//! characters), the path in the document (`objects.box.handles.h1.link`) and, for unknown
//! names, the closest known names. It renders graphically through [`miette::Diagnostic`],
//! as plain text through [`render_plain`] (no colour, for snapshots and logs) and as JSON
//! through `serde` (for `agimus check --format json`). Every diagnostic carries a hint:
//! its own, or its [`Code`]'s ([`Code::hint`]). Rendering one costs the lines it shows, not
//! the size of the file (the source keeps a line index), so thousands of diagnostics about
//! a large file render in linear time.

use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

use miette::{
    GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteError, MietteSpanContents,
    SourceCode, SourceSpan, SpanContents,
};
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
    ($($(#[doc = $doc:literal])* $variant:ident => $text:literal, $hint:literal,)*) => {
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

            /// The hint given with a diagnostic of this kind that has none of its own.
            pub fn hint(self) -> &'static str {
                match self {
                    $(Code::$variant => $hint,)*
                }
            }
        }
    };
}

codes! {
    /// The file cannot be read.
    Io => "io", "check that the file exists, is a regular file and is readable",
    /// The YAML is malformed.
    YamlSyntax => "yaml_syntax", "check the indentation, the brackets and the quotes around this place",
    /// A mapping has the same key twice.
    DuplicateKey => "duplicate_key", "a key may appear once per mapping; remove one of the two",
    /// A key that the format does not know.
    UnknownKey => "unknown_key", "remove the key or correct its spelling (the format is in schemas/task.schema.json)",
    /// A value of the wrong type (a string where a number is expected, ...).
    InvalidType => "invalid_type", "write a value of the type this key expects (see schemas/task.schema.json)",
    /// A required field is missing.
    MissingField => "missing_field", "add the key (the README's tour of the task file shows every section)",
    /// A value of the right type but not acceptable (negative clearance, bad mask, ...).
    InvalidValue => "invalid_value", "correct the value (the README and schemas/task.schema.json give what is accepted)",
    /// `version` is not a supported version.
    UnsupportedVersion => "unsupported_version", "write `version: 1`, the only version",
    /// A URDF or SRDF file does not exist.
    MissingFile => "missing_file", "check the path; relative paths are relative to the task file",
    /// A `package://` URI names a package found on no package path.
    UnresolvedPackage => "unresolved_package", "add the directory holding the package with --package-path, or set ROS_PACKAGE_PATH",
    /// A xacro file was given where a URDF is expected.
    XacroFile => "xacro_file", "expand it first (`xacro model.urdf.xacro > model.urdf`) and name the result",
    /// A URDF cannot be parsed.
    InvalidUrdf => "invalid_urdf", "correct the URDF at the place the message names",
    /// An SRDF cannot be parsed.
    InvalidSrdf => "invalid_srdf", "correct the SRDF at the place the message names",
    /// A link name that the body's URDF does not have.
    UnknownLink => "unknown_link", "use a link of the body's URDF (`agimus model FILE` lists them)",
    /// A joint name that the body's URDF does not have (or a joint without one value).
    UnknownJoint => "unknown_joint", "use a joint of the body's URDF, written `<body>/<joint>` in the problem (`agimus model FILE` lists them)",
    /// A body (robot, object, environment) name that is not declared.
    UnknownBody => "unknown_body", "use the name of a robot, object or environment body declared in this file",
    /// A gripper name that is not declared.
    UnknownGripper => "unknown_gripper", "use a gripper declared under a robot or in its SRDF, written `<robot>/<gripper>`",
    /// A handle name that is not declared.
    UnknownHandle => "unknown_handle", "use a handle declared under an object or in its SRDF, written `<object>/<handle>`",
    /// A named SRDF group state that does not exist.
    UnknownGroupState => "unknown_group_state", "use a `<group_state>` of the robot's SRDF",
    /// One name used for two things (two bodies, a gripper and a handle, ...).
    DuplicateName => "duplicate_name", "give each body, gripper, handle, contact and link its own name",
    /// A gripper, handle or contact defined both in YAML and in the SRDF, differently.
    ConflictingDefinition => "conflicting_definition", "define it in one place: remove it from the YAML or from the SRDF",
    /// The same definition in YAML and in the SRDF (harmless, redundant).
    RedundantDefinition => "redundant_definition", "remove one of the two identical definitions",
    /// A rule pattern is not a valid regular expression.
    InvalidRegex => "invalid_regex", "patterns are regular expressions matched against whole names; escape special characters with a backslash",
    /// A rule pattern matches no gripper or handle.
    PatternMatchesNothing => "pattern_matches_nothing", "patterns are matched against whole qualified names such as `ur5/gripper` or `box/handle`",
    /// A contact polygon with fewer than 3 points or of zero area.
    DegeneratePolygon => "degenerate_polygon", "give at least 3 points enclosing a non-zero area",
    /// A contact polygon whose points are not in one plane.
    NonPlanarPolygon => "non_planar_polygon", "put every point of the polygon in one plane",
    /// A contact polygon that is not convex.
    NonConvexPolygon => "non_convex_polygon", "list the corners of a convex polygon in order around it",
    /// A contact polygon whose points turn clockwise seen from outside its body.
    ClockwisePolygon => "clockwise_polygon", "list the points counter-clockwise seen from outside the body (reverse their order)",
    /// A contact polygon that lies off (or cuts into) the collision geometry of its link.
    ContactOffGeometry => "contact_off_geometry", "put the polygon on the face of the link's collision geometry it stands for: the physical world rests bodies on their collision geometry, the plans on their contacts",
    /// A quaternion that is not of unit norm (it is normalised).
    NonUnitQuaternion => "non_unit_quaternion", "write a unit quaternion (x, y, z, w)",
    /// A joint value outside the joint's limits.
    OutOfLimits => "out_of_limits", "give a value within the joint's limits (`agimus model FILE` lists them)",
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
    source_code: Option<Arc<IndexedSource>>,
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

    /// Places the diagnostic at `span` of `source` (line, column, snippet, source code);
    /// without a help text of its own it gets its code's hint.
    pub fn located(mut self, source: &SourceFile, span: Option<Span>) -> Diagnostic {
        self.file = source.path().to_path_buf();
        self.source_code = Some(Arc::new(IndexedSource {
            name: source.path().display().to_string(),
            text: source.shared_text(),
            line_starts: source.shared_line_starts(),
        }));
        self.help.get_or_insert_with(|| self.code.hint().to_owned());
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

    /// Attaches a file without a place in it (e.g. a file that cannot be read); without a
    /// help text of its own it gets its code's hint.
    pub fn in_file(mut self, file: impl Into<PathBuf>) -> Diagnostic {
        self.file = file.into();
        self.help.get_or_insert_with(|| self.code.hint().to_owned());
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

/// A source text with its line index, as miette reads it: a span's lines are found by
/// binary search, so reading one costs its lines, not the text before it.
#[derive(Debug)]
struct IndexedSource {
    name: String,
    text: Arc<str>,
    line_starts: Arc<[usize]>,
}

impl IndexedSource {
    /// 0-based line of a byte offset.
    fn line_of(&self, offset: usize) -> usize {
        match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        }
    }
}

impl SourceCode for IndexedSource {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let (start, end) = (span.offset(), span.offset() + span.len());
        if end > self.text.len() {
            return Err(MietteError::OutOfBounds);
        }
        // The window: whole lines from the context before to the context after.
        let first = self.line_of(start).saturating_sub(context_lines_before);
        let last = self.line_of(end.saturating_sub(1).max(start)) + context_lines_after;
        let w0 = self.line_starts[first];
        let w1 = self
            .line_starts
            .get(last + 1)
            .copied()
            .unwrap_or(self.text.len());
        let window = &self.text[w0..w1];
        let local = SourceSpan::new((start - w0).into(), span.len());
        let c = window.read_span(&local, context_lines_before, context_lines_after)?;
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            c.data(),
            SourceSpan::new((c.span().offset() + w0).into(), c.span().len()),
            c.line() + first,
            c.column(),
            c.line_count(),
        )))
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
    fn every_code_has_a_hint_and_diagnostics_get_it() {
        for code in Code::ALL {
            assert!(code.hint().len() > 10, "{code} has no hint");
        }
        let src = SourceFile::new("task.yaml", "a: 1\n");
        let d = Diagnostic::error(Code::UnknownKey, "unknown key `a`")
            .located(&src, Some(Span::new(0, 1)));
        assert_eq!(d.help.as_deref(), Some(Code::UnknownKey.hint()));
        let own = Diagnostic::error(Code::UnknownKey, "x")
            .with_help("mine")
            .located(&src, None);
        assert_eq!(own.help.as_deref(), Some("mine"));
    }

    #[test]
    fn a_span_late_in_a_long_file_renders_its_own_lines() {
        let mut text = String::new();
        for i in 0..2000 {
            text.push_str(&format!("k{i}: {i}\n"));
        }
        text.push_str("bad: [x\n");
        let src = SourceFile::new("big.yaml", text.clone());
        let at = text.find("bad").unwrap();
        let d = Diagnostic::error(Code::UnknownKey, "unknown key `bad`")
            .located(&src, Some(Span::new(at, at + 3)));
        let out = render_plain(&[d]);
        assert!(out.contains("big.yaml:2001:1"), "{out}");
        assert!(out.contains("2001 │ bad: [x"), "{out}");
        assert!(out.contains("2000 │ k1999: 1999"), "{out}");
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
