//! [`ArtifactError`]: why an artifact could not be read.

/// Errors of reading an artifact.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ArtifactError {
    /// The file is not a regular file, is over its size bound, or is not UTF-8.
    #[error(transparent)]
    Read(#[from] crate::files::ReadError),
    /// The document is not valid JSON of the artifact format.
    #[error("artifact is not a valid document: {source}")]
    Json {
        /// Cause.
        source: serde_json::Error,
    },
    /// The format version is not the one this runtime reads.
    #[error("artifact format version {found} is not supported (this runtime reads version {expected}); recompile the task")]
    UnsupportedVersion {
        /// Version in the document.
        found: u32,
        /// Version this runtime reads.
        expected: u32,
    },
    /// An embedded model text does not match its recorded sha256.
    #[error("embedded {file} of body `{body}` does not match its sha256 (expected {expected}, found {found})")]
    HashMismatch {
        /// Body.
        body: String,
        /// `"urdf"` or `"srdf"`.
        file: String,
        /// Recorded hash.
        expected: String,
        /// Hash of the text.
        found: String,
    },
    /// An embedded model text has no recorded hash, or a hash names no embedded text.
    #[error("model hashes do not match the embedded models: {body} {file} is missing on one side")]
    HashListMismatch {
        /// Body.
        body: String,
        /// `"urdf"` or `"srdf"`.
        file: String,
    },
    /// An embedded mesh's bytes are not valid base64.
    #[error("embedded mesh `{uri}` of body `{body}` is not valid base64")]
    MeshEncoding {
        /// Body.
        body: String,
        /// The mesh file name as its URDF writes it.
        uri: String,
    },
    /// The artifact's system model cannot be built.
    #[error("the model of the artifact cannot be built: {source}")]
    Model {
        /// Cause.
        source: crate::model::ModelError,
    },
    /// A joint bound or locked joint names no joint of the model.
    #[error("the artifact bounds or locks joint `{joint}`, which its model does not have")]
    UnknownJoint {
        /// Qualified joint name.
        joint: String,
    },
}
