//! [`PackageResolver`]: resolution of `package://` URIs (and `file://` URIs, plain paths).
//!
//! A `package://<pkg>/<rest>` URI resolves to `<dir>/<pkg>/<rest>` for the first directory
//! holding `<pkg>`, searched in this order: the extra `--package-path` directories, the
//! `ROS_PACKAGE_PATH` entries (an entry may be the package directory itself or contain it),
//! then `<prefix>/share/<pkg>` for every `AMENT_PREFIX_PATH` prefix. The environment is read
//! when the resolver is made ([`PackageResolver::from_env`]), not at each resolution.

use std::path::{Path, PathBuf};

use super::ModelError;

/// Resolves `package://` URIs to file paths.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PackageResolver {
    package_paths: Vec<PathBuf>,
    ros_package_path: Vec<PathBuf>,
    ament_prefixes: Vec<PathBuf>,
}

impl PackageResolver {
    /// A resolver with no search directories (only `file://` URIs and paths resolve).
    pub fn new() -> PackageResolver {
        PackageResolver::default()
    }

    /// A resolver reading `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH` from the environment.
    pub fn from_env() -> PackageResolver {
        let mut r = PackageResolver::new();
        if let Ok(p) = std::env::var("ROS_PACKAGE_PATH") {
            r = r.with_ros_package_path(&p);
        }
        if let Ok(p) = std::env::var("AMENT_PREFIX_PATH") {
            r = r.with_ament_prefix_path(&p);
        }
        r
    }

    /// Adds a `--package-path` directory (searched first, in the order added): a directory
    /// containing package directories, or a package directory itself.
    pub fn with_package_path(mut self, dir: impl Into<PathBuf>) -> PackageResolver {
        self.package_paths.push(dir.into());
        self
    }

    /// Sets the `ROS_PACKAGE_PATH`-style list (entries separated by `:`).
    pub fn with_ros_package_path(mut self, list: &str) -> PackageResolver {
        self.ros_package_path = split_path_list(list);
        self
    }

    /// Sets the `AMENT_PREFIX_PATH`-style list of install prefixes (separated by `:`).
    pub fn with_ament_prefix_path(mut self, list: &str) -> PackageResolver {
        self.ament_prefixes = split_path_list(list);
        self
    }

    /// The directory of package `package`, if found.
    pub fn find_package(&self, package: &str) -> Option<PathBuf> {
        self.candidates(package).into_iter().find(|p| p.is_dir())
    }

    fn candidates(&self, package: &str) -> Vec<PathBuf> {
        let mut c = Vec::new();
        for dir in self.package_paths.iter().chain(&self.ros_package_path) {
            c.push(dir.join(package));
            if dir.file_name().is_some_and(|n| n == package) {
                c.push(dir.clone());
            }
        }
        for prefix in &self.ament_prefixes {
            c.push(prefix.join("share").join(package));
        }
        c
    }

    /// Resolves a URI: `package://pkg/rest` through the search directories, `file:///abs`
    /// and plain paths as they are. The file itself need not exist; the package must.
    pub fn resolve(&self, uri: &str) -> Result<PathBuf, ModelError> {
        self.resolve_relative_to(uri, None)
    }

    /// Like [`PackageResolver::resolve`], but a relative plain path is taken relative to
    /// `base_dir` (e.g. the directory of the URDF that names it).
    pub fn resolve_relative_to(
        &self,
        uri: &str,
        base_dir: Option<&Path>,
    ) -> Result<PathBuf, ModelError> {
        if let Some(rest) = uri.strip_prefix("package://") {
            let (package, path) = rest.split_once('/').unwrap_or((rest, ""));
            if package.is_empty() {
                return Err(ModelError::UnsupportedUri {
                    uri: uri.to_owned(),
                });
            }
            return match self.find_package(package) {
                Some(dir) => Ok(if path.is_empty() { dir } else { dir.join(path) }),
                None => Err(ModelError::UnresolvedPackage {
                    uri: uri.to_owned(),
                    package: package.to_owned(),
                    searched: self.candidates(package),
                }),
            };
        }
        if let Some(path) = uri.strip_prefix("file://") {
            return Ok(PathBuf::from(path));
        }
        if uri.contains("://") || uri.is_empty() {
            return Err(ModelError::UnsupportedUri {
                uri: uri.to_owned(),
            });
        }
        let p = PathBuf::from(uri);
        Ok(match base_dir {
            Some(base) if p.is_relative() => base.join(p),
            _ => p,
        })
    }
}

fn split_path_list(list: &str) -> Vec<PathBuf> {
    list.split(':')
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .collect()
}
