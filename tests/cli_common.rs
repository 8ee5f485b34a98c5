//! What the binary's end-to-end tests share: running `agimus` (stdin closed, no package
//! paths from the environment), a scratch directory per test under `CARGO_TARGET_TMPDIR`,
//! and edited copies of the UR5 example.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `agimus ARGS` run in `dir`.
pub fn agimus_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_agimus"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .env_remove("ROS_PACKAGE_PATH")
        .env_remove("AMENT_PREFIX_PATH")
        .output()
        .expect("the agimus binary runs")
}

/// `agimus ARGS` run at the repository root.
pub fn agimus(args: &[&str]) -> Output {
    agimus_in(&root(), args)
}

/// `agimus COMMAND TASK -o OUT FLAGS…` run at the repository root.
pub fn agimus_to(command: &str, task: impl AsRef<Path>, out: &Path, flags: &[&str]) -> Output {
    let task = task.as_ref().to_str().unwrap();
    let mut args = vec![command, task, "-o", out.to_str().unwrap()];
    args.extend_from_slice(flags);
    agimus(&args)
}

/// An empty directory `group/name` for one test.
pub fn scratch_in(group: &str, name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Output bytes as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A copy of the UR5 example, its models beside it, whose task file has `edit` applied, in
/// `dir`.
pub fn edited_ur5(dir: &Path, edit: impl Fn(&str) -> String) -> PathBuf {
    let src = root().join("examples/ur5-pick-place");
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    for entry in std::fs::read_dir(src.join("models")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), models.join(entry.file_name())).unwrap();
    }
    let task = std::fs::read_to_string(src.join("task.yaml")).unwrap();
    let edited = edit(&task);
    assert_ne!(edited, task, "the edit changed nothing");
    let path = dir.join("task.yaml");
    std::fs::write(&path, edited).unwrap();
    path
}
