//! Collision benchmarks on the example models: one configuration check of every pair of a
//! state (Talos + box + table, box placed on the table), and certified validation of a
//! 1 rad joint-space segment of a UR5 next to its table and box, whole and as the planner
//! hands it over (50 points 0.02 rad apart: segment by segment, and as one polyline).
//!
//! The same two scenes with the robots of example-robot-data (their collision meshes, found
//! under `$AGIMUS_PYPI_SHARE`, the PyPI `share` folder) compare the mesh models: convex
//! hull, convex decomposition and exact mesh, in the same run (build time printed).

use std::f64::consts::FRAC_PI_2;
use std::hint::black_box;
use std::path::PathBuf;

use agimus_runtime::geometry::{
    CollisionPairs, ContactAllowance, GeometryModel, GeometrySelector, PairExclusions,
};
use agimus_runtime::math::Pose;
use agimus_runtime::model::configuration::interpolate;
use agimus_runtime::model::{
    BodyCollision, BodyDescription, MeshModel, Model, PackageResolver, RootJoint,
    SystemDescription, UrdfSource,
};
use agimus_runtime::planner::{
    ConfigurationValidator, ContinuousOptions, ContinuousValidator, Polyline,
};
use criterion::{criterion_group, criterion_main, Criterion};

fn example(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(path)
}

fn body(name: &str, urdf: &str, srdf: Option<&str>, root_joint: RootJoint) -> BodyDescription {
    body_at(name, example(urdf), srdf.map(example), root_joint)
}

fn body_at(
    name: &str,
    urdf: PathBuf,
    srdf: Option<PathBuf>,
    root_joint: RootJoint,
) -> BodyDescription {
    BodyDescription {
        name: name.to_string(),
        urdf: UrdfSource::File(urdf),
        srdf: srdf.map(|s| std::fs::read_to_string(s).expect("SRDF")),
        root_joint,
        base_pose: Pose::IDENTITY,
        extra_frames: Vec::new(),
        translation_bounds: None,
        collision: Default::default(),
    }
}

/// A model, its geometry and the pair set of the "box placed on the table" state.
struct Fixture {
    model: Model,
    geometry: GeometryModel,
    pairs: CollisionPairs,
}

fn fixture(bodies: Vec<BodyDescription>, resolver: &PackageResolver) -> Fixture {
    let model = Model::build(&SystemDescription { bodies }, resolver).expect("model");
    let start = std::time::Instant::now();
    let geometry = GeometryModel::build(&model).expect("geometry");
    let models: std::collections::BTreeSet<&str> = geometry
        .objects()
        .iter()
        .filter_map(|o| o.mesh_model.map(MeshModel::as_str))
        .collect();
    if !models.is_empty() {
        eprintln!(
            "geometry of {} ({models:?}) built in {:.3} s",
            model.bodies()[0].name,
            start.elapsed().as_secs_f64()
        );
    }
    let pairs = CollisionPairs::base(&model, &geometry)
        .with_exclusions(
            &model,
            &geometry,
            &PairExclusions {
                excluded: vec![],
                contacts: vec![ContactAllowance {
                    a: GeometrySelector::Body("box".into()),
                    b: GeometrySelector::Body("table".into()),
                    allowed_penetration_m: 1e-3,
                }],
            },
        )
        .expect("pairs");
    Fixture {
        model,
        geometry,
        pairs,
    }
}

fn set(model: &Model, q: &mut [f64], joint: &str, values: &[f64]) {
    let j = model.joint(
        model
            .joint_id(joint)
            .unwrap_or_else(|| panic!("no joint {joint}")),
    );
    q[j.idx_q..j.idx_q + values.len()].copy_from_slice(values);
}

/// Talos (`talos`, a body) with the example's box and table, and its half-sitting
/// configuration with the box on the table.
fn talos_scene(talos: BodyDescription, resolver: &PackageResolver) -> (Fixture, Vec<f64>) {
    let f = fixture(
        vec![
            talos,
            body(
                "box",
                "talos-box-flip/models/box.urdf",
                None,
                RootJoint::Freeflyer,
            ),
            body(
                "table",
                "talos-box-flip/models/table.urdf",
                None,
                RootJoint::Freeflyer,
            ),
        ],
        resolver,
    );
    let m = &f.model;
    let mut q = m.neutral().as_slice().to_vec();
    // The half-sitting posture of the example's SRDF, the box on the table.
    set(
        m,
        &mut q,
        "talos/root_joint",
        &[0.0, 0.0, 1.01927, 0.0, 0.0, 0.0, 1.0],
    );
    for (side, sign) in [("left", 1.0), ("right", -1.0)] {
        set(
            m,
            &mut q,
            &format!("talos/arm_{side}_1_joint"),
            &[sign * 0.25847],
        );
        set(
            m,
            &mut q,
            &format!("talos/arm_{side}_2_joint"),
            &[sign * 0.173046],
        );
        set(
            m,
            &mut q,
            &format!("talos/arm_{side}_4_joint"),
            &[-0.525366],
        );
        set(m, &mut q, &format!("talos/arm_{side}_7_joint"), &[0.1]);
        set(
            m,
            &mut q,
            &format!("talos/leg_{side}_3_joint"),
            &[-0.411354],
        );
        set(m, &mut q, &format!("talos/leg_{side}_4_joint"), &[0.859395]);
        set(
            m,
            &mut q,
            &format!("talos/leg_{side}_5_joint"),
            &[-0.448041],
        );
        set(
            m,
            &mut q,
            &format!("talos/leg_{side}_6_joint"),
            &[-0.001708],
        );
    }
    set(m, &mut q, "talos/torso_2_joint", &[0.006761]);
    set(
        m,
        &mut q,
        "box/root_joint",
        &[0.38, 0.0, 0.8751, 0.0, 0.0, 0.0, 1.0],
    );
    (f, q)
}

/// One configuration check of the Talos scene, as `name`.
fn bench_talos(c: &mut Criterion, name: &str, f: &Fixture, q: &[f64]) {
    let m = &f.model;
    let mut validator = ConfigurationValidator::new(m, &f.geometry);
    let outcome = validator.validate(m, &f.geometry, &f.pairs, q);
    eprintln!(
        "talos + box + table: {} geometries, {} pairs, half-sitting {}",
        f.geometry.len(),
        f.pairs.len(),
        match outcome {
            Ok(()) => "collision-free".to_string(),
            Err(c) => format!("collides: {:?}", c.names(&f.geometry)),
        }
    );
    c.bench_function(name, |b| {
        b.iter(|| {
            black_box(
                validator
                    .validate(m, &f.geometry, &f.pairs, black_box(q))
                    .is_ok(),
            )
        })
    });
}

fn talos(c: &mut Criterion) {
    let talos = body(
        "talos",
        "talos-box-flip/models/talos.urdf",
        Some("talos-box-flip/models/talos.srdf"),
        RootJoint::Freeflyer,
    );
    let (f, q) = talos_scene(talos, &PackageResolver::new());
    bench_talos(
        c,
        "collision/talos_box_table/validate_configuration",
        &f,
        &q,
    );
}

/// The PyPI `share` folder holding example-robot-data (required by the mesh benches).
fn pypi_share() -> PathBuf {
    let share = std::env::var_os("AGIMUS_PYPI_SHARE").map(PathBuf::from);
    match share.filter(|p| p.join("example-robot-data").is_dir()) {
        Some(p) => p,
        None => panic!(
            "set AGIMUS_PYPI_SHARE to the `cmeel.prefix/share` folder of `pip install example-robot-data`"
        ),
    }
}

/// The reference robot `urdf` (in `../shared/reference-models`) as body `name`, every mesh
/// given `model`.
fn reference_body(
    name: &str,
    urdf: &str,
    srdf: &str,
    root: RootJoint,
    model: MeshModel,
) -> BodyDescription {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference-models");
    let mut b = body_at(name, dir.join(urdf), Some(dir.join(srdf)), root);
    b.collision = BodyCollision {
        model,
        ..BodyCollision::default()
    };
    b
}

const MESH_MODELS: [MeshModel; 3] = [
    MeshModel::ConvexHull,
    MeshModel::ConvexDecomposition,
    MeshModel::Mesh,
];

fn talos_meshes(c: &mut Criterion) {
    let resolver = PackageResolver::new().with_package_path(pypi_share());
    for model in MESH_MODELS {
        let talos = reference_body(
            "talos",
            "talos_reduced.urdf",
            "talos.srdf",
            RootJoint::Freeflyer,
            model,
        );
        let (f, q) = talos_scene(talos, &resolver);
        let name = format!(
            "collision/talos_meshes_{}/validate_configuration",
            model.as_str()
        );
        bench_talos(c, &name, &f, &q);
    }
}

/// The UR5 (`ur5`, a body) with the example's box and table, and the two ends of a 1 rad
/// joint-space segment.
fn ur5_scene(ur5: BodyDescription, resolver: &PackageResolver) -> (Fixture, Vec<f64>, Vec<f64>) {
    let f = fixture(
        vec![
            ur5,
            body(
                "box",
                "ur5-pick-place/models/box.urdf",
                None,
                RootJoint::Freeflyer,
            ),
            body(
                "table",
                "ur5-pick-place/models/table.urdf",
                None,
                RootJoint::Fixed,
            ),
        ],
        resolver,
    );
    let m = &f.model;
    let mut q0 = m.neutral().as_slice().to_vec();
    let arm0 = [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0];
    let names = [
        "shoulder_pan",
        "shoulder_lift",
        "elbow",
        "wrist_1",
        "wrist_2",
        "wrist_3",
    ];
    for (name, v) in names.iter().zip(arm0) {
        set(m, &mut q0, &format!("ur5/{name}_joint"), &[v]);
    }
    set(
        m,
        &mut q0,
        "box/root_joint",
        &[0.5, -0.2, 0.0201, 0.0, 0.0, 0.0, 1.0],
    );
    // A segment of joint-space length 1 rad: every arm joint moves 1/√6 rad.
    let step = 1.0 / 6f64.sqrt();
    let signs = [1.0, 1.0, -1.0, 1.0, 1.0, -1.0];
    let mut q1 = q0.clone();
    for (name, (v, s)) in names.iter().zip(arm0.iter().zip(signs)) {
        set(m, &mut q1, &format!("ur5/{name}_joint"), &[v + s * step]);
    }
    (f, q0, q1)
}

/// Certified validation of the UR5 segment, as `name`.
fn bench_ur5_segment(c: &mut Criterion, name: &str, f: &Fixture, q0: &[f64], q1: &[f64]) {
    let m = &f.model;
    let mut validator =
        ContinuousValidator::new(m, &f.geometry, &f.pairs, ContinuousOptions::default())
            .expect("validator");
    let result = validator.validate_segment(m, &f.geometry, &f.pairs, q0, q1);
    eprintln!(
        "ur5 + box + table: {} geometries, {} pairs, 1 rad segment valid = {}, valid_until = {:.4}, {} samples",
        f.geometry.len(),
        f.pairs.len(),
        result.is_valid(),
        result.valid_until,
        result.samples
    );
    c.bench_function(name, |b| {
        b.iter(|| {
            black_box(validator.validate_segment(
                m,
                &f.geometry,
                &f.pairs,
                black_box(q0),
                black_box(q1),
            ))
        })
    });
}

fn ur5(c: &mut Criterion) {
    let ur5 = body(
        "ur5",
        "ur5-pick-place/models/ur5.urdf",
        Some("ur5-pick-place/models/ur5.srdf"),
        RootJoint::Fixed,
    );
    let (f, q0, q1) = ur5_scene(ur5, &PackageResolver::new());
    bench_ur5_segment(c, "collision/ur5/certified_segment_1rad", &f, &q0, &q1);
    let m = &f.model;
    let mut validator =
        ContinuousValidator::new(m, &f.geometry, &f.pairs, ContinuousOptions::default())
            .expect("validator");
    // The same segment as the planner's path projection hands it over: 50 points 0.02 rad
    // apart, validated segment by segment (as before 34c9d8f) and as one polyline.
    let mut polyline = Polyline::new(m.nq());
    let mut q = q0.clone();
    for i in 0..=50 {
        interpolate(m, &q0, &q1, i as f64 / 50.0, &mut q);
        polyline.push(&q);
    }
    let by_segment = |validator: &mut ContinuousValidator| {
        (1..polyline.len())
            .map(|k| {
                validator.validate_segment(
                    m,
                    &f.geometry,
                    &f.pairs,
                    polyline.point(k - 1),
                    polyline.point(k),
                )
            })
            .take_while(|r| r.is_valid())
            .map(|r| r.samples)
            .sum::<usize>()
    };
    let whole = validator.validate_polyline(m, &f.geometry, &f.pairs, &polyline);
    eprintln!(
        "ur5 50-segment polyline: valid = {}, {} samples as one polyline, {} segment by segment",
        whole.is_valid(),
        whole.samples,
        by_segment(&mut validator)
    );
    c.bench_function("collision/ur5/polyline_50_segments_one_by_one", |b| {
        b.iter(|| black_box(by_segment(&mut validator)))
    });
    c.bench_function("collision/ur5/polyline_50_segments_as_one", |b| {
        b.iter(|| {
            black_box(validator.validate_polyline(m, &f.geometry, &f.pairs, black_box(&polyline)))
        })
    });
}

fn ur5_meshes(c: &mut Criterion) {
    let resolver = PackageResolver::new().with_package_path(pypi_share());
    for model in MESH_MODELS {
        let ur5 = reference_body("ur5", "ur5_robot.urdf", "ur5.srdf", RootJoint::Fixed, model);
        let (f, q0, q1) = ur5_scene(ur5, &resolver);
        let name = format!(
            "collision/ur5_meshes_{}/certified_segment_1rad",
            model.as_str()
        );
        bench_ur5_segment(c, &name, &f, &q0, &q1);
    }
}

criterion_group!(benches, talos, ur5, talos_meshes, ur5_meshes);
criterion_main!(benches);
