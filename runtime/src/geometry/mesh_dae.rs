//! COLLADA (`.dae`) reader into a [`TriangleMesh`], written on `roxmltree`.
//!
//! What is read: `<asset><unit meter>` (applied as a uniform scale), the node tree of the
//! visual scene named by `<scene><instance_visual_scene>` (or the first visual scene) with its
//! `<matrix>`, `<translate>`, `<rotate>` (angle in degrees) and `<scale>` transforms,
//! `<instance_geometry>` and `<instance_node>`, and in each `<mesh>` the `<triangles>`,
//! `<polylist>` and `<polygons>` primitives (polygons are triangulated as fans). A document
//! without a visual scene contributes every geometry of `<library_geometries>` untransformed.
//!
//! Limitations: `<up_axis>` is ignored (vertices are taken in the link frame as written, like
//! most URDF tools do); `<tristrips>`, `<trifans>`, `<lines>`, splines, skins and morphs are
//! skipped; holes (`<ph>`) of `<polygons>` are ignored.
//!
//! Not replaced by the `mesh-loader` crate (0.1.13), measured on the 296 COLLADA files of
//! example-robot-data and hpp-environments: it drops node transforms within 0.01 of the
//! identity (the 3 mm offsets of the Panda's link 4) and composes nested nodes child-first
//! (4 files come out misplaced), keeps `f32` coordinates, and panics on out-of-range indices.

use std::collections::HashMap;
use std::path::Path;

use roxmltree::{Document, Node};

use super::error::{DaeProblem, MeshError};
use super::mesh::TriangleMesh;

/// Row-major homogeneous 4x4 transform.
type Mat4 = [[f64; 4]; 4];

const IDENTITY: Mat4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// Deepest nesting of `<instance_node>` followed (guards against reference cycles).
const MAX_NODE_DEPTH: usize = 64;

fn mat_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut c = [[0.0; 4]; 4];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn transform_point(m: &Mat4, p: [f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        *o = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    }
    out
}

/// Reads a COLLADA file.
pub(crate) fn read_dae_file(path: &Path) -> Result<TriangleMesh, MeshError> {
    let bytes = crate::files::read_bytes(path, crate::files::InputKind::Mesh)?;
    read_dae(path, &bytes)
}

/// Reads COLLADA content (`path` names it in errors).
pub(crate) fn read_dae(path: &Path, bytes: &[u8]) -> Result<TriangleMesh, MeshError> {
    let text = crate::files::text_from_bytes(path, bytes.to_vec())?;
    let doc = Document::parse(&text).map_err(|source| MeshError::DaeXml {
        path: path.to_path_buf(),
        source,
    })?;
    parse_document(&doc).map_err(|problem| MeshError::Dae {
        path: path.to_path_buf(),
        problem,
    })
}

/// The parsed document with its `id` index.
struct Collada<'a, 'input> {
    ids: HashMap<&'a str, Node<'a, 'input>>,
    /// Geometries already read, by id: local vertices and triangles.
    cache: HashMap<&'a str, TriangleMesh>,
}

fn parse_document(doc: &Document<'_>) -> Result<TriangleMesh, DaeProblem> {
    let root = doc.root_element();
    if root.tag_name().name() != "COLLADA" {
        return Err(DaeProblem::NotCollada {
            found: root.tag_name().name().to_string(),
        });
    }
    let mut collada = Collada {
        ids: root
            .descendants()
            .filter_map(|n| n.attribute("id").map(|id| (id, n)))
            .collect(),
        cache: HashMap::new(),
    };
    let unit = child(root, "asset")
        .and_then(|a| child(a, "unit"))
        .and_then(|u| u.attribute("meter"))
        .map(|m| parse_f64(m, "unit"))
        .transpose()?
        .unwrap_or(1.0);
    let scale: Mat4 = [
        [unit, 0.0, 0.0, 0.0],
        [0.0, unit, 0.0, 0.0],
        [0.0, 0.0, unit, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];

    let mut out = TriangleMesh::default();
    let scene = child(root, "scene")
        .and_then(|s| child(s, "instance_visual_scene"))
        .and_then(|i| i.attribute("url"))
        .map(|url| collada.resolve(url))
        .transpose()?
        .or_else(|| child(root, "library_visual_scenes").and_then(|l| child(l, "visual_scene")));
    match scene {
        Some(scene) => {
            for node in children(scene, "node") {
                collada.visit_node(node, &scale, 0, &mut out)?;
            }
        }
        None => {
            for library in children(root, "library_geometries") {
                for geometry in children(library, "geometry") {
                    let mesh = read_geometry(&collada, geometry)?;
                    append(&mut out, &mesh, &scale);
                }
            }
        }
    }
    Ok(out)
}

impl<'a, 'input> Collada<'a, 'input> {
    fn resolve(&self, reference: &str) -> Result<Node<'a, 'input>, DaeProblem> {
        let id = reference.strip_prefix('#').unwrap_or(reference);
        self.ids
            .get(id)
            .copied()
            .ok_or_else(|| DaeProblem::DanglingReference {
                reference: reference.to_string(),
            })
    }

    fn visit_node(
        &mut self,
        node: Node<'a, 'input>,
        parent: &Mat4,
        depth: usize,
        out: &mut TriangleMesh,
    ) -> Result<(), DaeProblem> {
        if depth > MAX_NODE_DEPTH {
            return Ok(());
        }
        let mut transform = *parent;
        for element in node.children().filter(|c| c.is_element()) {
            let local = match element.tag_name().name() {
                "matrix" => {
                    let v = parse_list::<f64>(element, 16)?;
                    let mut m = IDENTITY;
                    for (i, row) in m.iter_mut().enumerate() {
                        row.copy_from_slice(&v[4 * i..4 * i + 4]);
                    }
                    m
                }
                "translate" => {
                    let v = parse_list::<f64>(element, 3)?;
                    let mut m = IDENTITY;
                    for i in 0..3 {
                        m[i][3] = v[i];
                    }
                    m
                }
                "scale" => {
                    let v = parse_list::<f64>(element, 3)?;
                    let mut m = IDENTITY;
                    for i in 0..3 {
                        m[i][i] = v[i];
                    }
                    m
                }
                "rotate" => {
                    let v = parse_list::<f64>(element, 4)?;
                    rotation_matrix([v[0], v[1], v[2]], v[3].to_radians())
                }
                _ => continue,
            };
            transform = mat_mul(&transform, &local);
        }
        for element in node.children().filter(|c| c.is_element()) {
            match element.tag_name().name() {
                "instance_geometry" => {
                    let Some(url) = element.attribute("url") else {
                        continue;
                    };
                    let geometry = self.resolve(url)?;
                    let id = geometry.attribute("id").unwrap_or_default();
                    if !self.cache.contains_key(id) {
                        let mesh = read_geometry(self, geometry)?;
                        let _ = self.cache.insert(id, mesh);
                    }
                    append(out, &self.cache[id], &transform);
                }
                "instance_node" => {
                    let Some(url) = element.attribute("url") else {
                        continue;
                    };
                    let target = self.resolve(url)?;
                    self.visit_node(target, &transform, depth + 1, out)?;
                }
                "node" => self.visit_node(element, &transform, depth + 1, out)?,
                _ => {}
            }
        }
        Ok(())
    }
}

/// Rotation of `angle_rad` about `axis` (normalised here; a zero axis gives the identity).
fn rotation_matrix(axis: [f64; 3], angle_rad: f64) -> Mat4 {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if n == 0.0 {
        return IDENTITY;
    }
    let (x, y, z) = (axis[0] / n, axis[1] / n, axis[2] / n);
    let (s, c) = angle_rad.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0.0],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0.0],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn append(out: &mut TriangleMesh, mesh: &TriangleMesh, transform: &Mat4) {
    let offset = out.vertices.len() as u32;
    out.vertices
        .extend(mesh.vertices.iter().map(|&p| transform_point(transform, p)));
    out.triangles.extend(
        mesh.triangles
            .iter()
            .map(|t| [t[0] + offset, t[1] + offset, t[2] + offset]),
    );
}

fn child<'a, 'input>(node: Node<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

fn children<'a, 'input: 'a>(
    node: Node<'a, 'input>,
    name: &'a str,
) -> impl Iterator<Item = Node<'a, 'input>> + 'a {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

fn parse_f64(token: &str, element: &str) -> Result<f64, DaeProblem> {
    token.parse::<f64>().map_err(|_| DaeProblem::BadNumber {
        element: element.to_string(),
        token: token.to_string(),
    })
}

/// Parses the whitespace-separated numbers of an element; `min_count` values at least.
fn parse_list<T: std::str::FromStr>(
    node: Node<'_, '_>,
    min_count: usize,
) -> Result<Vec<T>, DaeProblem> {
    let element = node.tag_name().name();
    let values = node
        .text()
        .unwrap_or("")
        .split_ascii_whitespace()
        .map(|token| {
            token.parse::<T>().map_err(|_| DaeProblem::BadNumber {
                element: element.to_string(),
                token: token.to_string(),
            })
        })
        .collect::<Result<Vec<T>, _>>()?;
    if values.len() < min_count {
        return Err(DaeProblem::WrongCount {
            element: element.to_string(),
            found: values.len(),
            expected: min_count,
        });
    }
    Ok(values)
}

/// Reads the positions of a `<source>`: its `<float_array>` with the accessor's stride.
fn read_positions(source: Node<'_, '_>) -> Result<Vec<[f64; 3]>, DaeProblem> {
    let Some(array) = child(source, "float_array") else {
        return Err(DaeProblem::WrongCount {
            element: "float_array".to_string(),
            found: 0,
            expected: 3,
        });
    };
    let floats = parse_list::<f64>(array, 0)?;
    let accessor = child(source, "technique_common").and_then(|t| child(t, "accessor"));
    let stride = accessor
        .and_then(|a| a.attribute("stride"))
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(3)
        .max(3);
    let offset = accessor
        .and_then(|a| a.attribute("offset"))
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(0);
    let available = floats.len().saturating_sub(offset);
    let count = accessor
        .and_then(|a| a.attribute("count"))
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(available / stride);
    if count * stride > available + (stride - 3) {
        return Err(DaeProblem::WrongCount {
            element: "float_array".to_string(),
            found: floats.len(),
            expected: offset + count * stride,
        });
    }
    Ok((0..count)
        .map(|i| {
            let b = offset + i * stride;
            [floats[b], floats[b + 1], floats[b + 2]]
        })
        .collect())
}

/// Reads one `<geometry>` into local vertices and triangles.
fn read_geometry(
    collada: &Collada<'_, '_>,
    geometry: Node<'_, '_>,
) -> Result<TriangleMesh, DaeProblem> {
    let mut out = TriangleMesh::default();
    let Some(mesh) = child(geometry, "mesh") else {
        return Ok(out);
    };
    // Offsets in `out.vertices` of the position sources already copied, by source id.
    let mut copied: HashMap<String, u32> = HashMap::new();
    for primitive in mesh.children().filter(|c| c.is_element()) {
        let kind = primitive.tag_name().name();
        if !matches!(kind, "triangles" | "polylist" | "polygons") {
            continue;
        }
        let inputs: Vec<Node<'_, '_>> = children(primitive, "input").collect();
        let stride = inputs
            .iter()
            .filter_map(|i| i.attribute("offset").and_then(|o| o.parse::<usize>().ok()))
            .max()
            .unwrap_or(0)
            + 1;
        let Some(vertex_input) = inputs
            .iter()
            .find(|i| matches!(i.attribute("semantic"), Some("VERTEX") | Some("POSITION")))
        else {
            return Err(DaeProblem::MissingVertexInput {
                primitive: kind.to_string(),
            });
        };
        let vertex_offset = vertex_input
            .attribute("offset")
            .and_then(|o| o.parse::<usize>().ok())
            .unwrap_or(0);
        let mut source = collada.resolve(vertex_input.attribute("source").unwrap_or(""))?;
        if source.tag_name().name() == "vertices" {
            let position = children(source, "input")
                .find(|i| i.attribute("semantic") == Some("POSITION"))
                .ok_or_else(|| DaeProblem::MissingVertexInput {
                    primitive: "vertices".to_string(),
                })?;
            source = collada.resolve(position.attribute("source").unwrap_or(""))?;
        }
        let source_id = source.attribute("id").unwrap_or_default().to_string();
        let base = match copied.get(&source_id) {
            Some(&base) => base,
            None => {
                let base = out.vertices.len() as u32;
                out.vertices.extend(read_positions(source)?);
                let _ = copied.insert(source_id, base);
                base
            }
        };
        // Polygon sizes (in vertices) and the index lists they are read from.
        let mut polygons: Vec<(usize, Vec<u32>)> = Vec::new();
        match kind {
            "triangles" => {
                for p in children(primitive, "p") {
                    let indices = parse_list::<u32>(p, 0)?;
                    polygons.push((3, indices));
                }
            }
            "polylist" => {
                let counts = match child(primitive, "vcount") {
                    Some(v) => parse_list::<usize>(v, 0)?,
                    None => Vec::new(),
                };
                let indices = match child(primitive, "p") {
                    Some(p) => parse_list::<u32>(p, 0)?,
                    None => Vec::new(),
                };
                let needed: usize = counts.iter().sum::<usize>() * stride;
                if indices.len() < needed {
                    return Err(DaeProblem::WrongCount {
                        element: "p".to_string(),
                        found: indices.len(),
                        expected: needed,
                    });
                }
                let mut start = 0;
                for &n in &counts {
                    polygons.push((n, indices[start..start + n * stride].to_vec()));
                    start += n * stride;
                }
            }
            _ => {
                for p in children(primitive, "p") {
                    let indices = parse_list::<u32>(p, 0)?;
                    polygons.push((indices.len() / stride, indices));
                }
            }
        }
        for (n, indices) in &polygons {
            let corner = |k: usize| indices[k * stride + vertex_offset] + base;
            if kind == "triangles" {
                for t in 0..indices.len() / (3 * stride) {
                    out.triangles
                        .push([corner(3 * t), corner(3 * t + 1), corner(3 * t + 2)]);
                }
            } else {
                for k in 1..n.saturating_sub(1) {
                    out.triangles.push([corner(0), corner(k), corner(k + 1)]);
                }
            }
        }
    }
    Ok(out)
}
