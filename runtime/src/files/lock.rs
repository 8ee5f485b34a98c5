//! [`DirLock`]: one writer per output directory.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Name of the lock file in a locked directory; it holds the writer's process id.
pub const LOCK_FILE: &str = ".agimus.lock";

/// A claim on a directory, released (the lock file removed) when dropped.
#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
}

/// Why a directory cannot be locked.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LockError {
    /// Another process holds the lock.
    #[error("`{}` is being written by another agimus (process {pid}); its lock is `{}`", .dir.display(), .lock.display())]
    Held {
        /// The directory.
        dir: PathBuf,
        /// The lock file.
        lock: PathBuf,
        /// The holder's process id, as written in the lock (`?` if unreadable).
        pid: String,
    },
    /// The lock file cannot be created.
    #[error("cannot create the lock `{}`: {source}", .lock.display())]
    Io {
        /// The lock file.
        lock: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

impl LockError {
    /// How to fix it, in one sentence.
    pub fn hint(&self) -> &'static str {
        match self {
            LockError::Held { .. } => {
                "wait until that command ends, or write into another directory (remove the lock file only if no agimus runs)"
            }
            LockError::Io { .. } => "check that the directory is writable",
        }
    }
}

impl DirLock {
    /// Locks `dir` (which must exist). A lock left by a process that no longer runs (known
    /// on Linux through `/proc`) is taken over.
    pub fn acquire(dir: &Path) -> Result<DirLock, LockError> {
        let path = dir.join(LOCK_FILE);
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    let _ = writeln!(f, "{}", std::process::id());
                    return Ok(DirLock { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let pid = std::fs::read_to_string(&path)
                        .map(|t| t.trim().to_owned())
                        .unwrap_or_default();
                    if holder_is_gone(&pid) {
                        let _ = std::fs::remove_file(&path);
                        continue;
                    }
                    return Err(LockError::Held {
                        dir: dir.to_path_buf(),
                        lock: path,
                        pid: if pid.is_empty() { "?".into() } else { pid },
                    });
                }
                Err(source) => return Err(LockError::Io { lock: path, source }),
            }
        }
        Err(LockError::Held {
            dir: dir.to_path_buf(),
            lock: path,
            pid: "?".into(),
        })
    }
}

/// Whether the process that wrote `pid` into a lock is known not to run any more.
fn holder_is_gone(pid: &str) -> bool {
    let Ok(n) = pid.parse::<u32>() else {
        return false;
    };
    let proc = Path::new("/proc");
    cfg!(target_os = "linux") && proc.join("self").exists() && !proc.join(n.to_string()).exists()
}

impl Drop for DirLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_until_the_first_is_done() {
        let dir = std::env::temp_dir().join(format!("agimus-lock-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let first = DirLock::acquire(&dir).unwrap();
        let e = DirLock::acquire(&dir).unwrap_err();
        assert!(matches!(e, LockError::Held { .. }), "{e}");
        assert!(e.to_string().contains(&std::process::id().to_string()));
        drop(first);
        let again = DirLock::acquire(&dir).unwrap();
        drop(again);
        // A lock left by a process that ended is taken over (Linux only).
        if cfg!(target_os = "linux") {
            std::fs::write(dir.join(LOCK_FILE), "4294967295\n").unwrap();
            drop(DirLock::acquire(&dir).unwrap());
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
