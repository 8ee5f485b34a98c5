//! Shapes from the model's geometry descriptions: URDF cylinders keep their axis along z,
//! primitive distances match hand-computed values, meshes become convex hulls or triangle
//! meshes (per link), and the cuboid distance regression of parry 0.31.

#[path = "geometry_common.rs"]
mod common;

use agimus_runtime::geometry::{pair_signed_distance, CollisionPair, GeometryData, GeometryModel};
use agimus_runtime::model::{BodyCollision, MeshModel, Model, RootJoint};
use common::*;
use parry3d_f64::shape::ShapeType;

fn link(name: &str, xyz: [f64; 3], geometry: &str) -> String {
    format!(
        r#"<link name="{name}"><collision><origin xyz="{} {} {}"/><geometry>{geometry}</geometry></collision></link>"#,
        xyz[0], xyz[1], xyz[2]
    )
}

/// Signed distance between geometries `a` and `b` (indices) at the neutral placements.
fn distance(m: &Model, g: &GeometryModel, a: usize, b: usize) -> f64 {
    let mut d = GeometryData::new(g);
    place(m, g, &mut d, &vec![0.0; m.nq()]);
    let pair = CollisionPair {
        a: agimus_runtime::geometry::GeometryId::new(a),
        b: agimus_runtime::geometry::GeometryId::new(b),
        margin_m: 0.0,
    };
    pair_signed_distance(g, &d, &pair)
}

#[test]
fn urdf_cylinder_axis_is_z_and_primitive_distances_match() {
    // One fixed body per shape, so that every pair is checked.
    let cylinder = format!(
        r#"<robot name="c">{}</robot>"#,
        link(
            "l",
            [0.0, 0.0, 0.0],
            r#"<cylinder radius="0.1" length="1.0"/>"#
        )
    );
    let above = format!(
        r#"<robot name="s">{}</robot>"#,
        link("l", [0.0, 0.0, 0.0], r#"<sphere radius="0.1"/>"#)
    );
    let m = model(vec![
        body("cyl", &cylinder, RootJoint::Fixed, [0.0; 3]),
        body("top", &above, RootJoint::Fixed, [0.0, 0.0, 0.7]),
        body("side", &above, RootJoint::Fixed, [0.35, 0.0, 0.0]),
        body(
            "cube",
            &box_urdf("cube", [0.2, 0.2, 0.2]),
            RootJoint::Fixed,
            [0.0, 1.0, 0.3],
        ),
    ]);
    let g = GeometryModel::build(&m).unwrap();
    // GJK stops at a relative accuracy of about 1e-7.
    // Axis along z: the top sphere is 0.7 - 0.5 - 0.1 = 0.1 m above the cap; the side
    // sphere 0.35 - 0.1 - 0.1 = 0.15 m from the side.
    assert!((distance(&m, &g, 0, 1) - 0.1).abs() < 1e-6);
    assert!((distance(&m, &g, 0, 2) - 0.15).abs() < 1e-6);
    // Cube (|x|, |z - 0.3| <= 0.1, y in [0.9, 1.1]) to the cylinder: 0.9 - 0.1 = 0.8.
    assert!((distance(&m, &g, 0, 3) - 0.8).abs() < 1e-6);
    // Sphere at (0.35, 0, 0) to the cube: (dx, dy, dz) = (0.25, 0.9, 0.2) minus radius.
    let expected = (0.25f64.powi(2) + 0.9f64.powi(2) + 0.2f64.powi(2)).sqrt() - 0.1;
    assert!((distance(&m, &g, 2, 3) - expected).abs() < 1e-6);
    // Bounding radii about the joint (here the world origin of each body's frame).
    let cyl = &g.objects()[0];
    assert!((cyl.radius_about_joint_m - (0.01f64 + 0.25).sqrt()).abs() < 1e-12);
}

/// A closed mesh of an axis-aligned box with half sizes (0.1, 0.2, 0.3), as ASCII STL.
fn box_stl() -> String {
    let (x, y, z) = (0.1, 0.2, 0.3);
    let c = |i: usize| {
        [
            if i & 1 == 0 { -x } else { x },
            if i & 2 == 0 { -y } else { y },
            if i & 4 == 0 { -z } else { z },
        ]
    };
    let faces = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut s = String::from("solid box\n");
    for f in faces {
        for tri in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
            s.push_str("facet normal 0 0 0\nouter loop\n");
            for i in tri {
                let v = c(i);
                s.push_str(&format!("vertex {} {} {}\n", v[0], v[1], v[2]));
            }
            s.push_str("endloop\nendfacet\n");
        }
    }
    s.push_str("endsolid box\n");
    s
}

#[test]
fn meshes_become_hulls_or_trimeshes_per_link() {
    let dir = std::env::temp_dir().join(format!("agimus-geometry-shapes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("box.stl");
    std::fs::write(&path, box_stl()).unwrap();
    let mesh = format!(r#"<mesh filename="{}" scale="2 1 1"/>"#, path.display());
    let urdf = format!(
        r#"<robot name="r">{}{}<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#,
        link("a", [0.0, 0.0, 0.0], &mesh),
        link("b", [0.0, 0.0, 1.0], &mesh),
    );
    let mut robot = body("r", &urdf, RootJoint::Fixed, [0.0; 3]);
    robot.collision = BodyCollision {
        model: MeshModel::ConvexHull,
        links: [("b".to_string(), MeshModel::Mesh)].into(),
        ..BodyCollision::default()
    };
    let m = model(vec![
        robot,
        body(
            "probe",
            &box_urdf("probe", [0.1, 0.1, 0.1]),
            RootJoint::Fixed,
            [0.5, 0.0, 0.0],
        ),
    ]);
    let g = GeometryModel::build(&m).unwrap();
    assert_eq!(
        g.objects()[0].shape.shape.shape_type(),
        ShapeType::ConvexPolyhedron
    );
    assert_eq!(g.objects()[1].shape.shape.shape_type(), ShapeType::TriMesh);
    assert_eq!(g.objects()[0].mesh_path.as_deref(), Some(path.as_path()));
    // Scale 2 along x: the hull spans x in [-0.2, 0.2]; the probe cube starts at 0.45.
    assert!((distance(&m, &g, 0, 2) - 0.25).abs() < 1e-6);
    // Radius: the farthest corner (0.2, 0.2, 0.3).
    assert!(
        (g.objects()[0].shape.radius_m - (0.04f64 + 0.04 + 0.09).sqrt()).abs() < 1e-6,
        "f32 STL"
    );
    // The triangle mesh one metre up: probe edge (0.45, ·, 0.05) to the mesh's lower
    // edge (0.2, ·, 0.7): hypot(0.25, 0.65).
    let expected = 0.25f64.hypot(0.65);
    assert!(
        (distance(&m, &g, 1, 2) - expected).abs() < 1e-6,
        "{}",
        distance(&m, &g, 1, 2)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn degenerate_mesh_hull_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("agimus-geometry-flat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("needle.obj");
    // All vertices on one line: no hull (a flat hull is accepted by parry).
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").unwrap();
    let urdf = format!(
        r#"<robot name="r">{}</robot>"#,
        link(
            "needle",
            [0.0; 3],
            &format!(r#"<mesh filename="{}"/>"#, path.display())
        )
    );
    let m = model(vec![body("r", &urdf, RootJoint::Fixed, [0.0; 3])]);
    match GeometryModel::build(&m) {
        Err(err) => {
            let text = err.to_string();
            assert!(
                text.contains("r/needle") && text.contains("needle.obj"),
                "{text}"
            );
        }
        Ok(g) => panic!("degenerate hull accepted: {:?}", g.objects()[0].shape),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Regression: parry 0.31's `distance` of two cuboids overestimated the distance of this
/// configuration (0.0115 m for a true 0.0031 m), which let a certified validator skip a
/// collision. Our narrow phase must agree with an independent bound: along a straight
/// motion the distance is Lipschitz in the path parameter.
#[test]
fn issue_cuboid_distance_is_lipschitz_along_a_motion() {
    let m = model(arm_and_obstacle_bodies([0.6, 0.3, 0.1]));
    let g = GeometryModel::build(&m).unwrap();
    let mut d = GeometryData::new(&g);
    let pair = CollisionPair {
        a: agimus_runtime::geometry::GeometryId::new(2),
        b: agimus_runtime::geometry::GeometryId::new(3),
        margin_m: 0.0,
    };
    let q0: [f64; 2] = [2.7698939350872838, -2.882890846863285];
    let q1: [f64; 2] = [-0.037288782246046814, -0.8784897532711238];
    // Rate bound of link2 (tip radius sqrt(0.4² + 0.03² + 0.03²) about joint2, plus 0.5 to
    // joint1): |Δq1| (0.5 + r2) + |Δq2| r2.
    let r2 = (0.16f64 + 0.0009 + 0.0009).sqrt();
    let rate = (q1[0] - q0[0]).abs() * (0.5 + r2) + (q1[1] - q0[1]).abs() * r2;
    let n = 400;
    let at = |t: f64, d: &mut GeometryData| {
        let q = [q0[0] + t * (q1[0] - q0[0]), q0[1] + t * (q1[1] - q0[1])];
        place(&m, &g, d, &q);
        pair_signed_distance(&g, d, &pair)
    };
    let mut previous = at(0.5, &mut d);
    for i in 1..=n {
        let t = 0.5 + 0.1 * i as f64 / n as f64;
        let now = at(t, &mut d);
        let dt = 0.1 / n as f64;
        assert!(
            (now - previous).abs() <= rate * dt + 1e-9,
            "jump {previous} -> {now} at t = {t}"
        );
        previous = now;
    }
    assert!((at(0.569, &mut d) - 0.003134).abs() < 1e-5);
}

#[test]
fn distance_lower_bounds_are_below_the_distance_and_within_their_gap() {
    use agimus_runtime::geometry::{pair_distance_lower_bound, GeometryId};
    use parry3d_f64::math::Vector;
    use rand::{Rng, SeedableRng};
    let robot = |name: &str, geometry: &str| {
        format!(
            r#"<robot name="{name}">{}</robot>"#,
            link("base", [0.0; 3], geometry)
        )
    };
    let m = model(vec![
        body(
            "a",
            &robot("a", r#"<cylinder radius="0.05" length="0.3"/>"#),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
        body(
            "b",
            &robot("b", r#"<box size="0.2 0.05 0.1"/>"#),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
    ]);
    let g = GeometryModel::build(&m).unwrap();
    let mut d = GeometryData::new(&g);
    let pair = CollisionPair {
        a: GeometryId::new(0),
        b: GeometryId::new(1),
        margin_m: 0.0,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut direction = Vector::ZERO;
    let (mut bounded, mut overlapping) = (0, 0);
    for _ in 0..400 {
        let mut q = vec![0.0; m.nq()];
        for body in 0..2 {
            let o = 7 * body;
            for k in 0..3 {
                q[o + k] = rng.random_range(-0.25..0.25);
            }
            let quat: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let n = quat.iter().map(|c| c * c).sum::<f64>().sqrt();
            for k in 0..4 {
                q[o + 3 + k] = quat[k] / n;
            }
        }
        place(&m, &g, &mut d, &q);
        let exact = pair_signed_distance(&g, &d, &pair);
        // Warm-started from the previous (unrelated) pose's direction: still a bound.
        match pair_distance_lower_bound(&g, &d, &pair, 1e-2, f64::INFINITY, &mut direction) {
            Some(lower) => {
                bounded += 1;
                assert!(lower <= exact * (1.0 + 1e-9) + 1e-12, "{lower} > {exact}");
                assert!(lower >= 0.99 * exact - 1e-9, "{lower} far below {exact}");
                // Stopped early: any bound above `enough` will do.
                let mut dir = Vector::ZERO;
                let early = pair_distance_lower_bound(&g, &d, &pair, 1e-2, 0.5 * exact, &mut dir)
                    .expect("separated");
                assert!(early >= 0.5 * exact && early <= exact * (1.0 + 1e-9) + 1e-12);
            }
            None => {
                overlapping += 1;
                assert!(exact < 1e-6, "no bound at distance {exact}");
            }
        }
    }
    assert!(bounded > 100 && overlapping > 20, "{bounded} {overlapping}");
}
