//! The YAML node tree: a task file parsed into nodes that keep their byte spans.
//!
//! Built from yaml-rust2's event stream (its markers give lines and character columns;
//! they are converted to byte offsets here). Mapping keys are scalars; a key written twice
//! in one mapping is an error (`agimus::spec::duplicate_key`) and only its first value is
//! kept. Anchors and aliases are expanded. Scalars keep their text and whether they were
//! plain (unquoted), so that the deserializer can apply the YAML 1.2 core schema (`true`,
//! `1`, `1.5e3`, `null`) only to plain scalars.
//!
//! Bounds (a hostile file must not hang or exhaust the machine): parsing takes time linear
//! in the text; collections nest at most [`MAX_DEPTH`] levels; aliases expand to at most
//! [`MAX_ALIAS_NODES`] nodes in all; control characters (other than tab, line feed and
//! carriage return in the text, none at all in a scalar's value) are refused, a NUL byte
//! included.

// The error path is cold (parsing stops at the first syntax error): no need to box it.
#![allow(clippy::result_large_err)]

use std::collections::HashMap;

use yaml_rust2::parser::{Event, Parser};
use yaml_rust2::scanner::{Marker, TScalarStyle};

use super::diagnostic::{Code, Diagnostic};
use super::path::{DocPath, Segment};
use super::source::{SourceFile, Span};

/// Entries from which a mapping keeps an index of its keys.
const INDEXED_MAP: usize = 16;

/// Deepest nesting of collections accepted (a task file needs about 6).
pub const MAX_DEPTH: usize = 64;

/// Most nodes that aliases may expand to, in all (a task file needs a few hundred).
pub const MAX_ALIAS_NODES: usize = 100_000;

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
/// (and the tree is still returned); a syntax error or an exceeded bound is returned as
/// `Err`.
pub fn parse_yaml(
    source: &SourceFile,
    diagnostics: &mut Vec<Diagnostic>,
) -> Result<Node, Diagnostic> {
    let text = source.text();
    if let Some(d) = control_character(source) {
        return Err(d);
    }
    // yaml-rust2 is not expected to panic, but a task file checker must never crash on
    // input: a panic deep in the scanner becomes a syntax error at the start of the file.
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut builder = Builder {
            source,
            cursor: Cursor::default(),
            stack: Vec::new(),
            anchors: HashMap::new(),
            nodes: 0,
            alias_nodes: 0,
            root: None,
            documents: 0,
            diagnostics: Vec::new(),
        };
        let mut parser = Parser::new_from_str(text);
        loop {
            let (event, mark) = match parser.next_token() {
                Ok(x) => x,
                Err(e) => {
                    let at = builder.byte_of(e.marker());
                    let d = Diagnostic::error(
                        Code::YamlSyntax,
                        format!("invalid YAML: {}", e.info()),
                    )
                    .with_label("here")
                    .with_help(
                        "check the indentation, the brackets and the quotes around this place",
                    )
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
                .with_help(
                    "simplify the file around its last edit; the YAML reader could not read it",
                )
                .located(source, Some(Span::new(0, 0))),
        ),
    }
}

/// Whether `c` is a control character a task file may not hold in a value.
fn is_control(c: char) -> bool {
    c.is_control()
}

/// The first control character of the text that YAML does not allow (all but tab, line
/// feed and carriage return; a NUL byte would silently end the document).
fn control_character(source: &SourceFile) -> Option<Diagnostic> {
    let text = source.text();
    let (at, c) = text
        .char_indices()
        .find(|&(_, c)| is_control(c) && !matches!(c, '\t' | '\n' | '\r'))?;
    Some(
        Diagnostic::error(
            Code::YamlSyntax,
            format!("the control character U+{:04X} is not allowed in a task file", c as u32),
        )
        .with_label("control character")
        .with_help("a task file is printable text: remove the character (a NUL byte often means a binary file)")
        .located(source, Some(Span::new(at, at + c.len_utf8()))),
    )
}

fn next_char_len(text: &str, at: usize) -> usize {
    text.get(at..)
        .and_then(|s| s.chars().next())
        .map_or(0, |c| if c == '\n' { 0 } else { c.len_utf8() })
}

/// The byte offset `n` characters after byte `from` of `text`, stopping at the end of
/// the line.
fn advance(text: &str, from: usize, n: usize) -> usize {
    let rest = text.get(from..).unwrap_or("");
    let mut at = from;
    for c in rest.chars().take(n) {
        if c == '\n' {
            break;
        }
        at += c.len_utf8();
    }
    at
}

/// The last marker converted to a byte offset: markers come in increasing order on a line
/// almost always, so converting from the last one keeps the whole parse linear.
#[derive(Clone, Copy, Debug, Default)]
struct Cursor {
    line0: usize,
    col0: usize,
    byte: usize,
}

enum Frame {
    Seq {
        start: usize,
        anchor: usize,
        /// Nodes finished before this one started (to count the nodes of an anchor).
        nodes_before: usize,
        items: Vec<Node>,
    },
    Map {
        start: usize,
        anchor: usize,
        nodes_before: usize,
        entries: Vec<Entry>,
        /// Key text -> its entry, to find duplicates in constant time; made once the
        /// mapping has [`INDEXED_MAP`] entries (a small one is searched).
        keys: Option<HashMap<String, usize>>,
        /// A key read, waiting for its value.
        pending: Option<(String, Span)>,
    },
}

struct Builder<'a> {
    source: &'a SourceFile,
    cursor: Cursor,
    stack: Vec<Frame>,
    /// Anchor id -> its node and the number of nodes in it.
    anchors: HashMap<usize, (Node, usize)>,
    /// Nodes finished so far (aliases count the nodes they expand to).
    nodes: usize,
    /// Nodes expanded from aliases so far.
    alias_nodes: usize,
    root: Option<Node>,
    documents: usize,
    diagnostics: Vec<Diagnostic>,
}

impl Builder<'_> {
    /// The byte offset of a marker (0-based character column on a 1-based line).
    fn byte_of(&mut self, mark: &Marker) -> usize {
        let (line0, col0) = (mark.line().saturating_sub(1), mark.col());
        let c = self.cursor;
        let byte = if line0 == c.line0 && col0 >= c.col0 {
            // Only the part of the line between the two markers is walked.
            advance(self.source.text(), c.byte, col0 - c.col0)
        } else {
            self.source.offset_of(line0, col0)
        };
        self.cursor = Cursor { line0, col0, byte };
        byte
    }

    /// Handles one event; `Ok(true)` at the end of the stream.
    fn event(&mut self, event: Event, mark: Marker) -> Result<bool, Diagnostic> {
        let at = self.byte_of(&mark);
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
                let Some((node, size)) = self.anchors.get(&id) else {
                    return Err(
                        Diagnostic::error(Code::YamlSyntax, "alias to an unknown anchor")
                            .with_label("no anchor of this name before here")
                            .with_help(
                                "define the anchor (`&name`) before its first alias (`*name`)",
                            )
                            .located(self.source, Some(Span::new(at, at + 1))),
                    );
                };
                let size = *size;
                self.alias_nodes += size;
                if self.alias_nodes > MAX_ALIAS_NODES {
                    return Err(Diagnostic::error(
                        Code::YamlSyntax,
                        format!(
                            "aliases expand to more than {MAX_ALIAS_NODES} nodes (an alias bomb?)"
                        ),
                    )
                    .with_label("this alias goes over the bound")
                    .with_help("write the repeated values out, or alias smaller nodes")
                    .located(self.source, Some(Span::new(at, at + 1))));
                }
                let node = node.clone();
                // The alias's copy counts as its size (for anchors that contain it).
                self.nodes += size - 1;
                self.finish_node(node, 0)?;
            }
            Event::Scalar(text, style, anchor, _tag) => {
                let end = scalar_end(self.source.text(), at, &text, style);
                let span = Span::new(at, end);
                if let Some(c) = text.chars().find(|&c| is_control(c)) {
                    return Err(Diagnostic::error(
                        Code::InvalidValue,
                        format!(
                            "the text holds the control character U+{:04X}",
                            c as u32
                        ),
                    )
                    .with_path(self.current_path().to_string())
                    .with_label("control character")
                    .with_help("names, paths and patterns are printable text on one line: remove the escape")
                    .located(self.source, Some(span)));
                }
                let node = Node {
                    value: Value::Scalar {
                        text,
                        plain: style == TScalarStyle::Plain,
                    },
                    span,
                };
                self.finish_node(node, anchor)?;
            }
            Event::SequenceStart(anchor, _) | Event::MappingStart(anchor, _)
                if self.stack.len() >= MAX_DEPTH =>
            {
                let _ = anchor;
                return Err(Diagnostic::error(
                    Code::YamlSyntax,
                    format!("collections nest deeper than {MAX_DEPTH} levels"),
                )
                .with_path(self.current_path().to_string())
                .with_label("too deep")
                .with_help("a task file nests a few levels; look for unbalanced brackets")
                .located(
                    self.source,
                    Some(Span::new(at, at + next_char_len(self.source.text(), at))),
                ));
            }
            Event::SequenceStart(anchor, _) => self.stack.push(Frame::Seq {
                start: at,
                anchor,
                nodes_before: self.nodes,
                items: Vec::new(),
            }),
            Event::MappingStart(anchor, _) => self.stack.push(Frame::Map {
                start: at,
                anchor,
                nodes_before: self.nodes,
                entries: Vec::new(),
                keys: None,
                pending: None,
            }),
            Event::SequenceEnd | Event::MappingEnd => {
                let Some(frame) = self.stack.pop() else {
                    return Ok(false);
                };
                let text = self.source.text();
                let (start, anchor, nodes_before, value, last_end) = match frame {
                    Frame::Seq {
                        start,
                        anchor,
                        nodes_before,
                        items,
                    } => {
                        let last = items.last().map(|n| n.span.end);
                        (start, anchor, nodes_before, Value::Seq(items), last)
                    }
                    Frame::Map {
                        start,
                        anchor,
                        nodes_before,
                        entries,
                        ..
                    } => {
                        let last = entries.last().map(|e| e.value.span.end.max(e.key_span.end));
                        (start, anchor, nodes_before, Value::Map(entries), last)
                    }
                };
                let flow = matches!(text.as_bytes().get(start), Some(b'[' | b'{'));
                let end = if flow {
                    at + 1
                } else {
                    last_end.unwrap_or(start)
                };
                // The children were counted; `finish_node` counts this node.
                let size = self.nodes - nodes_before + 1;
                self.finish_sized(
                    Node {
                        value,
                        span: Span::new(start, end),
                    },
                    anchor,
                    size,
                )?;
            }
        }
        Ok(false)
    }

    /// A complete scalar or alias (one node): see [`Builder::finish_sized`].
    fn finish_node(&mut self, node: Node, anchor: usize) -> Result<(), Diagnostic> {
        self.finish_sized(node, anchor, 1)
    }

    /// A complete node of `size` nodes: record its anchor and give it to its parent.
    fn finish_sized(&mut self, node: Node, anchor: usize, size: usize) -> Result<(), Diagnostic> {
        self.nodes += 1;
        if anchor > 0 {
            let _ = self.anchors.insert(anchor, (node.clone(), size));
        }
        let in_key = matches!(self.stack.last(), Some(Frame::Map { pending: None, .. }));
        if in_key && !matches!(node.value, Value::Scalar { .. }) {
            return Err(Diagnostic::error(
                Code::YamlSyntax,
                "mapping keys must be plain strings, not collections",
            )
            .with_path(self.current_path().to_string())
            .with_help("write the key as a plain or quoted string")
            .located(self.source, Some(node.span)));
        }
        let duplicate = match self.stack.last() {
            Some(Frame::Map {
                entries,
                keys,
                pending: Some((key, _)),
                ..
            }) => match keys {
                Some(index) => index.get(key).map(|&i| entries[i].key_span),
                None => entries.iter().find(|e| e.key == *key).map(|e| e.key_span),
            },
            _ => None,
        };
        if let Some(first) = duplicate {
            let path = self.current_path();
            let Some(Frame::Map { pending, .. }) = self.stack.last_mut() else {
                return Ok(());
            };
            let Some((key, key_span)) = pending.take() else {
                return Ok(());
            };
            let (line, _) = self.source.line_col(first.start);
            let d = Diagnostic::error(Code::DuplicateKey, format!("duplicate key `{key}`"))
                .with_path(path.key(key.as_str()).to_string())
                .with_label(format!("first defined on line {line}"))
                .with_help("a key may appear once per mapping; this second value is ignored")
                .located(self.source, Some(key_span));
            self.diagnostics.push(d);
            return Ok(());
        }
        match self.stack.last_mut() {
            None => self.root = Some(node),
            Some(Frame::Seq { items, .. }) => items.push(node),
            Some(Frame::Map {
                entries,
                keys,
                pending,
                ..
            }) => match pending.take() {
                None => {
                    let key = match &node.value {
                        Value::Scalar { text, .. } => text.clone(),
                        _ => String::new(),
                    };
                    *pending = Some((key, node.span));
                }
                Some((key, key_span)) => {
                    if let Some(index) = keys {
                        let _ = index.insert(key.clone(), entries.len());
                    } else if entries.len() + 1 >= INDEXED_MAP {
                        let mut index: HashMap<String, usize> = entries
                            .iter()
                            .enumerate()
                            .map(|(i, e)| (e.key.clone(), i))
                            .collect();
                        let _ = index.insert(key.clone(), entries.len());
                        *keys = Some(index);
                    }
                    entries.push(Entry {
                        key,
                        key_span,
                        value: node,
                    });
                }
            },
        }
        Ok(())
    }

    /// The document path of the node being built (for messages; built only for them).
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
    // Found only when needed: a plain scalar is matched without walking its whole line.
    let line_end = || rest.find('\n').unwrap_or(rest.len());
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
            start + line_end()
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
            start + line_end()
        }
        TScalarStyle::Plain if rest.starts_with(value) => start + value.len(),
        _ if value.is_empty() => start,
        _ => {
            let line = &rest[..line_end()];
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
    fn duplicates_are_found_in_large_mappings_too() {
        let mut text = String::new();
        for i in 0..40 {
            text.push_str(&format!("k{i}: {i}\n"));
        }
        text.push_str("k3: again\nk39: again\n");
        let (root, diags) = parse(&text);
        assert_eq!(diags.len(), 2, "{diags:?}");
        assert!(diags.iter().all(|d| d.code == Code::DuplicateKey));
        let Value::Map(entries) = &root.value else {
            panic!("a mapping")
        };
        assert_eq!(entries.len(), 40);
    }

    #[test]
    fn hostile_structures_are_bounded() {
        let src = SourceFile::new(
            "t.yaml",
            format!("a: {}{}\n", "[".repeat(100), "]".repeat(100)),
        );
        let err = parse_yaml(&src, &mut Vec::new()).unwrap_err();
        assert!(err.message.contains("nest deeper"), "{}", err.message);
        let mut bomb = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for i in 1..8 {
            let p = i - 1;
            bomb.push_str(&format!("a{i}: &a{i} [*a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}]\n"));
        }
        let err = parse_yaml(&SourceFile::new("t.yaml", bomb), &mut Vec::new()).unwrap_err();
        assert!(err.message.contains("alias bomb"), "{}", err.message);
        for (text, what) in [("a: 1\0b: 2\n", "U+0000"), ("a: \"x\\u001by\"\n", "U+001B")] {
            let err = parse_yaml(&SourceFile::new("t.yaml", text), &mut Vec::new()).unwrap_err();
            assert!(err.message.contains(what), "{}", err.message);
            assert!(err.help.is_some());
        }
    }

    #[test]
    fn markers_on_one_long_line_map_to_their_bytes() {
        let mut text = String::from("q: [");
        for i in 0..5000 {
            text.push_str(&format!("{i}é, "));
        }
        text.push_str("0]\n");
        let (root, _) = parse(&text);
        let (span, found) = root.locate(&DocPath::root().key("q").index(4321), false);
        assert!(found);
        assert_eq!(&text[span.start..span.end], "4321é");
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
