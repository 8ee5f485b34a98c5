//! [`MeshDef`]: a collision mesh file embedded in an artifact, and [`build_model`], the
//! system model of an artifact (its embedded meshes, joint bounds and locked joints).
//!
//! An artifact embeds the bytes of every collision mesh its URDFs use (base64 in the JSON,
//! with their sha256, checked on load like the model texts), keyed by body and by the file
//! name as the URDF writes it. A model built from the artifact takes those bytes, so the
//! artifact runs on a machine without the ROS packages, from any directory. Visual meshes
//! are not embedded (they are kept as written when they resolve nowhere).

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::{base64, sha256_bytes_hex, Artifact, ArtifactError};
use crate::model::{BuildOptions, MeshSource, MeshStore, Model, PackageResolver};

/// One embedded mesh file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeshDef {
    /// Body whose URDF names the file.
    pub body: String,
    /// The file name as the URDF writes it (`package://pkg/meshes/x.stl`, `meshes/x.stl`).
    pub uri: String,
    /// Lower-case hex sha256 of the file's bytes.
    pub sha256: String,
    /// The bytes, standard base64 with padding.
    pub base64: String,
}

impl MeshDef {
    /// The definition embedding `bytes` as the mesh `uri` of `body`.
    pub fn new(body: &str, uri: &str, bytes: &[u8]) -> MeshDef {
        MeshDef {
            body: body.to_owned(),
            uri: uri.to_owned(),
            sha256: sha256_bytes_hex(bytes),
            base64: base64::encode(bytes),
        }
    }

    /// The bytes, checked against the recorded sha256.
    pub fn bytes(&self) -> Result<Vec<u8>, ArtifactError> {
        let bytes = base64::decode(&self.base64).ok_or_else(|| ArtifactError::MeshEncoding {
            body: self.body.clone(),
            uri: self.uri.clone(),
        })?;
        let found = sha256_bytes_hex(&bytes);
        if found != self.sha256 {
            return Err(ArtifactError::HashMismatch {
                body: self.body.clone(),
                file: format!("mesh {}", self.uri),
                expected: self.sha256.clone(),
                found,
            });
        }
        Ok(bytes)
    }
}

/// The embedded meshes of an artifact, decoded and checked.
pub fn mesh_store(artifact: &Artifact) -> Result<MeshStore, ArtifactError> {
    let mut store = MeshStore::new();
    for m in &artifact.meshes {
        let bytes: Arc<[u8]> = m.bytes()?.into();
        store.insert(&m.body, &m.uri, MeshSource::Bytes(bytes));
    }
    Ok(store)
}

/// The system model of an artifact: its bodies with their embedded collision meshes (other
/// mesh names resolve through `resolver`), the task's joint bounds and its locked 1-dof
/// joints bounded at their value.
pub fn build_model(
    artifact: &Artifact,
    resolver: &PackageResolver,
) -> Result<Model, ArtifactError> {
    let store = mesh_store(artifact)?;
    let model_error = |source| ArtifactError::Model { source };
    let mut model =
        Model::build_with_meshes(&artifact.system, resolver, &BuildOptions::default(), &store)
            .map_err(model_error)?;
    let bounds = artifact
        .joint_bounds
        .iter()
        .map(|b| (b.joint.as_str(), b.lower, b.upper))
        .chain(
            artifact
                .locked_joints
                .iter()
                .map(|l| (l.joint.as_str(), l.value, l.value)),
        );
    for (joint, lower, upper) in bounds {
        let id = model
            .joint_id(joint)
            .ok_or_else(|| ArtifactError::UnknownJoint {
                joint: joint.to_owned(),
            })?;
        model = model
            .with_joint_bounds(id, &[lower], &[upper])
            .map_err(model_error)?;
    }
    Ok(model)
}
