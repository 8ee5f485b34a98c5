//! [`NameArena`]: all names of a graph in one string buffer, addressed by [`NameId`].

use std::fmt;

use super::NameId;

/// Names stored back to back in one buffer; a name is written once and then addressed by
/// its id (no per-name allocation).
#[derive(Clone, Debug, Default)]
pub struct NameArena {
    buffer: String,
    ends: Vec<u32>,
}

impl NameArena {
    /// An empty arena with room for `names` names of `bytes` bytes in total.
    pub fn with_capacity(names: usize, bytes: usize) -> Self {
        NameArena {
            buffer: String::with_capacity(bytes),
            ends: Vec::with_capacity(names),
        }
    }

    /// Number of names.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Whether there is no name.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Appends a name written by `write` (its pieces are concatenated).
    pub fn push_with(&mut self, write: impl FnOnce(&mut String)) -> NameId {
        write(&mut self.buffer);
        self.seal()
    }

    /// Appends a name.
    pub fn push(&mut self, name: &str) -> NameId {
        self.buffer.push_str(name);
        self.seal()
    }

    /// Appends `format_args!` output as a name.
    pub fn push_fmt(&mut self, args: fmt::Arguments<'_>) -> NameId {
        use fmt::Write;
        // Writing into a String cannot fail.
        let _ = self.buffer.write_fmt(args);
        self.seal()
    }

    fn seal(&mut self) -> NameId {
        let id = NameId(self.ends.len() as u32);
        self.ends.push(self.buffer.len() as u32);
        id
    }

    /// The name of an id.
    #[inline]
    pub fn get(&self, id: NameId) -> &str {
        let end = self.ends[id.index()] as usize;
        let start = if id.0 == 0 {
            0
        } else {
            self.ends[id.index() - 1] as usize
        };
        &self.buffer[start..end]
    }

    /// Total bytes of all names.
    pub fn bytes(&self) -> usize {
        self.buffer.len()
    }
}
