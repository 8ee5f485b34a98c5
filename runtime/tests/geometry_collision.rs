//! Collision pairs and configuration checks on small systems built from URDF strings: an
//! arm near a box obstacle, a box resting on a table (valid only with the placement
//! tolerance), a held box and its gripper (excluded pairs), SRDF-disabled pairs.

#[path = "geometry_common.rs"]
mod common;

use agimus_runtime::geometry::{
    compute_distances, first_collision, GeometryError, GeometrySelector, PairExclusions,
};
use agimus_runtime::model::{RootJoint, SystemDescription};
use common::*;

fn arm_and_obstacle(obstacle_xyz: [f64; 3]) -> agimus_runtime::model::Model {
    model(arm_and_obstacle_bodies(obstacle_xyz))
}

fn pair_names(
    g: &agimus_runtime::geometry::GeometryModel,
    p: &agimus_runtime::geometry::CollisionPairs,
) -> Vec<(String, String)> {
    p.pairs()
        .iter()
        .map(|pair| {
            let a = g.object(pair.a);
            let b = g.object(pair.b);
            (a.name.clone(), b.name.clone())
        })
        .collect()
}

#[test]
fn base_pairs_skip_same_joint_adjacent_and_world_fixed() {
    let m = arm_and_obstacle([0.7, 0.0, 0.1]);
    let (g, _, p) = geometry(&m);
    assert_eq!(g.len(), 4);
    let names = pair_names(&g, &p);
    // base-link1 adjacent, link1-link2 adjacent, base-obstacle both fixed in the world.
    assert_eq!(p.len(), 3, "{names:?}");
    let link = |i: usize| m.frame(g.objects()[i].link).name.clone();
    let mut links: Vec<(String, String)> = p
        .pairs()
        .iter()
        .map(|pair| (link(pair.a.index()), link(pair.b.index())))
        .collect();
    links.sort();
    assert_eq!(
        links,
        vec![
            ("arm/base_link".to_string(), "arm/link2".to_string()),
            ("arm/link1".to_string(), "obstacle/base_link".to_string()),
            ("arm/link2".to_string(), "obstacle/base_link".to_string()),
        ]
    );
}

#[test]
fn arm_in_and_out_of_collision_with_a_box() {
    let m = arm_and_obstacle([0.7, 0.0, 0.1]);
    let (g, mut d, p) = geometry(&m);
    // Stretched along x: link2 (x in [0.5, 0.9]) goes through the obstacle (x in [0.65, 0.75]).
    place(&m, &g, &mut d, &[0.0, 0.0]);
    let hit = first_collision(&g, &d, &p).expect("collision");
    let (a, b) = hit.names(&g);
    let links = [
        m.frame(g.object(hit.a).link).name.as_str(),
        m.frame(g.object(hit.b).link).name.as_str(),
    ];
    assert_eq!(links, ["arm/link2", "obstacle/base_link"], "{a} {b}");

    // Along +y: clear. Hand-computed distances: link1 (x in [-0.03, 0.03]) to the obstacle
    // face x = 0.65: 0.62; link2 (y in [0.5, 0.9], z in [0.07, 0.13]) to the base cube
    // (|x|, |y|, |z| <= 0.05): sqrt(0.45² + 0.02²); link2 to the obstacle: sqrt(0.62² + 0.45²).
    place(&m, &g, &mut d, &[std::f64::consts::FRAC_PI_2, 0.0]);
    assert!(first_collision(&g, &d, &p).is_none());
    let mut distances = Vec::new();
    compute_distances(&g, &d, &p, &mut distances);
    assert_eq!(distances.len(), 3);
    assert!(distances.iter().all(|d| !d.colliding));
    let mut got: Vec<f64> = distances.iter().map(|d| d.signed_distance_m).collect();
    got.sort_by(f64::total_cmp);
    let mut want = vec![
        0.62,
        (0.45f64 * 0.45 + 0.02 * 0.02).sqrt(),
        (0.62f64 * 0.62 + 0.45 * 0.45).sqrt(),
    ];
    want.sort_by(f64::total_cmp);
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() < 1e-6, "{got:?} vs {want:?}");
    }

    // Elbow folded back by 90°: link2 along +y from (0.5, 0): x in [0.47, 0.53], clear of
    // the obstacle by 0.12 m; link2 and base are 0.44 m apart (base x <= 0.05).
    place(&m, &g, &mut d, &[0.0, std::f64::consts::FRAC_PI_2]);
    assert!(first_collision(&g, &d, &p).is_none());
    compute_distances(&g, &d, &p, &mut distances);
    let min = distances
        .iter()
        .map(|d| d.signed_distance_m)
        .fold(f64::INFINITY, f64::min);
    assert!((min - 0.12).abs() < 1e-6, "min distance {min}");
}

#[test]
fn srdf_disabled_pair_is_not_checked() {
    let mut arm = body("arm", &planar_arm_urdf(), RootJoint::Fixed, [0.0; 3]);
    arm.srdf = Some(
        r#"<robot name="arm"><disable_collisions link1="base_link" link2="link2" reason="Never"/></robot>"#
            .to_string(),
    );
    let m = model(vec![arm]);
    let (g, mut d, p) = geometry(&m);
    assert_eq!(p.len(), 0);
    // Fold link2 back onto the base: would collide if checked.
    place(&m, &g, &mut d, &[0.0, std::f64::consts::PI - 0.01]);
    assert!(first_collision(&g, &d, &p).is_none());
}

/// A table whose top surface is at z = 0.75 (top box 1 x 1 x 0.04 m) and a free-flying
/// 10 cm cube.
fn table_and_box() -> agimus_runtime::model::Model {
    let table = format!(
        r#"<robot name="table">{}</robot>"#,
        box_link("base_link", [0.0, 0.0, 0.73], [1.0, 1.0, 0.04])
    );
    model(vec![
        body("table", &table, RootJoint::Fixed, [0.0; 3]),
        body(
            "box",
            &box_urdf("box", [0.1, 0.1, 0.1]),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
    ])
}

fn box_q(z: f64) -> Vec<f64> {
    vec![0.1, -0.2, z, 0.0, 0.0, 0.0, 1.0]
}

#[test]
fn box_resting_on_table_is_valid_only_with_placement_tolerance() {
    let m = table_and_box();
    let (g, mut d, base) = geometry(&m);
    assert_eq!(base.len(), 1);
    let placed = with_1mm_contact(
        &base,
        &m,
        &g,
        GeometrySelector::Body("box".into()),
        GeometrySelector::Link("table/base_link".into()),
    )
    .unwrap();
    assert_eq!(placed.pairs()[0].margin_m, -1e-3);

    // Resting with 0.5 mm of numerical penetration.
    place(&m, &g, &mut d, &box_q(0.7995));
    assert!(first_collision(&g, &d, &base).is_some());
    assert!(first_collision(&g, &d, &placed).is_none());
    let mut distances = Vec::new();
    compute_distances(&g, &d, &placed, &mut distances);
    assert!((distances[0].signed_distance_m + 5e-4).abs() < 1e-9);
    assert!(!distances[0].colliding);

    // Sunk 1 cm into the table: a collision even with the tolerance.
    place(&m, &g, &mut d, &box_q(0.79));
    assert!(first_collision(&g, &d, &placed).is_some());
    compute_distances(&g, &d, &placed, &mut distances);
    assert!((distances[0].signed_distance_m + 0.01).abs() < 1e-9);
    assert!(distances[0].colliding);

    // Lifted 2 cm: free for both sets; a 3 cm security margin makes it a collision.
    place(&m, &g, &mut d, &box_q(0.82));
    assert!(first_collision(&g, &d, &base).is_none());
    let careful = base.with_security_margin(0.03).unwrap();
    assert!(first_collision(&g, &d, &careful).is_some());
    let careful = base.with_security_margin(0.01).unwrap();
    assert!(first_collision(&g, &d, &careful).is_none());
}

/// A fixed "hand" with two fingers 10 cm apart (inner faces at y = ±0.05) and a 10.4 cm
/// cube held between them: the fingers squeeze it by 2 mm on each side.
fn gripper_and_box() -> agimus_runtime::model::Model {
    let hand = format!(
        r#"<robot name="hand">{}{}{}
  <joint name="left" type="fixed"><parent link="palm"/><child link="left_finger"/><origin xyz="0 0.06 0"/></joint>
  <joint name="right" type="fixed"><parent link="palm"/><child link="right_finger"/><origin xyz="0 -0.06 0"/></joint>
</robot>"#,
        box_link("palm", [0.0, 0.0, 0.12], [0.05, 0.2, 0.04]),
        box_link("left_finger", [0.0, 0.0, 0.0], [0.02, 0.02, 0.2]),
        box_link("right_finger", [0.0, 0.0, 0.0], [0.02, 0.02, 0.2]),
    );
    let mut hand = body("hand", &hand, RootJoint::Freeflyer, [0.0; 3]);
    hand.extra_frames.push(agimus_runtime::model::ExtraFrame {
        name: "gripper".into(),
        link: "palm".into(),
        placement: agimus_runtime::math::Pose::IDENTITY,
    });
    let table = format!(
        r#"<robot name="table">{}</robot>"#,
        box_link("base_link", [0.0, 0.0, -0.5], [1.0, 1.0, 0.04])
    );
    model(vec![
        hand,
        body(
            "box",
            &box_urdf("box", [0.104, 0.104, 0.104]),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
        body("table", &table, RootJoint::Fixed, [0.0; 3]),
    ])
}

#[test]
fn held_box_never_collides_with_its_gripper_when_excluded() {
    let m = gripper_and_box();
    let (g, mut d, base) = geometry(&m);
    let held = base
        .with_exclusions(
            &m,
            &g,
            &PairExclusions {
                // The gripper frame resolves to its link (the palm); the fingers are links
                // of their own (merged into the palm's joint by fixed joints).
                excluded: ["hand/gripper", "hand/left_finger", "hand/right_finger"]
                    .into_iter()
                    .map(|link| {
                        (
                            GeometrySelector::Body("box".into()),
                            GeometrySelector::Link(link.into()),
                        )
                    })
                    .collect(),
                contacts: vec![],
            },
        )
        .unwrap();
    assert_eq!(
        base.len() - held.len(),
        3,
        "palm and both fingers against the box"
    );
    // Move the hand and box together over many poses: the squeezed box always collides
    // with the fingers in the base set, never in the held set.
    for k in 0..20 {
        let x = -0.3 + 0.03 * k as f64;
        let (s, c) = (0.05 * k as f64).sin_cos();
        let hand_q = [x, 0.1, 0.2, 0.0, 0.0, s, c];
        let box_q = [x, 0.1, 0.2, 0.0, 0.0, s, c];
        let q: Vec<f64> = hand_q.iter().chain(box_q.iter()).copied().collect();
        place(&m, &g, &mut d, &q);
        let hit = first_collision(&g, &d, &base).expect("squeezed box collides");
        assert_eq!(m.body(g.object(hit.a).body).name, "hand");
        assert!(first_collision(&g, &d, &held).is_none(), "pose {k}");
    }
    // Held, but lowered into the table: still a collision (only gripper pairs excluded).
    let q = [
        0.0, 0.0, -0.45, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -0.45, 0.0, 0.0, 0.0, 1.0,
    ];
    place(&m, &g, &mut d, &q);
    let hit = first_collision(&g, &d, &held).expect("box in table");
    let bodies = [
        m.body(g.object(hit.a).body).name.as_str(),
        m.body(g.object(hit.b).body).name.as_str(),
    ];
    assert!(bodies.contains(&"table"), "{bodies:?}");
}

#[test]
fn unknown_names_in_exclusions_are_errors() {
    let m = table_and_box();
    let (g, _, base) = geometry(&m);
    let err = base
        .with_exclusions(
            &m,
            &g,
            &PairExclusions {
                excluded: vec![(
                    GeometrySelector::Body("bx".into()),
                    GeometrySelector::Body("table".into()),
                )],
                contacts: vec![],
            },
        )
        .unwrap_err();
    assert!(matches!(err, GeometryError::UnknownBody { ref body } if body == "bx"));
    let err = with_1mm_contact(
        &base,
        &m,
        &g,
        GeometrySelector::Link("table/top".into()),
        GeometrySelector::Body("box".into()),
    )
    .unwrap_err();
    assert!(err.to_string().contains("table/top"));
    assert!(base.with_security_margin(-1.0).is_err());
}

#[test]
fn missing_mesh_error_names_file_and_link() {
    let urdf = r#"<robot name="r"><link name="shell"><collision><geometry><mesh filename="/nonexistent/agimus/shell.stl" scale="1 1 1"/></geometry></collision></link></robot>"#;
    let system = SystemDescription {
        bodies: vec![body("r", urdf, RootJoint::Fixed, [0.0; 3])],
    };
    let m = agimus_runtime::model::Model::build_with_options(
        &system,
        &agimus_runtime::model::PackageResolver::new(),
        &agimus_runtime::model::BuildOptions {
            mesh_policy: agimus_runtime::model::MeshPolicy::Describe,
        },
    )
    .unwrap();
    let err = agimus_runtime::geometry::GeometryModel::build(&m).unwrap_err();
    let mut text = err.to_string();
    let mut source = std::error::Error::source(&err);
    while let Some(s) = source {
        text.push_str(&format!(": {s}"));
        source = s.source();
    }
    assert!(
        text.contains("r/shell") && text.contains("shell.stl"),
        "{text}"
    );
}
