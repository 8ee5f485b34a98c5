//! [`LoadOptions`]: where `package://` URIs are searched.
//!
//! Resolution is the runtime's [`PackageResolver`]: a `package://<pkg>/<rest>` URI
//! resolves to `<dir>/<pkg>/<rest>` for the first directory holding `<pkg>`, searched in
//! the `package_paths` (`--package-path`) first, then, when `use_environment` is set, the
//! `ROS_PACKAGE_PATH` entries and `<prefix>/share/<pkg>` for every `AMENT_PREFIX_PATH`
//! prefix. Plain relative paths are relative to the task file's directory.

use std::path::{Path, PathBuf};

use agimus_runtime::model::{ModelError, PackageResolver};

/// Options of [`super::load`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// Extra package directories, searched first, in order.
    pub package_paths: Vec<PathBuf>,
    /// Also search `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`.
    pub use_environment: bool,
    /// The program that expands xacro files (default `xacro`, looked up on `PATH`);
    /// `None` refuses xacro files as when the program is not installed.
    pub xacro: Option<PathBuf>,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            package_paths: Vec::new(),
            use_environment: true,
            xacro: Some(PathBuf::from("xacro")),
        }
    }
}

/// Why a URI does not resolve.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Unresolved {
    /// No search directory holds the package.
    Package {
        /// The package name.
        package: String,
        /// The directories tried.
        searched: Vec<PathBuf>,
    },
    /// A scheme other than `package://` and `file://`, or an empty URI.
    Unsupported,
}

impl LoadOptions {
    /// The runtime resolver these options describe (the environment is read now).
    pub fn resolver(&self) -> PackageResolver {
        let mut r = if self.use_environment {
            PackageResolver::from_env()
        } else {
            PackageResolver::new()
        };
        for p in &self.package_paths {
            r = r.with_package_path(p.clone());
        }
        r
    }

    /// Resolves a URI or path written in a task file located in `base_dir`.
    pub fn resolve(&self, uri: &str, base_dir: &Path) -> Result<PathBuf, Unresolved> {
        resolve_with(&self.resolver(), uri, base_dir)
    }
}

/// Resolves a URI or path with `resolver`, relative paths against `base_dir`.
pub(crate) fn resolve_with(
    resolver: &PackageResolver,
    uri: &str,
    base_dir: &Path,
) -> Result<PathBuf, Unresolved> {
    match resolver.resolve_relative_to(uri, Some(base_dir)) {
        Ok(p) => Ok(p),
        Err(ModelError::UnresolvedPackage {
            package, searched, ..
        }) => Err(Unresolved::Package { package, searched }),
        Err(_) => Err(Unresolved::Unsupported),
    }
}
