//! Loading the Talos box-flip example: YAML parse + deserialize + validation against the
//! URDF/SRDF (`spec::load`), the same followed by the system `Model` build, the whole
//! `agimus compile` (task file -> artifact JSON), and the runtime's load of that artifact
//! (JSON -> `Artifact` with hash checks -> `ConstraintGraph`); and the parse (YAML +
//! deserialize, no models) of a 50 MB task file: the UR5 example with as many boxes as
//! make 50 MB (the bound to meet is 2 s).

use std::path::Path;

use agimus_compiler::emit::{artifact_json, to_artifact};
use agimus_compiler::spec::{load, parse_task, LoadOptions, SourceFile};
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

/// The UR5 example with boxes added under `objects` until the text has `bytes` bytes.
fn large_task(bytes: usize) -> String {
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/ur5-pick-place/task.yaml"),
    )
    .expect("the UR5 example");
    let at = base.find("environment:").expect("an environment section");
    let mut text = base[..at].to_string();
    let mut n = 0;
    while text.len() < bytes {
        text.push_str(&format!(
            "  box{n}: {{urdf: models/box.urdf, root_joint: freeflyer, \
             translation_bounds: [[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]], \
             handles: {{handle: {{link: base_link, pose: {{xyz: [0, 0, 0], \
             quat_xyzw: [0, 0.7071067811865476, 0, 0.7071067811865476]}}, clearance: 0.05}}}}, \
             contacts: {{bottom: {{link: base_link, polygon: [[-0.02, -0.02, -0.02], \
             [-0.02, 0.02, -0.02], [0.02, 0.02, -0.02], [0.02, -0.02, -0.02]]}}}}}}\n"
        ));
        n += 1;
    }
    text.push_str(&base[at..]);
    text
}

fn bench_large(c: &mut Criterion) {
    let text = large_task(50_000_000);
    let source = SourceFile::new("large.yaml", text);
    let mut group = c.benchmark_group("large");
    group.sample_size(10);
    group.bench_function("parse_task_50_mb", |b| {
        b.iter(|| {
            let (file, diagnostics) = parse_task(std::hint::black_box(&source));
            assert!(file.is_some() && diagnostics.is_empty());
            std::hint::black_box(file);
        })
    });
    group.finish();
}

criterion_group!(benches, bench_load, bench_large);
criterion_main!(benches);
