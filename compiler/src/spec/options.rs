//! [`LoadOptions`]: where `package://` URIs are searched.
//!
//! A `package://<pkg>/<rest>` URI resolves to `<dir>/<pkg>/<rest>` for the first directory
//! holding `<pkg>`: first the `package_paths` (`--package-path`), then, when
//! `use_environment` is set, the `ROS_PACKAGE_PATH` entries (an entry may also be the
//! package directory itself) and `<prefix>/share/<pkg>` for every `AMENT_PREFIX_PATH`
//! prefix. Plain relative paths are relative to the task file's directory.

use std::path::{Path, PathBuf};

/// Options of [`super::load`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// Extra package directories, searched first, in order.
    pub package_paths: Vec<PathBuf>,
    /// Also search `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`.
    pub use_environment: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            package_paths: Vec::new(),
            use_environment: true,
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
    fn candidates(&self, package: &str) -> Vec<PathBuf> {
        let mut dirs: Vec<PathBuf> = self.package_paths.clone();
        let mut prefixes = Vec::new();
        if self.use_environment {
            if let Ok(p) = std::env::var("ROS_PACKAGE_PATH") {
                dirs.extend(std::env::split_paths(&p).filter(|d| !d.as_os_str().is_empty()));
            }
            if let Ok(p) = std::env::var("AMENT_PREFIX_PATH") {
                prefixes.extend(std::env::split_paths(&p).filter(|d| !d.as_os_str().is_empty()));
            }
        }
        let mut c = Vec::new();
        for dir in dirs {
            if dir.file_name().is_some_and(|n| n == package) {
                c.push(dir.clone());
            }
            c.push(dir.join(package));
        }
        c.extend(prefixes.into_iter().map(|p| p.join("share").join(package)));
        c
    }

    /// Resolves a URI or path written in a task file located in `base_dir`.
    pub fn resolve(&self, uri: &str, base_dir: &Path) -> Result<PathBuf, Unresolved> {
        if let Some(rest) = uri.strip_prefix("package://") {
            let (package, path) = rest.split_once('/').unwrap_or((rest, ""));
            if package.is_empty() {
                return Err(Unresolved::Unsupported);
            }
            let searched = self.candidates(package);
            return match searched.iter().find(|d| d.is_dir()) {
                Some(dir) => Ok(dir.join(path)),
                None => Err(Unresolved::Package {
                    package: package.to_string(),
                    searched,
                }),
            };
        }
        if let Some(path) = uri.strip_prefix("file://") {
            return Ok(PathBuf::from(path));
        }
        if uri.is_empty() || uri.contains("://") {
            return Err(Unresolved::Unsupported);
        }
        Ok(base_dir.join(uri))
    }
}
