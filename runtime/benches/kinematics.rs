//! Kinematics benchmarks on a shared fixture: Talos (free-flyer root, nq = 39) forward
//! kinematics, forward kinematics plus one frame Jacobian, centre of mass; UR5 forward
//! kinematics. Configurations are drawn once from a seeded generator.

use std::hint::black_box;
use std::path::PathBuf;

use agimus_runtime::math::Pose;
use agimus_runtime::model::configuration::random_configuration;
use agimus_runtime::model::{
    center_of_mass, compute_frame_jacobian, forward_kinematics, BodyDescription, BuildOptions,
    Data, MeshPolicy, Model, PackageResolver, ReferenceFrame, RootJoint, SystemDescription,
    UrdfSource,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A model, its data and a few random configurations.
struct Fixture {
    model: Model,
    data: Data,
    qs: Vec<Vec<f64>>,
}

impl Fixture {
    fn new(file: &str, root: RootJoint) -> Fixture {
        let shared = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared");
        let system = SystemDescription {
            bodies: vec![BodyDescription {
                name: "robot".to_owned(),
                urdf: UrdfSource::File(shared.join("reference-models").join(file)),
                srdf: None,
                root_joint: root,
                base_pose: Pose::IDENTITY,
                extra_frames: Vec::new(),
                translation_bounds: Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.5]]),
                collision: Default::default(),
            }],
        };
        let options = BuildOptions {
            mesh_policy: MeshPolicy::Describe,
        };
        let model = Model::build_with_options(&system, &PackageResolver::new(), &options)
            .expect("reference model builds");
        let data = Data::new(&model);
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let qs = (0..16)
            .map(|_| {
                let mut q = vec![0.0; model.nq()];
                random_configuration(&model, &mut rng, &mut q).expect("bounded");
                q
            })
            .collect();
        Fixture { model, data, qs }
    }
}

fn kinematics(c: &mut Criterion) {
    let mut talos = Fixture::new("talos_reduced.urdf", RootJoint::Freeflyer);
    let frame = talos
        .model
        .frame_id("robot/gripper_left_base_link")
        .expect("frame");
    let mut j = DMatrix::zeros(6, talos.model.nv());
    let mut k = 0;
    c.bench_function("talos_fk", |b| {
        b.iter(|| {
            k = (k + 1) % talos.qs.len();
            forward_kinematics(&talos.model, &mut talos.data, black_box(&talos.qs[k]));
        })
    });
    c.bench_function("talos_fk_frame_jacobian", |b| {
        b.iter(|| {
            k = (k + 1) % talos.qs.len();
            compute_frame_jacobian(
                &talos.model,
                &mut talos.data,
                black_box(&talos.qs[k]),
                frame,
                ReferenceFrame::LocalWorldAligned,
                &mut j,
            );
        })
    });
    c.bench_function("talos_com", |b| {
        b.iter(|| {
            k = (k + 1) % talos.qs.len();
            black_box(center_of_mass(
                &talos.model,
                &mut talos.data,
                black_box(&talos.qs[k]),
            ))
        })
    });
    let mut ur5 = Fixture::new("ur5_robot.urdf", RootJoint::Fixed);
    c.bench_function("ur5_fk", |b| {
        b.iter(|| {
            k = (k + 1) % ur5.qs.len();
            forward_kinematics(&ur5.model, &mut ur5.data, black_box(&ur5.qs[k]));
        })
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
