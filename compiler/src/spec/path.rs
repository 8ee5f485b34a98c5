//! [`DocPath`]: a path in the YAML document, written `objects.box.handles.h1.link` or
//! `rules[2].grasps`.

use std::fmt;

/// One step of a [`DocPath`].
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A mapping key.
    Key(String),
    /// A sequence index (0-based).
    Index(usize),
}

/// A path from the document root to a node.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct DocPath(Vec<Segment>);

impl DocPath {
    /// The root.
    pub fn root() -> DocPath {
        DocPath(Vec::new())
    }

    /// This path followed by a key.
    pub fn key(&self, key: impl Into<String>) -> DocPath {
        let mut p = self.clone();
        p.0.push(Segment::Key(key.into()));
        p
    }

    /// This path followed by an index.
    pub fn index(&self, index: usize) -> DocPath {
        let mut p = self.clone();
        p.0.push(Segment::Index(index));
        p
    }

    /// The steps.
    pub fn segments(&self) -> &[Segment] {
        &self.0
    }

    /// Whether this is the root.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for DocPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                Segment::Key(k) => {
                    if i > 0 {
                        f.write_str(".")?;
                    }
                    if k.is_empty() || k.contains(['.', ' ', '[', ']']) {
                        write!(f, "\"{k}\"")?;
                    } else {
                        f.write_str(k)?;
                    }
                }
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displays_keys_and_indices() {
        let p = DocPath::root()
            .key("rules")
            .index(2)
            .key("grasps")
            .key("ur5/g");
        assert_eq!(p.to_string(), "rules[2].grasps.ur5/g");
        assert_eq!(DocPath::root().key("a.b").to_string(), "\"a.b\"");
    }
}
