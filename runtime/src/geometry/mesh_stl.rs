//! STL reader (binary and ASCII) into a [`TriangleMesh`].
//!
//! Conventions: coordinates are taken as written (STL has no unit; URDF meshes are in
//! metres); facet normals in the file are ignored.

use std::path::Path;

use super::error::MeshError;
use super::mesh::TriangleMesh;

/// Reads an STL file, ASCII or binary (detected from its content).
pub(crate) fn read_stl_file(path: &Path) -> Result<TriangleMesh, MeshError> {
    let bytes = crate::files::read_bytes(path, crate::files::InputKind::Mesh)?;
    read_stl(path, &bytes)
}

/// Reads STL content (`path` names it in errors).
pub(crate) fn read_stl(path: &Path, bytes: &[u8]) -> Result<TriangleMesh, MeshError> {
    let mut reader = std::io::Cursor::new(bytes);
    let indexed = stl_io::read_stl(&mut reader).map_err(|source| MeshError::Stl {
        path: path.to_path_buf(),
        source,
    })?;
    let vertices = indexed
        .vertices
        .iter()
        .map(|v| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])])
        .collect();
    let mut triangles = Vec::with_capacity(indexed.faces.len());
    for face in &indexed.faces {
        let mut t = [0u32; 3];
        for (k, &i) in face.vertices.iter().enumerate() {
            t[k] = u32::try_from(i).map_err(|_| MeshError::IndexOutOfRange {
                path: path.to_path_buf(),
                index: i,
                vertex_count: indexed.vertices.len(),
            })?;
        }
        triangles.push(t);
    }
    Ok(TriangleMesh {
        vertices,
        triangles,
    })
}
