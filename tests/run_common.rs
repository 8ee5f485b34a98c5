//! Shared fixture of the end-to-end run tests: compile an example, build its model, run it
//! in the simulated world with the supervisor.

#![allow(dead_code)]

use std::path::Path;
use std::sync::Arc;

use agimus_compiler::emit::to_artifact;
use agimus_compiler::spec::{load, LoadOptions};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::Artifact;
use agimus_runtime::exec::system::{run_artifact, RunOptions};
use agimus_runtime::exec::{ExecObserver, FaultSet, NoObserver, RunReport};
use agimus_runtime::model::{Model, PackageResolver};

/// Compiles `examples/<name>/task.yaml` and builds its model.
pub fn example(name: &str) -> (Artifact, Arc<Model>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
        .join("task.yaml");
    let (task, _warnings) = match load(&path, &LoadOptions::default()) {
        Ok(t) => t,
        Err(errors) => panic!("{name}: {errors:?}"),
    };
    let compiled = compile(&task, &CompileOptions::default()).expect("compiles");
    let artifact = to_artifact(&compiled).expect("emits");
    let model =
        agimus_runtime::artifact::build_model(&artifact, &PackageResolver::new()).expect("model");
    (artifact, Arc::new(model))
}

/// Runs an example with `faults`, seeded, with an optional observer.
pub fn run(
    name: &str,
    faults: &[&str],
    seed: u64,
    observer: Option<&mut dyn ExecObserver>,
) -> RunReport {
    let (artifact, model) = example(name);
    let options = RunOptions {
        seed,
        faults: FaultSet::parse(faults).unwrap(),
        start_offset_m: 0.01,
        start_yaw_rad: 0.1,
        ..RunOptions::default()
    };
    let mut none = NoObserver;
    let observer = match observer {
        Some(o) => o,
        None => &mut none,
    };
    run_artifact(&artifact, model, &options, observer).expect("run set-up")
}

/// Asserts success and the final pose within 1 cm and 2°.
pub fn assert_success(report: &RunReport) {
    assert!(
        report.success,
        "{}\n{:#?}",
        report.summary(),
        report.failures
    );
    for e in &report.final_errors {
        assert!(e.position_m < 0.01 && e.rotation_deg < 2.0, "{e:?}");
    }
}
