//! The collision meshes a task uses: every `<collision>` mesh of every body's URDF,
//! resolved as the model builder resolves it (`package://` through the package paths,
//! relative names against the URDF's directory). The artifact embeds them, so that a
//! compiled task runs where the packages are not installed.

use std::path::Path;

use super::{Body, Checker};
use crate::ir::MeshIr;

/// The resolved collision mesh files of `bodies`; a name that does not resolve to a file
/// is left out (building the model reports it).
pub(super) fn collision_meshes(c: &Checker<'_>, bodies: &[Body<'_>]) -> Vec<MeshIr> {
    let mut out = Vec::new();
    for body in bodies {
        let (Some(urdf), Some(urdf_path)) = (&body.urdf, &body.urdf_path) else {
            continue;
        };
        let base = urdf_path.parent().unwrap_or(Path::new("."));
        for uri in &urdf.collision_meshes {
            let Ok(path) = c.resolver.resolve_relative_to(uri, Some(base)) else {
                continue;
            };
            if path.is_file() {
                out.push(MeshIr {
                    body: body.name.clone(),
                    uri: uri.clone(),
                    path,
                });
            }
        }
    }
    out
}
