//! [`TriangleMesh`]: vertices and triangles read from a mesh file, and [`load_mesh`], which
//! picks the reader from the file extension (`stl`, `obj`, `dae`, case-insensitive).
//!
//! Conventions: coordinates are in the mesh file's frame, multiplied component-wise by the
//! URDF `scale` (and, for COLLADA, by the document's `<unit meter>`), so that they are in
//! metres in the geometry frame `G`. Triangles index `vertices` counter-clockwise as written
//! in the file (orientation is kept, not checked).
//!
//! Readers: `stl_io` for STL, `tobj` for OBJ, `mesh_dae` for COLLADA (it says why
//! `mesh-loader` is not used; that crate also rejects binary STL files whose header begins
//! with `solid`, 3 of the 519 in example-robot-data and hpp-environments).

use std::collections::HashMap;
use std::path::Path;

use super::error::MeshError;

/// A triangle soup with shared vertices, in metres in the geometry frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (m).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles, as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// The largest distance from the geometry-frame origin to a vertex (m); 0 for no vertex.
    pub fn max_vertex_norm(&self) -> f64 {
        self.vertices
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .fold(0.0, f64::max)
    }

    /// Whether the mesh is a closed, consistently oriented surface: with vertices merged by
    /// exact position, every edge borders exactly two triangles that traverse it in opposite
    /// directions. Degenerate triangles (two equal corners) are ignored.
    pub fn is_closed(&self) -> bool {
        let corners = self.merged_triangles();
        if corners.is_empty() {
            return false;
        }
        let mut directed: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * corners.len());
        for t in &corners {
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        directed
            .iter()
            .all(|(&(a, b), &n)| n == 1 && directed.get(&(b, a)) == Some(&1))
    }

    /// The volume the surface encloses (m³, divergence theorem): positive for a closed mesh
    /// whose triangles turn counter-clockwise seen from outside; meaningless for an open one.
    pub fn signed_volume(&self) -> f64 {
        let v = |i: u32| self.vertices[i as usize];
        self.triangles
            .iter()
            .map(|t| {
                let (a, b, c) = (v(t[0]), v(t[1]), v(t[2]));
                let cross = [
                    b[1] * c[2] - b[2] * c[1],
                    b[2] * c[0] - b[0] * c[2],
                    b[0] * c[1] - b[1] * c[0],
                ];
                (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]) / 6.0
            })
            .sum()
    }

    /// The triangles with vertices merged by exact position (bit pattern), degenerate ones
    /// dropped.
    fn merged_triangles(&self) -> Vec<[u32; 3]> {
        let mut first: HashMap<[u64; 3], u32> = HashMap::with_capacity(self.vertices.len());
        let merged: Vec<u32> = self
            .vertices
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let key = [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()];
                *first.entry(key).or_insert(i as u32)
            })
            .collect();
        self.triangles
            .iter()
            .map(|t| t.map(|i| merged[i as usize]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .collect()
    }

    /// Checks that indices are in range, coordinates finite, and that there is a triangle.
    pub(crate) fn validate(&self, path: &Path) -> Result<(), MeshError> {
        if self.triangles.is_empty() {
            return Err(MeshError::Empty {
                path: path.to_path_buf(),
            });
        }
        if let Some(index) = self
            .vertices
            .iter()
            .position(|v| v.iter().any(|c| !c.is_finite()))
        {
            return Err(MeshError::NonFiniteVertex {
                path: path.to_path_buf(),
                index,
            });
        }
        let vertex_count = self.vertices.len();
        if let Some(&index) = self
            .triangles
            .iter()
            .flatten()
            .find(|&&i| i as usize >= vertex_count)
        {
            return Err(MeshError::IndexOutOfRange {
                path: path.to_path_buf(),
                index: index as usize,
                vertex_count,
            });
        }
        Ok(())
    }

    /// Multiplies every vertex component-wise by `scale`.
    pub(crate) fn scale(&mut self, scale: [f64; 3]) {
        for v in &mut self.vertices {
            for k in 0..3 {
                v[k] *= scale[k];
            }
        }
    }
}

/// Reads a mesh file (STL binary or ASCII, Wavefront OBJ, COLLADA DAE) and scales it
/// component-wise by `scale` (the URDF `<mesh scale>`, unitless).
///
/// All objects of an OBJ file and all geometry instances of a COLLADA scene are merged into
/// one mesh (COLLADA node transforms and `<unit meter>` are applied).
pub fn load_mesh(path: &Path, scale: [f64; 3]) -> Result<TriangleMesh, MeshError> {
    let mut mesh = match extension(path).as_str() {
        "stl" => super::mesh_stl::read_stl_file(path)?,
        "obj" => super::mesh_obj::read_obj_file(path)?,
        "dae" => super::mesh_dae::read_dae_file(path)?,
        other => {
            return Err(MeshError::UnsupportedFormat {
                path: path.to_path_buf(),
                extension: other.to_owned(),
            })
        }
    };
    mesh.scale(scale);
    mesh.validate(path)?;
    Ok(mesh)
}

/// Like [`load_mesh`], for a file's content already in memory; `name` (the file name as
/// a URDF writes it) picks the reader by its extension and names the mesh in errors.
pub fn load_mesh_bytes(
    name: &Path,
    bytes: &[u8],
    scale: [f64; 3],
) -> Result<TriangleMesh, MeshError> {
    let mut mesh = match extension(name).as_str() {
        "stl" => super::mesh_stl::read_stl(name, bytes)?,
        "obj" => super::mesh_obj::read_obj(name, bytes)?,
        "dae" => super::mesh_dae::read_dae(name, bytes)?,
        other => {
            return Err(MeshError::UnsupportedFormat {
                path: name.to_path_buf(),
                extension: other.to_owned(),
            })
        }
    };
    mesh.scale(scale);
    mesh.validate(name)?;
    Ok(mesh)
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}
