//! Wavefront OBJ reader into a [`TriangleMesh`].
//!
//! Conventions: coordinates as written in the file (URDF meshes are in metres); polygons are
//! triangulated as fans; all objects and groups are merged; materials are ignored (a missing
//! `.mtl` file is not an error); point (`p`) and line (`l`) elements are skipped (read as
//! faces they would become degenerate triangles).

use std::path::Path;

use super::error::MeshError;
use super::mesh::TriangleMesh;

/// Reads an OBJ file and merges its models.
pub(crate) fn read_obj_file(path: &Path) -> Result<TriangleMesh, MeshError> {
    let bytes = crate::files::read_bytes(path, crate::files::InputKind::Mesh)?;
    read_obj(path, &bytes)
}

/// Reads OBJ content (`path` names it in errors) and merges its models.
pub(crate) fn read_obj(path: &Path, bytes: &[u8]) -> Result<TriangleMesh, MeshError> {
    let mut reader = std::io::Cursor::new(bytes);
    // Triangulated, one index per vertex, point and line elements dropped.
    let options = tobj::GPU_LOAD_OPTIONS;
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|source| MeshError::Obj {
        path: path.to_path_buf(),
        source,
    })?;
    let mut mesh = TriangleMesh::default();
    for model in &models {
        let offset = mesh.vertices.len();
        let positions = &model.mesh.positions;
        mesh.vertices.extend(
            positions
                .chunks_exact(3)
                .map(|p| [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])]),
        );
        let vertex_count = mesh.vertices.len();
        for tri in model.mesh.indices.chunks_exact(3) {
            let mut t = [0u32; 3];
            for k in 0..3 {
                let global = offset + tri[k] as usize;
                t[k] = u32::try_from(global).map_err(|_| MeshError::IndexOutOfRange {
                    path: path.to_path_buf(),
                    index: global,
                    vertex_count,
                })?;
            }
            mesh.triangles.push(t);
        }
    }
    Ok(mesh)
}
