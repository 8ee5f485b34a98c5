//! The YAML node tree: a task file parsed into nodes that keep their byte spans.
//!
//! Built from yaml-rust2's event stream (its markers count characters; they are converted
//! to byte offsets here). Mapping keys are scalars; a key written twice in one mapping is
//! an error (`agimus::spec::duplicate_key`) and only its first value is kept. Anchors and
//! aliases are expanded. Scalars keep their text and whether they were plain (unquoted), so
//! that the deserializer can apply the YAML 1.2 core schema (`true`, `1`, `1.5e3`, `null`)
//! only to plain scalars.

// The error path is cold (parsing stops at the first syntax error): no need to box it.
#![allow(clippy::result_large_err)]

use yaml_rust2::parser::{Event, Parser};
use yaml_rust2::scanner::{Marker, TScalarStyle};

use super::diagnostic::{Code, Diagnostic};
use super::path::{DocPath, Segment};
use super::source::{SourceFile, Span};

/// What a node holds.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A scalar: its text, and whether it was written plain (unquoted, not a block scalar).
    Scalar {
        /// The scalar's value (escapes resolved).
        text: String,
        /// Plain scalars are typed by the core schema; quoted ones are always strings.
        plain: bool,
    },
    /// A sequence.
    Seq(Vec<Node>),
    /// A mapping, in source order, without duplicate keys.
    Map(Vec<Entry>),
}

/// One entry of a mapping.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The key text.
    pub key: String,
    /// Where the key is written.
    pub key_span: Span,
    /// The value.
    pub value: Node,
}

/// A node with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The content.
    pub value: Value,
    /// Where it is written (for block collections: from the first child to the last).
    pub span: Span,
}

impl Node {
    /// Whether this is a null scalar (empty, `~`, `null`) written plain.
    pub fn is_null(&self) -> bool {
        matches!(&self.value, Value::Scalar { text, plain: true }
            if matches!(text.as_str(), "" | "~" | "null" | "Null" | "NULL"))
    }

    /// The entry of a mapping node with this key.
    #[cfg(test)]
    pub fn entry(&self, key: &str) -> Option<&Entry> {
        match &self.value {
            Value::Map(entries) => entries.iter().find(|e| e.key == key),
            _ => None,
        }
    }

    /// The node at `path` and whether it exists; when it does not, the deepest existing
    /// ancestor. `key` asks for the key span of the last step rather than its value.
    pub fn locate(&self, path: &DocPath, key: bool) -> (Span, bool) {
        let mut node = self;
        let mut key_span = None;
        let segments = path.segments();
        for (i, seg) in segments.iter().enumerate() {
            let next = match (seg, &node.value) {
                (Segment::Key(k), Value::Map(entries)) => entries
                    .iter()
                    .find(|e| &e.key == k)
                    .map(|e| (Some(e.key_span), &e.value)),
                (Segment::Index(n), Value::Seq(items)) => items.get(*n).map(|n| (None, n)),
                _ => None,
            };
            match next {
                Some((ks, child)) => {
                    key_span = ks;
                    node = child;
                    if key && i + 1 == segments.len() {
                        if let Some(ks) = ks {
                            return (ks, true);
                        }
                    }
                }
                None => return (best_span(node, key_span), false),
            }
        }
        (best_span(node, key_span), true)
    }
}

/// The span to point at for a node: its own for scalars and flow collections, the key's
/// for block collections (a multi-line span is hard to read), else its first line.
fn best_span(node: &Node, key_span: Option<Span>) -> Span {
    match (&node.value, key_span) {
        (Value::Scalar { .. }, _) => node.span,
        (_, Some(ks)) if node.span.len() > 40 => ks,
        _ => node.span,
    }
}

/// Parses a whole YAML text into a tree. Duplicate keys are reported into `diagnostics`
/// (and the tree is still returned); a syntax error is returned as `Err`.
pub fn parse_yaml(
    source: &SourceFile,
    diagnostics: &mut Vec<Diagnostic>,
) -> Result<Node, Diagnostic> {
    let text = source.text();
    // yaml-rust2 is not expected to panic, but a task file checker must never crash on
    // input: a panic deep in the scanner becomes a syntax error at the start of the file.
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut builder = Builder {
            source,
            stack: Vec::new(),
            anchors: Vec::new(),
            root: None,
            documents: 0,
            diagnostics: Vec::new(),
        };
        let mut parser = Parser::new_from_str(text);
        loop {
            let (event, mark) = match parser.next_token() {
                Ok(x) => x,
                Err(e) => {
                    let at = byte_of(source, e.marker());
                    let d =
                        Diagnostic::error(Code::YamlSyntax, format!("invalid YAML: {}", e.info()))
                            .with_label("here")
                            .located(source, Some(Span::new(at, at + next_char_len(text, at))));
                    return Err(d);
                }
            };
            match builder.event(event, mark) {
                Ok(true) => break,
                Ok(false) => {}
                Err(d) => return Err(d),
            }
        }
        Ok((builder.root, builder.diagnostics))
    }));
    match run {
        Ok(Ok((root, diags))) => {
            diagnostics.extend(diags);
            Ok(root.unwrap_or(Node {
                value: Value::Scalar {
                    text: String::new(),
                    plain: true,
                },
                span: Span::new(0, 0),
            }))
        }
        Ok(Err(d)) => Err(d),
        Err(_) => Err(
            Diagnostic::error(Code::YamlSyntax, "invalid YAML (the parser failed)")
                .located(source, Some(Span::new(0, 0))),
        ),
    }
}

fn next_char_len(text: &str, at: usize) -> usize {
    text.get(at..)
        .and_then(|s| s.chars().next())
        .map_or(0, |c| if c == '\n' { 0 } else { c.len_utf8() })
}

fn byte_of(source: &SourceFile, mark: &Marker) -> usize {
    source.offset_of(mark.line().saturating_sub(1), mark.col())
}

enum Frame {
    Seq {
        start: usize,
        anchor: usize,
        items: Vec<Node>,
    },
    Map {
        start: usize,
        anchor: usize,
        entries: Vec<Entry>,
        /// A key read, waiting for its value.
        pending: Option<(String, Span)>,
    },
}

struct Builder<'a> {
    source: &'a SourceFile,
    stack: Vec<Frame>,
    anchors: Vec<(usize, Node)>,
    root: Option<Node>,
    documents: usize,
    diagnostics: Vec<Diagnostic>,
}

impl Builder<'_> {
    /// Handles one event; `Ok(true)` at the end of the stream.
    fn event(&mut self, event: Event, mark: Marker) -> Result<bool, Diagnostic> {
        let at = byte_of(self.source, &mark);
        match event {
            Event::StreamEnd => return Ok(true),
            Event::StreamStart | Event::Nothing | Event::DocumentEnd => {}
            Event::DocumentStart => {
                self.documents += 1;
                if self.documents > 1 {
                    return Err(Diagnostic::error(
                        Code::YamlSyntax,
                        "a task file holds one YAML document, found a second one",
                    )
                    .with_help("remove the `---` separator and the document after it")
                    .located(self.source, Some(Span::new(at, at + 3))));
                }
            }
            Event::Alias(id) => {
                let node = match self.anchors.iter().rev().find(|(a, _)| *a == id) {
                    Some((_, n)) => n.clone(),
                    None => {
                        return Err(Diagnostic::error(
                            Code::YamlSyntax,
                            "alias to an unknown anchor",
                        )
                        .located(self.source, Some(Span::new(at, at + 1))))
                    }
                };
                self.finish_node(node, 0)?;
            }
            Event::Scalar(text, style, anchor, _tag) => {
                let end = scalar_end(self.source.text(), at, &text, style);
                let node = Node {
                    value: Value::Scalar {
                        text,
                        plain: style == TScalarStyle::Plain,
                    },
                    span: Span::new(at, end),
                };
                self.finish_node(node, anchor)?;
            }
            Event::SequenceStart(anchor, _) => self.stack.push(Frame::Seq {
                start: at,
                anchor,
                items: Vec::new(),
            }),
            Event::MappingStart(anchor, _) => self.stack.push(Frame::Map {
                start: at,
                anchor,
                entries: Vec::new(),
                pending: None,
            }),
            Event::SequenceEnd | Event::MappingEnd => {
                let Some(frame) = self.stack.pop() else {
                    return Ok(false);
                };
                let text = self.source.text();
                let (start, anchor, value, last_end) = match frame {
                    Frame::Seq {
                        start,
                        anchor,
                        items,
                    } => {
                        let last = items.last().map(|n| n.span.end);
                        (start, anchor, Value::Seq(items), last)
                    }
                    Frame::Map {
                        start,
                        anchor,
                        entries,
                        ..
                    } => {
                        let last = entries.last().map(|e| e.value.span.end.max(e.key_span.end));
                        (start, anchor, Value::Map(entries), last)
                    }
                };
                let flow = matches!(text.as_bytes().get(start), Some(b'[' | b'{'));
                let end = if flow {
                    at + 1
                } else {
                    last_end.unwrap_or(start)
                };
                self.finish_node(
                    Node {
                        value,
                        span: Span::new(start, end),
                    },
                    anchor,
                )?;
            }
        }
        Ok(false)
    }

    /// A complete node: record its anchor and give it to its parent.
    fn finish_node(&mut self, node: Node, anchor: usize) -> Result<(), Diagnostic> {
        if anchor > 0 {
            self.anchors.push((anchor, node.clone()));
        }
        let path = self.current_path();
        match self.stack.last_mut() {
            None => self.root = Some(node),
            Some(Frame::Seq { items, .. }) => items.push(node),
            Some(Frame::Map {
                entries, pending, ..
            }) => match pending.take() {
                None => {
                    let key = match &node.value {
                        Value::Scalar { text, .. } => text.clone(),
                        _ => {
                            return Err(Diagnostic::error(
                                Code::YamlSyntax,
                                "mapping keys must be plain strings, not collections",
                            )
                            .with_path(path.to_string())
                            .located(self.source, Some(node.span)))
                        }
                    };
                    *pending = Some((key, node.span));
                }
                Some((key, key_span)) => {
                    if let Some(first) = entries.iter().find(|e| e.key == key) {
                        let (line, _) = self.source.line_col(first.key_span.start);
                        let d = Diagnostic::error(
                            Code::DuplicateKey,
                            format!("duplicate key `{key}`"),
                        )
                        .with_path(path.key(key.as_str()).to_string())
                        .with_label(format!("first defined on line {line}"))
                        .with_help(
                            "a key may appear once per mapping; this second value is ignored",
                        )
                        .located(self.source, Some(key_span));
                        self.diagnostics.push(d);
                    } else {
                        entries.push(Entry {
                            key,
                            key_span,
                            value: node,
                        });
                    }
                }
            },
        }
        Ok(())
    }

    /// The document path of the node being built (for duplicate-key messages).
    fn current_path(&self) -> DocPath {
        let mut path = DocPath::root();
        let n = self.stack.len();
        for (i, frame) in self.stack.iter().enumerate() {
            match frame {
                Frame::Seq { items, .. } => path = path.index(items.len()),
                Frame::Map { pending, .. } => {
                    if let Some((k, _)) = pending {
                        if i + 1 < n {
                            path = path.key(k.as_str());
                        }
                    }
                }
            }
        }
        path
    }
}

/// The byte end of a scalar starting at byte `start`.
fn scalar_end(text: &str, start: usize, value: &str, style: TScalarStyle) -> usize {
    let rest = text.get(start..).unwrap_or("");
    let line_end = rest.find('\n').unwrap_or(rest.len());
    match style {
        TScalarStyle::DoubleQuoted => {
            let mut escaped = false;
            for (i, c) in rest.char_indices().skip(1) {
                match c {
                    _ if escaped => escaped = false,
                    '\\' => escaped = true,
                    '"' => return start + i + 1,
                    _ => {}
                }
            }
            start + line_end
        }
        TScalarStyle::SingleQuoted => {
            let bytes = rest.as_bytes();
            let mut i = 1;
            while i < bytes.len() {
                if bytes[i] == b'\'' {
                    if bytes.get(i + 1) == Some(&b'\'') {
                        i += 2;
                        continue;
                    }
                    return start + i + 1;
                }
                i += 1;
            }
            start + line_end
        }
        TScalarStyle::Plain if rest.starts_with(value) => start + value.len(),
        _ if value.is_empty() => start,
        _ => {
            let line = &rest[..line_end];
            let line = line.find(" #").map_or(line, |i| &line[..i]);
            start + line.trim_end().len()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (Node, Vec<Diagnostic>) {
        let src = SourceFile::new("t.yaml", text);
        let mut diags = Vec::new();
        let node = parse_yaml(&src, &mut diags).expect("valid yaml");
        (node, diags)
    }

    #[test]
    fn spans_are_bytes_of_the_written_text() {
        let text = "a: 1\nbé: {c: \"x y\", d: [1, 2]}\n";
        let (root, diags) = parse(text);
        assert!(diags.is_empty());
        let (span, found) = root.locate(&DocPath::root().key("bé").key("c"), false);
        assert!(found);
        assert_eq!(&text[span.start..span.end], "\"x y\"");
        let (span, _) = root.locate(&DocPath::root().key("bé").key("d"), false);
        assert_eq!(&text[span.start..span.end], "[1, 2]");
        let (span, _) = root.locate(&DocPath::root().key("bé").key("d").index(1), false);
        assert_eq!(&text[span.start..span.end], "2");
        let (span, _) = root.locate(&DocPath::root().key("bé"), true);
        assert_eq!(&text[span.start..span.end], "bé");
    }

    #[test]
    fn duplicate_keys_are_reported_and_first_kept() {
        let (root, diags) = parse("x:\n  a: 1\n  a: 2\n");
        assert_eq!(diags.len(), 1);
        assert_eq!(diags[0].code, Code::DuplicateKey);
        assert_eq!(diags[0].path.as_deref(), Some("x.a"));
        assert_eq!((diags[0].line, diags[0].column), (Some(3), Some(3)));
        let x = root.entry("x").unwrap();
        assert_eq!(
            x.value.entry("a").unwrap().value.value,
            Value::Scalar {
                text: "1".into(),
                plain: true
            }
        );
    }

    #[test]
    fn syntax_errors_have_a_place() {
        let src = SourceFile::new("t.yaml", "a: [1, 2\nb: 3\n");
        let err = parse_yaml(&src, &mut Vec::new()).unwrap_err();
        assert_eq!(err.code, Code::YamlSyntax);
        assert!(err.line.is_some());
    }

    #[test]
    fn aliases_are_expanded() {
        let (root, _) = parse("a: &p {x: 1}\nb: *p\n");
        assert_eq!(
            root.entry("a").unwrap().value.value,
            root.entry("b").unwrap().value.value
        );
    }
}
