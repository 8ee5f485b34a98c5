//! [`SourceFile`] and [`Span`]: the text of a task file and byte ranges into it.
//!
//! Conventions: spans are half-open byte ranges `[start, end)` into the UTF-8 text; lines
//! and columns are 1-based, columns count characters (not bytes) from the start of the line.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;

/// A half-open byte range `[start, end)` in a source text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// A span from `start` to `end` (bytes); `end` is clamped to be at least `start`.
    pub fn new(start: usize, end: usize) -> Span {
        Span {
            start,
            end: end.max(start),
        }
    }

    /// Length in bytes.
    pub fn len(&self) -> usize {
        self.end - self.start
    }

    /// Whether the span covers no byte.
    pub fn is_empty(&self) -> bool {
        self.end == self.start
    }
}

/// A source text with its path and a line index.
#[derive(Clone, Debug)]
pub struct SourceFile {
    path: PathBuf,
    text: Arc<str>,
    /// Byte offset of the start of every line.
    line_starts: Arc<[usize]>,
}

impl SourceFile {
    /// Wraps a text read from `path`.
    pub fn new(path: impl Into<PathBuf>, text: impl Into<Arc<str>>) -> SourceFile {
        let text: Arc<str> = text.into();
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        SourceFile {
            path: path.into(),
            text,
            line_starts: line_starts.into(),
        }
    }

    /// The path the text was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The text, shared.
    pub fn shared_text(&self) -> Arc<str> {
        self.text.clone()
    }

    /// The byte offsets of the line starts, shared.
    pub(crate) fn shared_line_starts(&self) -> Arc<[usize]> {
        self.line_starts.clone()
    }

    /// Clamps a byte offset into the text and onto a character boundary (moving back).
    pub fn clamp_offset(&self, offset: usize) -> usize {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    }

    /// Clamps a span into the text, on character boundaries.
    pub fn clamp_span(&self, span: Span) -> Span {
        Span::new(self.clamp_offset(span.start), self.clamp_offset(span.end))
    }

    /// 1-based (line, column) of a byte offset; the column counts characters.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = self.clamp_offset(offset);
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line];
        let column = self.text[start..offset].chars().count() + 1;
        (line + 1, column)
    }

    /// Byte offset of a 0-based (line, character column) position, clamped to the text.
    pub fn offset_of(&self, line0: usize, col0: usize) -> usize {
        let Some(&start) = self.line_starts.get(line0) else {
            return self.text.len();
        };
        // Walks the line's first `col0` characters only (not the whole line): the parser
        // asks for many places on one long line.
        let mut at = start;
        for c in self.text[start..].chars().take(col0) {
            if c == '\n' {
                break;
            }
            at += c.len_utf8();
        }
        at
    }

    /// The text of a span (clamped).
    pub fn slice(&self, span: Span) -> &str {
        let span = self.clamp_span(span);
        &self.text[span.start..span.end]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters_from_one() {
        let src = SourceFile::new("t.yaml", "ab\ncé: x\n");
        assert_eq!(src.line_col(0), (1, 1));
        assert_eq!(src.line_col(1), (1, 2));
        assert_eq!(src.line_col(3), (2, 1));
        // 'é' is two bytes: the ':' after it is at byte 6, column 3.
        assert_eq!(src.line_col(6), (2, 3));
        assert_eq!(src.offset_of(1, 2), 6);
        assert_eq!(src.line_col(100), (3, 1));
    }
}
