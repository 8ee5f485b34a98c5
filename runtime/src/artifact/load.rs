//! Reading an artifact: version check, parse, embedded-model integrity check.

use std::path::Path;

use serde::Deserialize;
use sha2::{Digest, Sha256};

use super::{Artifact, ArtifactError, ModelHash, FORMAT_VERSION};
use crate::model::{SystemDescription, UrdfSource};

/// Lower-case hex sha256 of a text's UTF-8 bytes.
pub fn sha256_hex(text: &str) -> String {
    sha256_bytes_hex(text.as_bytes())
}

/// Lower-case hex sha256 of bytes.
pub fn sha256_bytes_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut out = String::with_capacity(64);
    for byte in digest {
        use std::fmt::Write;
        // Writing to a String cannot fail.
        let _ = write!(out, "{byte:02x}");
    }
    out
}

/// The hashes of every embedded text of a system (URDF given as text, SRDF), in body order.
pub fn model_hashes(system: &SystemDescription) -> Vec<ModelHash> {
    let mut hashes = Vec::new();
    for body in &system.bodies {
        if let UrdfSource::Text(text) = &body.urdf {
            hashes.push(ModelHash {
                body: body.name.clone(),
                file: "urdf".to_owned(),
                sha256: sha256_hex(text),
            });
        }
        if let Some(text) = &body.srdf {
            hashes.push(ModelHash {
                body: body.name.clone(),
                file: "srdf".to_owned(),
                sha256: sha256_hex(text),
            });
        }
    }
    hashes
}

#[derive(Deserialize)]
struct VersionProbe {
    format_version: u32,
}

/// Parses an artifact document, checking its version first and the embedded models'
/// hashes after.
pub fn artifact_from_json(text: &str) -> Result<Artifact, ArtifactError> {
    let probe: VersionProbe =
        serde_json::from_str(text).map_err(|source| ArtifactError::Json { source })?;
    if probe.format_version != FORMAT_VERSION {
        return Err(ArtifactError::UnsupportedVersion {
            found: probe.format_version,
            expected: FORMAT_VERSION,
        });
    }
    let artifact: Artifact =
        serde_json::from_str(text).map_err(|source| ArtifactError::Json { source })?;
    check_hashes(&artifact)?;
    Ok(artifact)
}

/// Reads and parses an artifact file (see [`artifact_from_json`]).
pub fn load_artifact(path: &Path) -> Result<Artifact, ArtifactError> {
    let text = crate::files::read_text(path, crate::files::InputKind::Artifact)?;
    artifact_from_json(&text)
}

fn check_hashes(artifact: &Artifact) -> Result<(), ArtifactError> {
    for mesh in &artifact.meshes {
        let _ = mesh.bytes()?;
    }
    let actual = model_hashes(&artifact.system);
    for recorded in &artifact.model_hashes {
        let Some(found) = actual
            .iter()
            .find(|h| h.body == recorded.body && h.file == recorded.file)
        else {
            return Err(ArtifactError::HashListMismatch {
                body: recorded.body.clone(),
                file: recorded.file.clone(),
            });
        };
        if found.sha256 != recorded.sha256 {
            return Err(ArtifactError::HashMismatch {
                body: recorded.body.clone(),
                file: recorded.file.clone(),
                expected: recorded.sha256.clone(),
                found: found.sha256.clone(),
            });
        }
    }
    if let Some(missing) = actual.iter().find(|h| {
        !artifact
            .model_hashes
            .iter()
            .any(|r| r.body == h.body && r.file == h.file)
    }) {
        return Err(ArtifactError::HashListMismatch {
            body: missing.body.clone(),
            file: missing.file.clone(),
        });
    }
    Ok(())
}
