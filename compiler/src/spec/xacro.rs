//! [`expand`]: xacro files expanded by the `xacro` program (pip package `xacro`, or ROS's).
//!
//! The program is looked up on `PATH` and run as `xacro FILE`; its standard output is the
//! expanded description. Whether a description needs it is the runtime's
//! [`agimus_runtime::model::is_xacro`] (an XML test: expanded URDFs that keep the xacro
//! namespace declaration are plain URDF).

use std::path::Path;
use std::process::Command;

/// Why a xacro file could not be expanded.
#[derive(Debug)]
pub enum XacroFailure {
    /// No `xacro` program on `PATH`.
    NotInstalled,
    /// The program could not be started for another reason.
    Spawn(std::io::Error),
    /// The program ran and failed (its exit code, when it had one, and its last message).
    Failed {
        /// Exit status code.
        status: Option<i32>,
        /// The last non-empty line it wrote on standard error.
        message: String,
    },
    /// The program wrote something that is not UTF-8 text.
    NotText,
}

/// Expands `path` with the xacro program `program` (`None`: no program, as if not
/// installed).
pub fn expand(program: Option<&Path>, path: &Path) -> Result<String, XacroFailure> {
    let Some(program) = program else {
        return Err(XacroFailure::NotInstalled);
    };
    let output = match Command::new(program).arg(path).output() {
        Ok(o) => o,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(XacroFailure::NotInstalled)
        }
        Err(e) => return Err(XacroFailure::Spawn(e)),
    };
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let message = stderr
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("no message")
            .trim()
            .to_owned();
        return Err(XacroFailure::Failed {
            status: output.status.code(),
            message,
        });
    }
    String::from_utf8(output.stdout).map_err(|_| XacroFailure::NotText)
}
