//! What the example benchmarks share: their environment settings, loading a bundled example
//! as the CLI would (task file -> compiled artifact -> model) and the median of a sample.

use std::path::Path;

use agimus_compiler::emit::to_artifact;
use agimus_compiler::spec::{load, LoadOptions};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::Artifact;
use agimus_runtime::model::{Model, PackageResolver};

/// `examples/<name>/task.yaml` (or `examples/<dir>/<file>.yaml` for a name `dir/file`)
/// compiled, and its model; `None` (with a message) when the task does not load.
pub fn load_example(name: &str) -> Option<(Artifact, Model)> {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    // `dir/file` names `examples/dir/file.yaml`; `dir` its `task.yaml`.
    let path = match name.split_once('/') {
        Some((dir, file)) => examples.join(dir).join(format!("{file}.yaml")),
        None => examples.join(name).join("task.yaml"),
    };
    load_task(name, &path, &LoadOptions::default())
}

/// The task file at `path` compiled with `options`, and its model; `None` (with a message
/// naming `name`) when it does not load.
pub fn load_task(name: &str, path: &Path, options: &LoadOptions) -> Option<(Artifact, Model)> {
    let (task, _) = match load(path, options) {
        Ok(ok) => ok,
        Err(diagnostics) => {
            println!(
                "{name}: cannot load the task\n{}",
                agimus_compiler::spec::render_plain(&diagnostics)
            );
            return None;
        }
    };
    let compiled = compile(&task, &CompileOptions::default()).expect("compiles");
    let artifact = to_artifact(&compiled).expect("emits");
    // Meshes the artifact does not embed resolve through the same package paths.
    let resolver = (options.package_paths.iter()).fold(PackageResolver::new(), |r, p| {
        r.with_package_path(p.clone())
    });
    let model = agimus_runtime::artifact::build_model(&artifact, &resolver).expect("model");
    Some((artifact, model))
}

/// The median of `v` (sorted in place); NaN when empty.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The three bundled examples.
pub const EXAMPLES: &str = "ur5-pick-place,dual-arm-handover,talos-box-flip";

/// The examples named by `AGIMUS_BENCH_EXAMPLES` (comma-separated names as
/// [`load_example`] takes them), or by `default`.
pub fn examples(default: &str) -> Vec<String> {
    std::env::var("AGIMUS_BENCH_EXAMPLES")
        .unwrap_or_else(|_| default.to_owned())
        .split(',')
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect()
}

/// The number `AGIMUS_BENCH_<name>` holds, or `default`.
pub fn env_number<T: std::str::FromStr>(name: &str, default: T) -> T {
    env_var_number(&format!("AGIMUS_BENCH_{name}"), default)
}

/// The number the environment variable `var` holds, or `default`.
pub fn env_var_number<T: std::str::FromStr>(var: &str, default: T) -> T {
    std::env::var(var)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
