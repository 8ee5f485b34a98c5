//! The collision models of a mesh on a concave shape: a closed U-shaped prism with a box in
//! its opening is free as `mesh` and as `convex_decomposition` and in collision as
//! `convex_hull`; `auto` keeps it exact; a body inside the closed mesh collides; certified
//! validation of paths around and into the U never accepts what dense sampling of the exact
//! mesh rejects (seeded); the decomposition is deterministic.

#[path = "geometry_common.rs"]
mod common;

use std::path::{Path, PathBuf};

use agimus_runtime::geometry::{
    first_collision, pair_signed_distance, CollisionPairs, GeometryData, GeometryModel,
};
use agimus_runtime::model::{BodyCollision, BodyDescription, MeshModel, Model, RootJoint};
use agimus_runtime::planner::{ConfigurationValidator, ContinuousOptions, ContinuousValidator};
use common::*;
use parry3d_f64::shape::ShapeType;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The U polygon (counter-clockwise, units of 2 cm): arms 2 cm thick, a 1 cm thick bottom,
/// an opening x in [2, 8] cm, y in [1, 10] cm. It encloses 46 % of its hull.
const U: [[f64; 2]; 8] = [
    [0.0, 0.0],
    [5.0, 0.0],
    [5.0, 5.0],
    [4.0, 5.0],
    [4.0, 0.5],
    [1.0, 0.5],
    [1.0, 5.0],
    [0.0, 5.0],
];

/// A triangulation of [`U`] by its own vertices (counter-clockwise seen from +z).
const U_TRIANGLES: [[usize; 3]; 6] = [
    [0, 5, 7],
    [5, 6, 7],
    [0, 1, 4],
    [0, 4, 5],
    [1, 2, 4],
    [2, 3, 4],
];

const UNIT_M: f64 = 0.02;
const HEIGHT_M: f64 = 0.04;

/// The U extruded from z = 0 to 4 cm as a closed, outward-oriented OBJ surface.
fn u_obj() -> String {
    let mut s = String::new();
    for z in [0.0, HEIGHT_M] {
        for [x, y] in U {
            s.push_str(&format!("v {} {} {z}\n", x * UNIT_M, y * UNIT_M));
        }
    }
    // OBJ indices are 1-based: bottom ring 1..=8, top ring 9..=16.
    let (b, t) = (|i: usize| i + 1, |i: usize| i + 9);
    for [i, j, k] in U_TRIANGLES {
        s.push_str(&format!("f {} {} {}\n", t(i), t(j), t(k)));
        s.push_str(&format!("f {} {} {}\n", b(i), b(k), b(j)));
    }
    for i in 0..8 {
        let j = (i + 1) % 8;
        s.push_str(&format!("f {} {} {}\n", b(i), b(j), t(j)));
        s.push_str(&format!("f {} {} {}\n", b(i), t(j), t(i)));
    }
    s
}

/// A directory of this test holding `u.obj`, removed on drop.
struct MeshDir(PathBuf);

impl MeshDir {
    fn new(tag: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("agimus-mesh-models-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("u.obj"), u_obj()).unwrap();
        MeshDir(dir)
    }

    fn u(&self) -> PathBuf {
        self.0.join("u.obj")
    }
}

impl Drop for MeshDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The U as a fixed body with the given mesh model.
fn u_body(mesh: &Path, model: MeshModel) -> BodyDescription {
    let urdf = format!(
        r#"<robot name="u"><link name="base_link"><collision><geometry><mesh filename="{}"/></geometry></collision></link></robot>"#,
        mesh.display()
    );
    let mut body = body("u", &urdf, RootJoint::Fixed, [0.0; 3]);
    body.collision = BodyCollision {
        model,
        ..BodyCollision::default()
    };
    body
}

/// The U and a free-flying box of `size` centred at `at` (its configuration).
fn scene(mesh: &Path, model: MeshModel, at: [f64; 3], size: [f64; 3]) -> (Model, [f64; 3]) {
    let m = common::model(vec![
        u_body(mesh, model),
        body(
            "probe",
            &box_urdf("probe", size),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
    ]);
    (m, at)
}

/// Whether the U and the probe collide, and their signed distance (m).
fn probe((m, at): &(Model, [f64; 3])) -> (bool, f64) {
    let g = GeometryModel::build(m).unwrap();
    let mut d = GeometryData::new(&g);
    place(m, &g, &mut d, &[at[0], at[1], at[2], 0.0, 0.0, 0.0, 1.0]);
    let pairs = CollisionPairs::base(m, &g);
    assert_eq!(pairs.pairs().len(), 1);
    (
        first_collision(&g, &d, &pairs).is_some(),
        pair_signed_distance(&g, &d, &pairs.pairs()[0]),
    )
}

/// A 3 x 4 x 2 cm box in the middle of the opening: 1.5 cm from each arm.
const IN_OPENING: ([f64; 3], [f64; 3]) = ([0.05, 0.06, 0.02], [0.03, 0.04, 0.02]);

#[test]
fn a_box_in_the_opening_is_free_as_mesh_and_decomposition_and_collides_with_the_hull() {
    let dir = MeshDir::new("opening");
    let (at, size) = IN_OPENING;
    let (hit, _) = probe(&scene(&dir.u(), MeshModel::ConvexHull, at, size));
    assert!(hit, "the hull fills the opening");
    let (hit, d) = probe(&scene(&dir.u(), MeshModel::Mesh, at, size));
    assert!(!hit);
    assert!(
        (d - 0.015).abs() < 1e-6,
        "exact mesh distance {d} (f32 vertices)"
    );
    let (hit, d) = probe(&scene(&dir.u(), MeshModel::ConvexDecomposition, at, size));
    assert!(!hit);
    // The parts are hulls of voxels: within a few voxels (10 cm / 64) of the mesh.
    assert!(
        d > 0.015 - 3.0 * 0.1 / 64.0 && d <= 0.015 + 1e-6,
        "decomposition distance {d}"
    );
}

#[test]
fn auto_keeps_the_strongly_concave_closed_mesh_exact() {
    let dir = MeshDir::new("auto");
    let (at, size) = IN_OPENING;
    let m = scene(&dir.u(), MeshModel::Auto, at, size);
    let g = GeometryModel::build(&m.0).unwrap();
    assert_eq!(g.objects()[0].mesh_model, Some(MeshModel::Mesh));
    assert_eq!(g.objects()[0].shape.shape.shape_type(), ShapeType::TriMesh);
    assert_eq!(g.objects()[1].mesh_model, None, "a box primitive");
    assert!(!probe(&m).0);
    let m = scene(&dir.u(), MeshModel::ConvexDecomposition, at, size);
    let g = GeometryModel::build(&m.0).unwrap();
    assert_eq!(g.objects()[0].shape.shape.shape_type(), ShapeType::Compound);
    let parts = g.objects()[0]
        .shape
        .shape
        .as_compound()
        .unwrap()
        .shapes()
        .len();
    assert!(
        parts >= 3,
        "a U needs at least three convex parts, got {parts}"
    );
}

#[test]
fn a_body_inside_the_closed_mesh_collides() {
    let dir = MeshDir::new("inside");
    // A 6 mm cube in the middle of the left arm (x in [0, 2] cm): it touches no triangle.
    let (at, size) = ([0.01, 0.05, 0.02], [0.006, 0.006, 0.006]);
    for model in [
        MeshModel::Mesh,
        MeshModel::ConvexDecomposition,
        MeshModel::ConvexHull,
    ] {
        let (hit, d) = probe(&scene(&dir.u(), model, at, size));
        assert!(hit, "{model:?}: a cube inside the arm is free");
        assert!(d < 0.0, "{model:?}: signed distance {d}");
    }
}

#[test]
fn the_decomposition_is_deterministic() {
    let dir = MeshDir::new("determinism");
    let (at, size) = IN_OPENING;
    let parts = || {
        let m = scene(&dir.u(), MeshModel::ConvexDecomposition, at, size);
        let g = GeometryModel::build(&m.0).unwrap();
        let compound = g.objects()[0].shape.shape.as_compound().unwrap().clone();
        compound
            .shapes()
            .iter()
            .map(|(pose, part)| {
                let hull = part.as_convex_polyhedron().unwrap();
                let mut bits: Vec<u64> = hull
                    .points()
                    .iter()
                    .flat_map(|p| [p.x, p.y, p.z])
                    .map(f64::to_bits)
                    .collect();
                bits.extend(
                    [pose.translation.x, pose.translation.y, pose.translation.z].map(f64::to_bits),
                );
                bits
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(parts(), parts());
}

/// A random configuration of a free-flying 1 cm cube in a 16 x 16 x 8 cm box around the U,
/// any orientation.
fn random_cube(rng: &mut ChaCha8Rng) -> Vec<f64> {
    let quat = random_quaternion(rng);
    vec![
        rng.random_range(-0.03..0.13),
        rng.random_range(-0.03..0.13),
        rng.random_range(-0.02..0.06),
        quat[0],
        quat[1],
        quat[2],
        quat[3],
    ]
}

#[test]
fn certified_validation_never_misses_a_collision_of_the_exact_mesh() {
    let dir = MeshDir::new("certified");
    let m = common::model(vec![
        u_body(&dir.u(), MeshModel::Mesh),
        body(
            "cube",
            &box_urdf("cube", [0.01, 0.01, 0.01]),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
    ]);
    let (g, _, pairs) = geometry(&m);
    let mut validator =
        ContinuousValidator::new(&m, &g, &pairs, ContinuousOptions::default()).unwrap();
    let mut checker = ConfigurationValidator::new(&m, &g);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut valid, mut invalid, mut checked) = (0, 0, 0);
    let mut inside_opening = 0;
    while checked < 150 {
        let q0 = random_cube(&mut rng);
        if checker.validate(&m, &g, &pairs, &q0).is_err() {
            continue;
        }
        let q1 = random_cube(&mut rng);
        checked += 1;
        let opening = |q: &[f64]| (0.02..0.08).contains(&q[0]) && (0.01..0.1).contains(&q[1]);
        if opening(&q0) || opening(&q1) {
            inside_opening += 1;
        }
        let result = validator.validate_segment(&m, &g, &pairs, &q0, &q1);
        let until = result.valid_until;
        assert_prefix_free(&m, &g, &pairs, &mut checker, &q0, &q1, until, 2000);
        if result.is_valid() {
            valid += 1;
        } else {
            invalid += 1;
        }
    }
    assert!(
        valid > 15 && invalid > 15 && inside_opening > 15,
        "valid {valid}, invalid {invalid}, ends in the opening {inside_opening}"
    );
}

#[test]
fn a_decomposition_is_rebuilt_from_its_exported_parts() {
    let dir = MeshDir::new("parts");
    let (at, size) = IN_OPENING;
    let scene = scene(&dir.u(), MeshModel::ConvexDecomposition, at, size);
    let computed = GeometryModel::build(&scene.0).unwrap();
    let parts = computed.convex_parts();
    assert_eq!(parts.len(), 1, "one decomposed mesh");
    let (key, part_list) = parts.iter().next().unwrap();
    assert_eq!(
        computed.objects()[0].decomposition_key.as_deref(),
        Some(key.as_str())
    );
    let reused = GeometryModel::build_with_parts(&scene.0, &parts).unwrap();
    let compound = |g: &GeometryModel| {
        g.objects()[0]
            .shape
            .shape
            .as_compound()
            .unwrap()
            .shapes()
            .len()
    };
    assert_eq!(compound(&reused), part_list.len());
    assert_eq!(compound(&computed), part_list.len());
    // The same solid: the same distance to the probe, to rounding.
    let distance = |g: &GeometryModel| {
        let mut d = GeometryData::new(g);
        place(
            &scene.0,
            g,
            &mut d,
            &[at[0], at[1], at[2], 0.0, 0.0, 0.0, 1.0],
        );
        let pairs = CollisionPairs::base(&scene.0, g);
        pair_signed_distance(g, &d, &pairs.pairs()[0])
    };
    assert!((distance(&computed) - distance(&reused)).abs() < 1e-12);
    // Parts under another key are not used: the decomposition is computed.
    let mut other = parts.clone();
    let v = other.remove(key).unwrap();
    let _ = other.insert("not-this-mesh".into(), v);
    let recomputed = GeometryModel::build_with_parts(&scene.0, &other).unwrap();
    assert_eq!(recomputed.convex_parts(), parts);
}
