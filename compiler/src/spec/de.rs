//! A `serde::Deserializer` over the YAML node tree ([`super::yaml::Node`]).
//!
//! It does three things plain YAML deserializers do not:
//! - every error carries the span and document path of the node it is about;
//! - `deserialize_struct` reports **every** unknown key (with the closest field names) into
//!   a shared collector and skips it, instead of failing on the first;
//! - a [`super::tolerant::Tolerant`] value that fails is recorded in the collector and
//!   replaced by `Tolerant::Invalid`, so one bad item does not hide errors in the others.
//!
//! Plain scalars follow the YAML 1.2 core schema (`null`, `true`, `12`, `-1.5e3`, `.inf`);
//! quoted scalars are strings.

use std::cell::RefCell;
use std::fmt;

use serde::de::{self, DeserializeSeed, IntoDeserializer, Unexpected, Visitor};

use super::diagnostic::{Code, Diagnostic};
use super::path::DocPath;
use super::source::{SourceFile, Span};
use super::suggest::closest_names;
use super::yaml::{Entry, Node, Value};

/// Name of the newtype struct by which [`super::tolerant::Tolerant`] asks for recovery.
pub(crate) const TOLERANT: &str = "$agimus::spec::Tolerant";
/// Display text of the error that says "already recorded in the collector".
pub(crate) const REPORTED: &str = "$agimus::spec::reported";

/// A deserialization error, placed at a node.
#[derive(Debug)]
pub struct DeError {
    code: Code,
    message: String,
    help: Option<String>,
    suggestions: Vec<String>,
    place: Option<(Span, DocPath)>,
}

impl DeError {
    fn new(code: Code, message: String) -> DeError {
        DeError {
            code,
            message,
            help: None,
            suggestions: Vec::new(),
            place: None,
        }
    }

    fn reported() -> DeError {
        DeError::new(Code::InvalidValue, REPORTED.to_string())
    }

    fn is_reported(&self) -> bool {
        self.message == REPORTED
    }

    /// Turns the error into a diagnostic of `source`.
    fn into_diagnostic(self, source: &SourceFile) -> Diagnostic {
        let (span, path) = self.place.unwrap_or_default();
        let mut d = Diagnostic::error(self.code, self.message).with_path(path.to_string());
        if let Some(h) = self.help {
            d = d.with_help(h);
        }
        d.with_suggestions(self.suggestions)
            .located(source, Some(span))
    }
}

impl fmt::Display for DeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for DeError {}

impl de::Error for DeError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        DeError::new(Code::InvalidValue, msg.to_string())
    }

    fn invalid_type(unexp: Unexpected<'_>, exp: &dyn de::Expected) -> Self {
        let found = match unexp {
            Unexpected::Unit => "nothing (null)".to_string(),
            Unexpected::Map => "a mapping".to_string(),
            Unexpected::Seq => "a sequence".to_string(),
            other => other.to_string(),
        };
        DeError::new(Code::InvalidType, format!("expected {exp}, found {found}"))
    }

    fn invalid_value(unexp: Unexpected<'_>, exp: &dyn de::Expected) -> Self {
        DeError::new(
            Code::InvalidValue,
            format!("invalid value {unexp}, expected {exp}"),
        )
    }

    fn invalid_length(len: usize, exp: &dyn de::Expected) -> Self {
        DeError::new(
            Code::InvalidValue,
            format!(
                "expected {exp}, found {len} element{}",
                if len == 1 { "" } else { "s" }
            ),
        )
    }

    fn unknown_variant(variant: &str, expected: &'static [&'static str]) -> Self {
        let mut e = DeError::new(
            Code::InvalidValue,
            format!(
                "unknown value `{variant}`, expected one of {}",
                quoted_list(expected)
            ),
        );
        e.suggestions = closest_names(variant, expected.iter().copied());
        e
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        let mut e = DeError::new(Code::UnknownKey, format!("unknown key `{field}`"));
        e.suggestions = closest_names(field, expected.iter().copied());
        e
    }

    fn missing_field(field: &'static str) -> Self {
        DeError::new(
            Code::MissingField,
            format!("missing required key `{field}`"),
        )
    }
}

fn quoted_list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Shared state of one deserialization: the source and the collected diagnostics.
pub struct Context<'s> {
    source: &'s SourceFile,
    diagnostics: RefCell<Vec<Diagnostic>>,
}

impl<'s> Context<'s> {
    /// A context for deserializing nodes of `source`.
    pub fn new(source: &'s SourceFile) -> Context<'s> {
        Context {
            source,
            diagnostics: RefCell::new(Vec::new()),
        }
    }

    /// The diagnostics collected so far.
    pub fn into_diagnostics(self) -> Vec<Diagnostic> {
        self.diagnostics.into_inner()
    }

    fn push(&self, d: Diagnostic) {
        self.diagnostics.borrow_mut().push(d);
    }
}

/// Deserializes a `T` from the root node; errors that no `Tolerant` caught are recorded
/// too, and give `None`.
pub fn from_node<'de, T: de::Deserialize<'de>>(node: &'de Node, ctx: &Context<'_>) -> Option<T> {
    let de = NodeDeserializer {
        node,
        key_span: None,
        path: DocPath::root(),
        ctx,
        recover: false,
    };
    match T::deserialize(de) {
        Ok(v) => Some(v),
        Err(e) => {
            if !e.is_reported() {
                ctx.push(e.into_diagnostic(ctx.source));
            }
            None
        }
    }
}

/// A deserializer for one node.
struct NodeDeserializer<'de, 'c, 's> {
    node: &'de Node,
    /// Span of the key this node is the value of.
    key_span: Option<Span>,
    path: DocPath,
    ctx: &'c Context<'s>,
    /// Record a failure in the collector and return [`REPORTED`] (a `Tolerant` asked).
    recover: bool,
}

impl<'de, 'c, 's> NodeDeserializer<'de, 'c, 's> {
    fn child(&self, node: &'de Node, key_span: Option<Span>, path: DocPath) -> Self {
        NodeDeserializer {
            node,
            key_span,
            path,
            ctx: self.ctx,
            recover: false,
        }
    }

    /// The span an error about this node points at.
    fn error_span(&self) -> Span {
        match (&self.node.value, self.key_span) {
            (Value::Scalar { .. }, _) => self.node.span,
            (_, Some(ks)) if self.node.span.len() > 40 || self.node.span.is_empty() => ks,
            _ => self.node.span,
        }
    }

    /// Places an unplaced error at this node; records it if this node recovers.
    fn finish<T>(&self, result: Result<T, DeError>) -> Result<T, DeError> {
        result.map_err(|mut e| {
            if e.place.is_none() && !e.is_reported() {
                e.place = Some((self.error_span(), self.path.clone()));
            }
            if self.recover && !e.is_reported() {
                self.ctx.push(e.into_diagnostic(self.ctx.source));
                DeError::reported()
            } else {
                e
            }
        })
    }

    fn scalar(&self) -> Option<(&'de str, bool)> {
        match &self.node.value {
            Value::Scalar { text, plain } => Some((text.as_str(), *plain)),
            _ => None,
        }
    }

    fn unexpected(&self) -> Unexpected<'de> {
        match &self.node.value {
            _ if self.node.is_null() => Unexpected::Unit,
            Value::Scalar { text, .. } => {
                match (self.scalar().and_then(|(t, p)| p.then(|| core_scalar(t)))).flatten() {
                    Some(Core::Bool(b)) => Unexpected::Bool(b),
                    Some(Core::Int(i)) => Unexpected::Signed(i),
                    Some(Core::Float(f)) => Unexpected::Float(f),
                    _ => Unexpected::Str(text),
                }
            }
            Value::Seq(_) => Unexpected::Seq,
            Value::Map(_) => Unexpected::Map,
        }
    }

    fn number<V: Visitor<'de>>(&self, visitor: V, integer: bool) -> Result<V::Value, DeError> {
        match self.scalar() {
            Some((text, true)) => match core_scalar(text) {
                Some(Core::Int(i)) => visitor.visit_i64(i),
                Some(Core::UInt(u)) => visitor.visit_u64(u),
                Some(Core::Float(f)) if !integer => visitor.visit_f64(f),
                _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
            },
            _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
        }
    }

    fn map_access(
        &self,
        entries: &'de [Entry],
        fields: Option<&'static [&'static str]>,
    ) -> MapAccess<'de, 'c, 's> {
        let kept: Vec<&'de Entry> = match fields {
            None => entries.iter().collect(),
            Some(fields) => entries
                .iter()
                .filter(|e| {
                    if fields.contains(&e.key.as_str()) {
                        return true;
                    }
                    let suggestions = closest_names(&e.key, fields.iter().copied());
                    let d = Diagnostic::error(Code::UnknownKey, format!("unknown key `{}`", e.key))
                        .with_path(self.path.key(e.key.as_str()).to_string())
                        .with_label("not a known key")
                        .with_help(format!("known keys here: {}", quoted_list(fields)))
                        .with_suggestions(suggestions)
                        .located(self.ctx.source, Some(e.key_span));
                    self.ctx.push(d);
                    false
                })
                .collect(),
        };
        MapAccess {
            entries: kept.into_iter(),
            value: None,
            parent: self.child(self.node, self.key_span, self.path.clone()),
        }
    }
}

/// A plain scalar typed by the YAML 1.2 core schema.
enum Core {
    Null,
    Bool(bool),
    Int(i64),
    UInt(u64),
    Float(f64),
}

fn core_scalar(text: &str) -> Option<Core> {
    match text {
        "" | "~" | "null" | "Null" | "NULL" => return Some(Core::Null),
        "true" | "True" | "TRUE" => return Some(Core::Bool(true)),
        "false" | "False" | "FALSE" => return Some(Core::Bool(false)),
        ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => {
            return Some(Core::Float(f64::INFINITY))
        }
        "-.inf" | "-.Inf" | "-.INF" => return Some(Core::Float(f64::NEG_INFINITY)),
        ".nan" | ".NaN" | ".NAN" => return Some(Core::Float(f64::NAN)),
        _ => {}
    }
    let digits = text.strip_prefix(['-', '+']).unwrap_or(text);
    if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
        if let Ok(i) = text.parse::<i64>() {
            return Some(Core::Int(i));
        }
        if let Ok(u) = text.trim_start_matches('+').parse::<u64>() {
            return Some(Core::UInt(u));
        }
    }
    for (prefix, radix) in [("0x", 16), ("0o", 8)] {
        if let Some(h) = text.strip_prefix(prefix) {
            if let Ok(i) = i64::from_str_radix(h, radix) {
                return Some(Core::Int(i));
            }
        }
    }
    let looks_numeric = digits
        .bytes()
        .next()
        .is_some_and(|b| b.is_ascii_digit() || b == b'.')
        && digits
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'-' | b'+'));
    if looks_numeric {
        if let Ok(f) = text.parse::<f64>() {
            return Some(Core::Float(f));
        }
    }
    None
}

macro_rules! forward_number {
    ($($method:ident => $integer:expr,)*) => {
        $(fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
            let r = self.number(visitor, $integer);
            self.finish(r)
        })*
    };
}

impl<'de> de::Deserializer<'de> for NodeDeserializer<'de, '_, '_> {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let r = match &self.node.value {
            Value::Scalar { text, plain: true } => match core_scalar(text) {
                Some(Core::Null) => visitor.visit_unit(),
                Some(Core::Bool(b)) => visitor.visit_bool(b),
                Some(Core::Int(i)) => visitor.visit_i64(i),
                Some(Core::UInt(u)) => visitor.visit_u64(u),
                Some(Core::Float(f)) => visitor.visit_f64(f),
                None => visitor.visit_str(text),
            },
            Value::Scalar { text, plain: false } => visitor.visit_str(text),
            Value::Seq(items) => visitor.visit_seq(SeqAccess {
                items: items.iter().enumerate(),
                parent: self.child(self.node, self.key_span, self.path.clone()),
            }),
            Value::Map(entries) => visitor.visit_map(self.map_access(entries, None)),
        };
        self.finish(r)
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let r = match self.scalar() {
            Some((t, true)) => match core_scalar(t) {
                Some(Core::Bool(b)) => visitor.visit_bool(b),
                _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
            },
            _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
        };
        self.finish(r)
    }

    forward_number! {
        deserialize_i8 => true, deserialize_i16 => true, deserialize_i32 => true,
        deserialize_i64 => true, deserialize_u8 => true, deserialize_u16 => true,
        deserialize_u32 => true, deserialize_u64 => true, deserialize_f32 => false,
        deserialize_f64 => false,
    }

    fn deserialize_char<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let r = match &self.node.value {
            _ if self.node.is_null() => Err(de::Error::invalid_type(Unexpected::Unit, &visitor)),
            Value::Scalar { text, .. } => visitor.visit_str(text),
            _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
        };
        self.finish(r)
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_bytes<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_byte_buf<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        if self.node.is_null() {
            let r = visitor.visit_none();
            return self.finish(r);
        }
        let inner = self.child(self.node, self.key_span, self.path.clone());
        let r = visitor.visit_some(inner);
        self.finish(r)
    }

    fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let r = if self.node.is_null() {
            visitor.visit_unit()
        } else {
            Err(de::Error::invalid_type(self.unexpected(), &visitor))
        };
        self.finish(r)
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        self.deserialize_unit(visitor)
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        let mut inner = self.child(self.node, self.key_span, self.path.clone());
        inner.recover = name == TOLERANT;
        let r = visitor.visit_newtype_struct(inner);
        self.finish(r)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let r = match &self.node.value {
            Value::Seq(items) => visitor.visit_seq(SeqAccess {
                items: items.iter().enumerate(),
                parent: self.child(self.node, self.key_span, self.path.clone()),
            }),
            _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
        };
        self.finish(r)
    }

    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        // Fixed-size arrays (`xyz`, quaternions, polygon points, bound rows): serde reads
        // the first `len` items and would drop the others silently.
        if let Value::Seq(items) = &self.node.value {
            if items.len() > len {
                let r = Err(de::Error::invalid_length(items.len(), &visitor));
                return self.finish(r);
            }
        }
        self.deserialize_seq(visitor)
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _len: usize,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let r = match &self.node.value {
            Value::Map(entries) => visitor.visit_map(self.map_access(entries, None)),
            _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
        };
        self.finish(r)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        let r = match &self.node.value {
            Value::Map(entries) => visitor.visit_map(self.map_access(entries, Some(fields))),
            _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
        };
        self.finish(r)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        let r = match &self.node.value {
            Value::Scalar { text, .. } if !self.node.is_null() => {
                visitor.visit_enum(text.as_str().into_deserializer())
            }
            Value::Map(entries) if entries.len() == 1 => visitor.visit_enum(EnumAccess {
                entry: &entries[0],
                parent: self.child(self.node, self.key_span, self.path.clone()),
            }),
            _ => Err(de::Error::invalid_type(self.unexpected(), &visitor)),
        };
        self.finish(r)
    }

    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_unit()
    }
}

struct SeqAccess<'de, 'c, 's> {
    items: std::iter::Enumerate<std::slice::Iter<'de, Node>>,
    parent: NodeDeserializer<'de, 'c, 's>,
}

impl<'de> de::SeqAccess<'de> for SeqAccess<'de, '_, '_> {
    type Error = DeError;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, DeError> {
        match self.items.next() {
            None => Ok(None),
            Some((i, node)) => {
                let child = self.parent.child(node, None, self.parent.path.index(i));
                seed.deserialize(child).map(Some)
            }
        }
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

struct MapAccess<'de, 'c, 's> {
    entries: std::vec::IntoIter<&'de Entry>,
    value: Option<&'de Entry>,
    parent: NodeDeserializer<'de, 'c, 's>,
}

impl<'de> de::MapAccess<'de> for MapAccess<'de, '_, '_> {
    type Error = DeError;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, DeError> {
        match self.entries.next() {
            None => Ok(None),
            Some(entry) => {
                self.value = Some(entry);
                let key: de::value::StrDeserializer<'_, DeError> =
                    entry.key.as_str().into_deserializer();
                seed.deserialize(key).map(Some).map_err(|mut e| {
                    if e.place.is_none() {
                        e.place = Some((entry.key_span, self.parent.path.key(entry.key.as_str())));
                    }
                    e
                })
            }
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, DeError> {
        let entry = self
            .value
            .take()
            .ok_or_else(|| <DeError as de::Error>::custom("a value was asked before its key"))?;
        let child = self.parent.child(
            &entry.value,
            Some(entry.key_span),
            self.parent.path.key(entry.key.as_str()),
        );
        seed.deserialize(child)
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.entries.len())
    }
}

struct EnumAccess<'de, 'c, 's> {
    entry: &'de Entry,
    parent: NodeDeserializer<'de, 'c, 's>,
}

impl<'de, 'c, 's> de::EnumAccess<'de> for EnumAccess<'de, 'c, 's> {
    type Error = DeError;
    type Variant = NodeDeserializer<'de, 'c, 's>;

    fn variant_seed<V: DeserializeSeed<'de>>(
        self,
        seed: V,
    ) -> Result<(V::Value, Self::Variant), DeError> {
        let key: de::value::StrDeserializer<'_, DeError> =
            self.entry.key.as_str().into_deserializer();
        let v = seed.deserialize(key)?;
        let child = self.parent.child(
            &self.entry.value,
            Some(self.entry.key_span),
            self.parent.path.key(self.entry.key.as_str()),
        );
        Ok((v, child))
    }
}

impl<'de> de::VariantAccess<'de> for NodeDeserializer<'de, '_, '_> {
    type Error = DeError;

    fn unit_variant(self) -> Result<(), DeError> {
        de::Deserialize::deserialize(self)
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, DeError> {
        seed.deserialize(self)
    }

    fn tuple_variant<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value, DeError> {
        de::Deserializer::deserialize_seq(self, visitor)
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        de::Deserializer::deserialize_struct(self, "", fields, visitor)
    }
}
