//! The validated task of one of the repository's examples, read from
//! `examples/<name>/task.yaml`: shared by the compiler tests that start from an example
//! (`#[path = "support/example_task.rs"] mod example_task;`).

use std::path::Path;

use agimus_compiler::ir::TaskIr;
use agimus_compiler::spec::{load, LoadOptions};

/// The validated task of `examples/<name>`, to compile or to edit first; its diagnostics in
/// the panic when it does not load.
pub fn load_example(name: &str) -> TaskIr {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
        .join("task.yaml");
    match load(&path, &LoadOptions::default()) {
        Ok((task, _)) => task.get().clone(),
        Err(diagnostics) => panic!("{name}: {diagnostics:#?}"),
    }
}
