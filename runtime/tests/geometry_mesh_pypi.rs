//! Real meshes of the PyPI packages `example-robot-data` and `hpp-environments`, read by
//! [`load_mesh`]: an ASCII STL, a binary STL whose header starts with `solid`, an OBJ of
//! quads with line elements, and COLLADA files whose node transforms are small (3 mm, 3.7 mm)
//! or nested. The packages are found from `AGIMUS_PYPI_SHARE` (their `cmeel.prefix/share`
//! folder) or by asking `python3`; under `CI=true` their absence is a failure, elsewhere each
//! test says why it did nothing.

use std::path::{Path, PathBuf};

use agimus_runtime::geometry::{load_mesh, TriangleMesh};

#[path = "support/pypi_share.rs"]
mod pypi_share;
use pypi_share::share;

fn robots(share: &Path) -> PathBuf {
    share.join("example-robot-data/robots")
}

/// Axis-aligned bounding box (lower, upper corner) of the vertices the triangles use (m).
fn bbox(mesh: &TriangleMesh) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &i in mesh.triangles.iter().flatten() {
        let v = mesh.vertices[i as usize];
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    (lo, hi)
}

fn is_degenerate(t: &[u32; 3]) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[0] == t[2]
}

#[test]
fn stl_ascii_and_binary_with_a_solid_header() {
    let Some(share) = share() else { return };
    let robots = robots(&share);

    let cube = load_mesh(
        &robots.join("simple_humanoid_description/meshes/box.stl"),
        [1.0; 3],
    )
    .unwrap();
    assert_eq!(cube.triangles.len(), 12);
    assert_eq!(bbox(&cube), ([-0.5; 3], [0.5; 3]));
    assert!(cube.is_closed());
    assert!((cube.signed_volume() - 1.0).abs() < 1e-9);

    // Binary, but its 80-byte header begins with `solid`: the facet count of the header
    // (3384, which the file size confirms) must be read, not an ASCII parse error.
    let path = robots.join("bolt_description/meshes/stl/bolt_foot.stl");
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.starts_with(b"solid"));
    let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!((count, bytes.len()), (3384, 84 + 50 * 3384));
    let foot = load_mesh(&path, [1.0; 3]).unwrap();
    assert_eq!(foot.triangles.len(), count);
}

#[test]
fn obj_quads_are_split_and_line_elements_skipped() {
    let Some(share) = share() else { return };
    let path = robots(&share).join("alexander_description/meshes/Pelvis.obj");
    let text = std::fs::read_to_string(&path).unwrap();
    let quads = text.lines().filter(|l| l.starts_with("f ")).count();
    let lines = text.lines().filter(|l| l.starts_with("l ")).count();
    assert_eq!((quads, lines), (2186, 17));
    let mesh = load_mesh(&path, [1.0; 3]).unwrap();
    assert_eq!(mesh.triangles.len(), 2 * quads);
    assert!(!mesh.triangles.iter().any(is_degenerate));
}

#[test]
fn dae_small_node_transforms_are_applied() {
    let Some(share) = share() else { return };
    let robots = robots(&share);

    // One node translated by 3.710521 mm in x; the cube it instances ends at x = 0.
    let camera = load_mesh(
        &robots.join("anymal_c_simple_description/meshes/wide_angle_camera.dae"),
        [1.0; 3],
    )
    .unwrap();
    assert_eq!(camera.triangles.len(), 148);
    assert!((bbox(&camera).1[0] - 0.003710521).abs() < 1e-12);

    // The Panda's visual link 4: four nodes translated by 3 mm in y. Its box matches the
    // collision STL's to 0.5 mm (without the translation it would be 3 mm off in y).
    let panda = robots.join("panda_description/meshes");
    let visual = load_mesh(&panda.join("visual/link4.dae"), [1.0; 3]).unwrap();
    let collision = load_mesh(&panda.join("collision/link4.stl"), [1.0; 3]).unwrap();
    assert_eq!(visual.triangles.len(), 14621);
    let ((vlo, vhi), (clo, chi)) = (bbox(&visual), bbox(&collision));
    for k in 0..3 {
        assert!((vlo[k] - clo[k]).abs() < 5e-4, "{vlo:?} vs {clo:?}");
        assert!((vhi[k] - chi[k]).abs() < 5e-4, "{vhi:?} vs {chi:?}");
    }
}

#[test]
fn dae_nested_node_transforms_compose_parent_first() {
    let Some(share) = share() else { return };
    // A parent node scaling by 0.01 and turning 90° about x; its children translate by
    // -11.47 (document units) along their z and instance parts of a ball of radius ~102:
    // composed parent-first, the ball is centred on the origin with a radius of ~1.02 m.
    let path = share.join("hpp_environments/meshes/ur_benchmark/pokeball.dae");
    let ball = load_mesh(&path, [1.0; 3]).unwrap();
    assert_eq!(ball.triangles.len(), 11384);
    let (lo, hi) = bbox(&ball);
    for k in 0..3 {
        assert!(lo[k] > -1.03 && lo[k] < -1.0, "{lo:?}");
        assert!(hi[k] > 1.0 && hi[k] < 1.03, "{hi:?}");
    }
    assert!(ball.signed_volume() > 0.0);
}
