//! Loading the Talos box-flip example: YAML parse + deserialize + validation against the
//! URDF/SRDF (`spec::load`), the same followed by the system `Model` build, the whole
//! `agimus compile` (task file -> artifact JSON), and the runtime's load of that artifact
//! (JSON -> `Artifact` with hash checks -> `ConstraintGraph`).

use std::path::Path;

use agimus_compiler::emit::{artifact_json, to_artifact};
use agimus_compiler::spec::{load, LoadOptions};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::artifact_from_json;
use agimus_runtime::graph::ConstraintGraph;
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
        xacro: None,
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
    let compile_options = CompileOptions::default();
    c.bench_function("compile_talos_task_file_to_artifact_json", |b| {
        b.iter(|| {
            let (ir, _) = load(&path, &options).expect("the Talos example is valid");
            let compiled = compile(&ir, &compile_options).expect("compiles");
            artifact_json(&to_artifact(&compiled).expect("artifact")).expect("json")
        })
    });
    let (ir, _) = load(&path, &options).expect("the Talos example is valid");
    let json =
        artifact_json(&to_artifact(&compile(&ir, &compile_options).unwrap()).unwrap()).unwrap();
    c.bench_function("artifact_load_talos", |b| {
        b.iter(|| {
            let artifact = artifact_from_json(std::hint::black_box(&json)).expect("loads");
            let graph = ConstraintGraph::from_artifact(&artifact).expect("graph");
            std::hint::black_box((artifact, graph));
        })
    });
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
