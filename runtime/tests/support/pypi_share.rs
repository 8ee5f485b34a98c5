//! Where the PyPI packages `example-robot-data` and `hpp-environments` are: their
//! `<site-packages>/cmeel.prefix/share/` folder, from `AGIMUS_PYPI_SHARE` or by asking
//! `python3`. Shared by the runtime's and the compiler's tests and the benches
//! (`#[path = ".../support/pypi_share.rs"] mod pypi_share;`); under `CI=true` their
//! absence is a failure, elsewhere the test says why it did nothing.

use std::path::PathBuf;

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
