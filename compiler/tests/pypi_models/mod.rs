//! Where the robot models from PyPI are: `pip install example-robot-data hpp-environments`
//! puts their URDFs, SRDFs and meshes under `<site-packages>/cmeel.prefix/share/` (packages
//! `example-robot-data`, `hpp_environments`), found by asking `python3` (or from
//! `AGIMUS_PYPI_SHARE`). `.ci/run` installs them; under `CI=true` a missing model is a
//! failure, elsewhere the test says why it did nothing.

use std::path::PathBuf;

use agimus_compiler::spec::LoadOptions;

#[path = "../../../runtime/tests/support/pypi_share.rs"]
mod pypi_share;
pub use pypi_share::share;

/// `../shared/hpp-suite` (the hpp_tutorial package), beside the repository (this file also
/// serves the benchmarks of the root package: the repository is the ancestor of the crate
/// that holds `Cargo.lock`).
pub fn hpp_suite() -> PathBuf {
    let crate_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = crate_dir
        .ancestors()
        .find(|p| p.join("Cargo.lock").is_file())
        .unwrap_or(crate_dir);
    root.join("../shared/hpp-suite")
}

/// Load options that find the PyPI packages and hpp_tutorial, and nothing from the
/// environment.
pub fn options(share: &std::path::Path) -> LoadOptions {
    LoadOptions {
        package_paths: vec![share.to_path_buf(), hpp_suite()],
        use_environment: false,
        xacro: Some(std::path::PathBuf::from("xacro")),
    }
}
