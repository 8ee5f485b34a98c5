//! Loading the Talos box-flip example: YAML parse + deserialize + validation against the
//! URDF/SRDF (`spec::load`), and the same followed by the system `Model` build.

use std::path::Path;

use agimus_compiler::spec::{load, LoadOptions};
use agimus_runtime::model::{BuildOptions, Model, PackageResolver};
use criterion::{criterion_group, criterion_main, Criterion};

fn talos_task() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/talos-box-flip/task.yaml")
}

fn bench_load(c: &mut Criterion) {
    let path = talos_task();
    let options = LoadOptions {
        package_paths: Vec::new(),
        use_environment: false,
    };
    c.bench_function("spec_load_talos", |b| {
        b.iter(|| {
            let (ir, _) = load(&path, &options).expect("the Talos example is valid");
            std::hint::black_box(ir);
        })
    });
    let resolver = PackageResolver::new();
    let build = BuildOptions::default();
    c.bench_function("spec_load_and_model_build_talos", |b| {
        b.iter(|| {
            let (ir, _) = load(&path, &options).expect("the Talos example is valid");
            let model =
                Model::build_with_options(&ir.system, &resolver, &build).expect("model builds");
            std::hint::black_box(model);
        })
    });
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
