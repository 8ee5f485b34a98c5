//! The output directory of `compile`, `plan` and `run`: it holds the outputs of one command.
//!
//! [`OutputDir::claim`] creates the directory, locks it against a second agimus writing
//! there at the same time (`.agimus.lock`), and removes the files an earlier command wrote
//! there (`artifact.json`, `graph.dot`, `graph.svg`, `plan.json`, `plan.<N>.json`,
//! `trajectory.<robot>.json`, `diagnostics.json`, `trajectory.csv`, `run.mcap`, `report.json`, `report.html`, and the
//! temporary files of an interrupted write) — except the artifact the command reads when it
//! lives in that directory, with its graph drawings. Other files are left alone. Symbolic
//! links among those names are removed, never followed.

use std::path::{Path, PathBuf};

use agimus_runtime::files::DirLock;

use crate::Failure;

/// The outputs of `compile` (kept when the command's input artifact is in the directory).
const COMPILE_OUTPUTS: &[&str] = &["artifact.json", "graph.dot", "graph.svg"];

/// The outputs of `plan` and `run` (besides `plan.<N>.json`).
const RUN_OUTPUTS: &[&str] = &[
    "plan.json",
    "diagnostics.json",
    "trajectory.csv",
    "run.mcap",
    "report.json",
    "report.html",
];

/// A claimed output directory; the lock is released when it is dropped.
pub struct OutputDir {
    path: PathBuf,
    _lock: DirLock,
}

impl OutputDir {
    /// Creates and locks `dir` and removes the stale outputs of an earlier command; the
    /// artifact `input` (if it is in `dir`) and its drawings are kept.
    pub fn claim(dir: &Path, input: Option<&Path>) -> Result<OutputDir, Failure> {
        std::fs::create_dir_all(dir).map_err(|e| {
            Failure::error(
                format!("cannot create the output directory `{}`", dir.display()),
                e,
            )
        })?;
        let lock = DirLock::acquire(dir).map_err(|e| {
            let hint = e.hint();
            Failure::caused_by(e).with_hint(hint)
        })?;
        let keep_artifact = input.is_some_and(|i| same_dir(i, dir));
        let entries = std::fs::read_dir(dir)
            .map_err(|e| Failure::error(format!("cannot list `{}`", dir.display()), e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(name) = name.to_str() else { continue };
            let stale = RUN_OUTPUTS.contains(&name)
                || is_numbered_plan(name)
                || is_exported_trajectory(name)
                || is_temporary(name)
                || (!keep_artifact && COMPILE_OUTPUTS.contains(&name));
            if !stale {
                continue;
            }
            let path = entry.path();
            let is_dir = std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir());
            if is_dir {
                return Err(Failure::message(format!(
                    "`{}` is a directory where agimus writes a file",
                    path.display()
                ))
                .with_hint("remove or rename it, or write into another directory"));
            }
            std::fs::remove_file(&path).map_err(|e| {
                Failure::error(
                    format!("cannot remove the earlier output `{}`", path.display()),
                    e,
                )
            })?;
        }
        Ok(OutputDir {
            path: dir.to_path_buf(),
            _lock: lock,
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Whether the file `file` lies directly in `dir` (both resolved).
fn same_dir(file: &Path, dir: &Path) -> bool {
    let parent = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match (parent.canonicalize(), dir.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// `plan.<N>.json`: the plan of the N-th planning request of a run.
fn is_numbered_plan(name: &str) -> bool {
    name.strip_prefix("plan.")
        .and_then(|r| r.strip_suffix(".json"))
        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

/// `trajectory.<robot>.json`: a plan exported as a robot's joint trajectory.
fn is_exported_trajectory(name: &str) -> bool {
    name.strip_prefix("trajectory.")
        .and_then(|r| r.strip_suffix(".json"))
        .is_some_and(|robot| !robot.is_empty())
}

/// `.<output>.<pid>-<n>.tmp`: a write that was interrupted.
fn is_temporary(name: &str) -> bool {
    let Some(rest) = name.strip_prefix('.').and_then(|r| r.strip_suffix(".tmp")) else {
        return false;
    };
    COMPILE_OUTPUTS
        .iter()
        .chain(RUN_OUTPUTS)
        .chain([&"plan", &"trajectory."])
        .any(|o| rest.starts_with(o))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_outputs_are_removed_and_other_files_kept() {
        let dir = std::env::temp_dir().join(format!("agimus-outdir-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for f in [
            "artifact.json",
            "graph.svg",
            "plan.json",
            "plan.3.json",
            "report.json",
            ".run.mcap.123-0.tmp",
            "notes.txt",
            "plan.backup.json",
            "trajectory.ur5.json",
        ] {
            std::fs::write(dir.join(f), "x").unwrap();
        }
        let artifact = dir.join("artifact.json");
        {
            let out = OutputDir::claim(&dir, Some(&artifact)).unwrap();
            assert!(
                OutputDir::claim(&dir, None).is_err(),
                "the lock refuses a second writer"
            );
            assert_eq!(out.path(), dir);
        }
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(
            left,
            [
                "artifact.json",
                "graph.svg",
                "notes.txt",
                "plan.backup.json"
            ]
        );
        drop(OutputDir::claim(&dir, None).unwrap());
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, ["notes.txt", "plan.backup.json"]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
