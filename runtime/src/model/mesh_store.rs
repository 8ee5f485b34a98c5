//! [`MeshStore`]: mesh files known by the name a body's URDF writes, looked up before the
//! [`super::PackageResolver`].
//!
//! A compiled artifact embeds the collision meshes its URDFs use; the store hands their
//! bytes to the model builder, so that the artifact runs on a machine without the ROS
//! packages, wherever the current directory is. The compiler fills a store with the files it
//! resolved, so that the model it checks is the one the artifact will build. Keys are the
//! body name and the file name exactly as the URDF writes it (`package://...`, a relative
//! path, `file://...`).

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

/// Where a mesh's content comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshSource {
    /// A file on disk (already resolved).
    File(PathBuf),
    /// The file's bytes (embedded in an artifact).
    Bytes(Arc<[u8]>),
}

/// Mesh sources by `(body, name as written in its URDF)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshStore {
    entries: HashMap<(String, String), MeshSource>,
}

impl MeshStore {
    /// An empty store (every mesh resolves through the package resolver).
    pub fn new() -> MeshStore {
        MeshStore::default()
    }

    /// Records the source of the mesh `uri` of body `body` (replacing an earlier one).
    pub fn insert(&mut self, body: &str, uri: &str, source: MeshSource) {
        let _ = self
            .entries
            .insert((body.to_owned(), uri.to_owned()), source);
    }

    /// The source of the mesh `uri` of body `body`, if recorded.
    pub fn get(&self, body: &str, uri: &str) -> Option<&MeshSource> {
        self.entries.get(&(body.to_owned(), uri.to_owned()))
    }

    /// Whether the store holds embedded bytes (then visual meshes, which artifacts do not
    /// embed, are described as written when they resolve nowhere).
    pub fn has_bytes(&self) -> bool {
        self.entries
            .values()
            .any(|s| matches!(s, MeshSource::Bytes(_)))
    }

    /// Number of meshes recorded.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no mesh is recorded.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
