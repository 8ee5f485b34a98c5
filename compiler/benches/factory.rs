//! Benchmarks of the compiler core on shared fixtures: Talos box-flip enumeration (grasp
//! vectors + states + transitions + constraint names), Talos full compile (graph,
//! constraints, controllers, artifact JSON), 4 grippers x 5 objects x 2 handles full compile
//! (graph, constraints, controllers).

use agimus_compiler::emit::{artifact_json, to_artifact};
use agimus_compiler::factory::{build_graph, enumerate_grasps, fixtures, RuleSet};
use agimus_compiler::{compile_ir, CompileOptions};
use criterion::{criterion_group, criterion_main, Criterion};

fn talos(c: &mut Criterion) {
    let ir = fixtures::talos_box_flip();
    let rules = RuleSet::new(&ir).unwrap();
    c.bench_function("talos_box_flip/enumerate_grasp_vectors", |b| {
        b.iter(|| {
            enumerate_grasps(
                ir.grippers.len(),
                ir.handles.len(),
                std::hint::black_box(&rules),
            )
            .unwrap()
        })
    });
    c.bench_function("talos_box_flip/enumerate_graph", |b| {
        b.iter(|| build_graph(std::hint::black_box(&ir)).unwrap())
    });
    let options = CompileOptions::default();
    c.bench_function("talos_box_flip/full_compile_and_emit", |b| {
        b.iter(|| {
            let compiled = compile_ir(std::hint::black_box(&ir), &options).unwrap();
            artifact_json(&to_artifact(&compiled).unwrap()).unwrap()
        })
    });
}

fn synthetic(c: &mut Criterion) {
    let ir = fixtures::synthetic(4, 5, 2);
    let options = CompileOptions::default();
    let mut group = c.benchmark_group("synthetic_4x5x2");
    group.sample_size(10);
    group.bench_function("full_compile", |b| {
        b.iter(|| compile_ir(std::hint::black_box(&ir), &options).unwrap())
    });
    group.finish();
    // Peak resident set of the bench process (Linux), which the 4x5x2 compile dominates.
    if let Ok(status) = std::fs::read_to_string("/proc/self/status") {
        if let Some(line) = status.lines().find(|l| l.starts_with("VmHWM")) {
            println!(
                "synthetic_4x5x2: peak RSS of the bench process: {}",
                line[6..].trim()
            );
        }
    }
}

criterion_group!(benches, talos, synthetic);
criterion_main!(benches);
