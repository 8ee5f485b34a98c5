//! Where the robot models from PyPI are: `pip install example-robot-data hpp-environments`
//! puts their URDFs, SRDFs and meshes under `<site-packages>/cmeel.prefix/share/` (packages
//! `example-robot-data`, `hpp_environments`), found by asking `python3` (or from
//! `AGIMUS_PYPI_SHARE`). `.ci/run` installs them; under `CI=true` a missing model is a
//! failure, elsewhere the test says why it did nothing.

use std::path::PathBuf;

use agimus_compiler::spec::LoadOptions;

/// The `share` folder holding the PyPI packages, or `None` (with the reason printed; a
/// panic under `CI=true`).
pub fn share() -> Option<PathBuf> {
    let found = std::env::var_os("AGIMUS_PYPI_SHARE")
        .map(PathBuf::from)
        .or_else(|| {
            let out = std::process::Command::new("python3")
                .args([
                    "-c",
                    "import sysconfig; print(sysconfig.get_paths()['purelib'])",
                ])
                .output()
                .ok()?;
            let site = String::from_utf8(out.stdout).ok()?;
            Some(
                PathBuf::from(site.trim())
                    .join("cmeel.prefix")
                    .join("share"),
            )
        })
        .filter(|p| p.join("example-robot-data").is_dir() && p.join("hpp_environments").is_dir());
    if found.is_none() {
        let why =
            "the PyPI models are not installed (pip install example-robot-data hpp-environments)";
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("{why}");
        }
        eprintln!("skipped: {why}");
    }
    found
}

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
