//! Mesh loading: STL (binary and ASCII), OBJ and COLLADA files written by the test itself,
//! read back with their URDF scale, and clear errors for bad files.

use std::path::PathBuf;

use agimus_runtime::geometry::{load_mesh, MeshError, TriangleMesh};

/// A fresh directory under the system temp dir, unique per test, removed when dropped.
struct TempDir(PathBuf);

impl std::ops::Deref for TempDir {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn temp_dir(test: &str) -> TempDir {
    let dir = std::env::temp_dir().join(format!(
        "agimus-geometry-mesh-{}-{}",
        test,
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    TempDir(dir)
}

/// Unit tetrahedron corners (0,0,0), (1,0,0), (0,1,0), (0,0,1) and its 4 faces.
const TETRA: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];
const TETRA_FACES: [[usize; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

/// Sorted, rounded vertex set of a mesh's triangles (order-independent comparison).
fn corner_set(mesh: &TriangleMesh) -> Vec<[i64; 3]> {
    let mut set: Vec<[i64; 3]> = mesh
        .triangles
        .iter()
        .flatten()
        .map(|&i| {
            let v = mesh.vertices[i as usize];
            [
                (v[0] * 1e6).round() as i64,
                (v[1] * 1e6).round() as i64,
                (v[2] * 1e6).round() as i64,
            ]
        })
        .collect();
    set.sort();
    set.dedup();
    set
}

fn expected_corners(scale: [f64; 3]) -> Vec<[i64; 3]> {
    let mut set: Vec<[i64; 3]> = TETRA
        .iter()
        .map(|v| {
            [
                (f64::from(v[0]) * scale[0] * 1e6).round() as i64,
                (f64::from(v[1]) * scale[1] * 1e6).round() as i64,
                (f64::from(v[2]) * scale[2] * 1e6).round() as i64,
            ]
        })
        .collect();
    set.sort();
    set
}

fn binary_stl(faces: &[[usize; 3]]) -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes[..6].copy_from_slice(b"binary");
    bytes.extend_from_slice(&(faces.len() as u32).to_le_bytes());
    for f in faces {
        bytes.extend_from_slice(&[0u8; 12]); // normal
        for &i in f {
            for c in TETRA[i] {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        bytes.extend_from_slice(&[0u8; 2]);
    }
    bytes
}

fn ascii_stl(faces: &[[usize; 3]]) -> String {
    let mut s = String::from("solid tetra\n");
    for f in faces {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for &i in f {
            let v = TETRA[i];
            s.push_str(&format!("      vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid tetra\n");
    s
}

#[test]
fn binary_stl_is_read_with_scale() {
    let dir = temp_dir("binary-stl");
    let path = dir.join("tetra.stl");
    std::fs::write(&path, binary_stl(&TETRA_FACES)).unwrap();
    let scale = [0.5, 2.0, 0.001];
    let mesh = load_mesh(&path, scale).unwrap();
    assert_eq!(mesh.triangles.len(), 4);
    assert_eq!(corner_set(&mesh), expected_corners(scale));
    // Shared corners are merged by the reader: 4 distinct vertices.
    assert_eq!(mesh.vertices.len(), 4);
}

#[test]
fn ascii_stl_is_read() {
    let dir = temp_dir("ascii-stl");
    let path = dir.join("tetra.STL");
    std::fs::write(&path, ascii_stl(&TETRA_FACES)).unwrap();
    let mesh = load_mesh(&path, [1.0; 3]).unwrap();
    assert_eq!(mesh.triangles.len(), 4);
    assert_eq!(corner_set(&mesh), expected_corners([1.0; 3]));
}

#[test]
fn obj_with_a_quad_is_triangulated_and_scaled() {
    let dir = temp_dir("obj");
    let path = dir.join("pyramid.obj");
    // Square pyramid: a quad base (triangulated into 2) and 4 triangles; a material library
    // that does not exist (must not be an error); a line and a point element (not triangles).
    let text = "mtllib missing.mtl\no pyramid\n\
        v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n\
        f 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nl 1 5\np 3\n";
    std::fs::write(&path, text).unwrap();
    let mesh = load_mesh(&path, [2.0, 2.0, 2.0]).unwrap();
    assert_eq!(mesh.triangles.len(), 6);
    assert!(mesh
        .triangles
        .iter()
        .all(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]));
    let apex = mesh.vertices.iter().fold(f64::MIN, |m, v| m.max(v[2]));
    assert!((apex - 2.0).abs() < 1e-6);
    assert!((mesh.max_vertex_norm() - 8f64.sqrt()).abs() < 1e-6);
}

/// A COLLADA document with a unit of 1 cm, a polylist quad and a triangle, instanced by a
/// node translated by (10, 0, 0) (in document units) and rotated 90° about z.
const DAE: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="shape-mesh" name="shape">
      <mesh>
        <source id="shape-positions">
          <float_array id="shape-positions-array" count="15">0 0 0 1 0 0 1 1 0 0 1 0 0 0 1</float_array>
          <technique_common>
            <accessor source="#shape-positions-array" count="5" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <source id="shape-normals">
          <float_array id="shape-normals-array" count="6">0 0 1 0 0 1</float_array>
          <technique_common><accessor source="#shape-normals-array" count="2" stride="3"/></technique_common>
        </source>
        <vertices id="shape-vertices">
          <input semantic="POSITION" source="#shape-positions"/>
        </vertices>
        <polylist count="2">
          <input semantic="VERTEX" source="#shape-vertices" offset="0"/>
          <input semantic="NORMAL" source="#shape-normals" offset="1"/>
          <vcount>4 3</vcount>
          <p>0 0 1 0 2 0 3 0  0 1 1 1 4 1</p>
        </polylist>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene">
      <node id="part">
        <translate>10 0 0</translate>
        <rotate>0 0 1 90</rotate>
        <instance_geometry url="#shape-mesh"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
"##;

#[test]
fn dae_applies_unit_node_transform_and_polylist() {
    let dir = temp_dir("dae");
    let path = dir.join("part.dae");
    std::fs::write(&path, DAE).unwrap();
    let mesh = load_mesh(&path, [1.0, 1.0, 1.0]).unwrap();
    // Quad -> 2 triangles, plus 1 triangle.
    assert_eq!(mesh.triangles.len(), 3);
    // Hand-computed: p' = 0.01 * (Rz(90°) p + (10, 0, 0)); Rz(90°)(x, y, z) = (-y, x, z).
    let expected: Vec<[f64; 3]> = vec![
        [0.10, 0.00, 0.0],
        [0.10, 0.01, 0.0],
        [0.09, 0.01, 0.0],
        [0.09, 0.00, 0.0],
        [0.10, 0.00, 0.01],
    ];
    assert_eq!(mesh.vertices.len(), 5);
    for (got, want) in mesh.vertices.iter().zip(&expected) {
        for k in 0..3 {
            assert!((got[k] - want[k]).abs() < 1e-12, "{got:?} vs {want:?}");
        }
    }
    assert_eq!(mesh.triangles[0], [0, 1, 2]);
    assert_eq!(mesh.triangles[1], [0, 2, 3]);
    assert_eq!(mesh.triangles[2], [0, 1, 4]);
}

#[test]
fn dae_triangles_without_scene_and_dangling_reference() {
    let dir = temp_dir("dae-errors");
    let ok = dir.join("plain.dae");
    std::fs::write(
        &ok,
        r##"<COLLADA><library_geometries><geometry id="g"><mesh>
        <source id="pos"><float_array count="9">0 0 0 2 0 0 0 2 0</float_array></source>
        <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
        <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
        </mesh></geometry></library_geometries></COLLADA>"##,
    )
    .unwrap();
    let mesh = load_mesh(&ok, [1.0, 1.0, 1.0]).unwrap();
    assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
    assert_eq!(mesh.vertices[1], [2.0, 0.0, 0.0]);

    let bad = dir.join("dangling.dae");
    std::fs::write(
        &bad,
        r##"<COLLADA><library_geometries><geometry id="g"><mesh>
        <triangles count="1"><input semantic="VERTEX" source="#nowhere" offset="0"/><p>0 1 2</p></triangles>
        </mesh></geometry></library_geometries></COLLADA>"##,
    )
    .unwrap();
    let err = load_mesh(&bad, [1.0; 3]).unwrap_err();
    let message = err.to_string();
    assert!(matches!(err, MeshError::Dae { .. }), "{err:?}");
    assert!(
        message.contains("dangling.dae") && message.contains("#nowhere"),
        "{message}"
    );
}

#[test]
fn errors_name_the_file() {
    let dir = temp_dir("errors");
    let missing = dir.join("missing.stl");
    let err = load_mesh(&missing, [1.0; 3]).unwrap_err();
    assert!(
        matches!(&err, MeshError::Read(e) if e.is_not_found()),
        "{err}"
    );
    assert!(err.to_string().contains("missing.stl"));

    let unsupported = dir.join("part.ply");
    std::fs::write(&unsupported, "ply\n").unwrap();
    let err = load_mesh(&unsupported, [1.0; 3]).unwrap_err();
    assert!(
        matches!(err, MeshError::UnsupportedFormat { ref extension, .. } if extension == "ply")
    );

    let garbage = dir.join("garbage.stl");
    std::fs::write(&garbage, [1u8, 2, 3]).unwrap();
    let err = load_mesh(&garbage, [1.0; 3]).unwrap_err();
    assert!(matches!(err, MeshError::Stl { .. }), "{err:?}");
    assert!(err.to_string().contains("garbage.stl"));

    let xml = dir.join("broken.dae");
    std::fs::write(&xml, "<COLLADA><unclosed></COLLADA>").unwrap();
    assert!(matches!(
        load_mesh(&xml, [1.0; 3]).unwrap_err(),
        MeshError::DaeXml { .. }
    ));

    let empty = dir.join("empty.obj");
    std::fs::write(&empty, "v 0 0 0\n").unwrap();
    assert!(matches!(
        load_mesh(&empty, [1.0; 3]).unwrap_err(),
        MeshError::Empty { .. }
    ));
}
