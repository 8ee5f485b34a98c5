//! Reading input files: regular files only, within a size bound, UTF-8 for texts.

use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

/// What an input file is; each kind has its size bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum InputKind {
    /// A task file (YAML): at most 64 MiB.
    Task,
    /// A URDF or SRDF file: at most 64 MiB.
    Model,
    /// A mesh (STL, OBJ, DAE): at most 256 MiB.
    Mesh,
    /// A compiled artifact (JSON, models embedded): at most 512 MiB.
    Artifact,
}

impl InputKind {
    /// The largest accepted size (bytes).
    pub const fn max_bytes(self) -> u64 {
        const MIB: u64 = 1 << 20;
        match self {
            InputKind::Task | InputKind::Model => 64 * MIB,
            InputKind::Mesh => 256 * MIB,
            InputKind::Artifact => 512 * MIB,
        }
    }

    /// What the file is, in a sentence ("a task file").
    pub const fn describe(self) -> &'static str {
        match self {
            InputKind::Task => "a task file",
            InputKind::Model => "a URDF or SRDF file",
            InputKind::Mesh => "a mesh file",
            InputKind::Artifact => "an artifact",
        }
    }
}

/// Why an input file cannot be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file cannot be opened or read (missing, no permission, ...).
    #[error("cannot read `{}`: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The path names something other than a regular file.
    #[error("`{}` is {what}, not a regular file", .path.display())]
    NotRegular {
        /// The path.
        path: PathBuf,
        /// What it is ("a directory", "a FIFO", "a device", "a socket").
        what: &'static str,
    },
    /// The file is larger than its kind's bound.
    #[error("`{}` has {size} bytes, more than the {mib} MiB accepted for {described}", .path.display(), mib = .limit >> 20, described = .kind.describe())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size (bytes; at least `limit + 1` when it grew while read).
        size: u64,
        /// The bound (bytes).
        limit: u64,
        /// What the file was read as.
        kind: InputKind,
    },
    /// The file is not UTF-8 text.
    #[error("`{}` is not UTF-8 text: invalid byte 0x{byte:02x} at line {line}, column {column}", .path.display())]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// The first invalid byte.
        byte: u8,
        /// Its 1-based line.
        line: usize,
        /// Its 1-based column (characters).
        column: usize,
    },
}

impl ReadError {
    /// Whether the file does not exist.
    pub fn is_not_found(&self) -> bool {
        matches!(self, ReadError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound)
    }

    /// How to fix it, in one sentence.
    pub fn hint(&self) -> &'static str {
        match self {
            ReadError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
                "check the path (relative paths are relative to the file that names them)"
            }
            ReadError::Io { .. } => "check the file's permissions",
            ReadError::NotRegular { .. } => {
                "inputs are read from regular files only (not FIFOs, devices or directories)"
            }
            ReadError::TooLarge { .. } => {
                "the size bounds are in the README (task and model files 64 MiB, meshes 256 MiB, artifacts 512 MiB)"
            }
            ReadError::NotUtf8 { .. } => "save the file as UTF-8",
        }
    }
}

/// What a non-regular file is, for messages.
fn what_it_is(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_block_device() || t.is_char_device() {
            return "a device";
        }
    }
    "not a regular file"
}

/// Opens `path` for reading after checking that it is a regular file within `kind`'s
/// bound; returns the file and its size (bytes). Symbolic links are followed (an input may
/// be a link to a file).
pub fn open_regular(path: &Path, kind: InputKind) -> Result<(File, u64), ReadError> {
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    // The type is checked before opening: opening a FIFO blocks until a writer comes.
    let meta = std::fs::metadata(path).map_err(io)?;
    check(path, &meta, kind)?;
    let file = File::open(path).map_err(io)?;
    // Checked again on the opened file: the path may have been replaced in between.
    let meta = file.metadata().map_err(io)?;
    check(path, &meta, kind)?;
    Ok((file, meta.len()))
}

fn check(path: &Path, meta: &std::fs::Metadata, kind: InputKind) -> Result<(), ReadError> {
    if !meta.is_file() {
        return Err(ReadError::NotRegular {
            path: path.to_path_buf(),
            what: what_it_is(meta),
        });
    }
    let limit = kind.max_bytes();
    if meta.len() > limit {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            size: meta.len(),
            limit,
            kind,
        });
    }
    Ok(())
}

/// Reads the UTF-8 text of a regular file within `kind`'s bound; a leading byte-order mark
/// is dropped.
pub fn read_text(path: &Path, kind: InputKind) -> Result<String, ReadError> {
    text_from_bytes(path, read_bytes(path, kind)?)
}

/// Reads the bytes of a regular file within `kind`'s bound.
pub fn read_bytes(path: &Path, kind: InputKind) -> Result<Vec<u8>, ReadError> {
    let (file, size) = open_regular(path, kind)?;
    let limit = kind.max_bytes();
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0).saturating_add(1));
    let _ = file
        .take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|source| ReadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            size: bytes.len() as u64,
            limit,
            kind,
        });
    }
    Ok(bytes)
}

/// The UTF-8 text of `bytes` (a leading byte-order mark dropped), or where it is not UTF-8.
pub(crate) fn text_from_bytes(path: &Path, mut bytes: Vec<u8>) -> Result<String, ReadError> {
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        let _ = bytes.drain(..3);
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.into_bytes();
        // The prefix before `at` is valid UTF-8.
        let prefix = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
        let line_start = prefix.rfind('\n').map_or(0, |i| i + 1);
        ReadError::NotUtf8 {
            path: path.to_path_buf(),
            byte: bytes[at],
            line: prefix.matches('\n').count() + 1,
            column: prefix[line_start..].chars().count() + 1,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_utf8_is_placed_and_a_bom_dropped() {
        let p = Path::new("x.yaml");
        let e = text_from_bytes(p, b"a: 1\nb: \xff\n".to_vec()).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::NotUtf8 {
                    byte: 0xff,
                    line: 2,
                    column: 4,
                    ..
                }
            ),
            "{e:?}"
        );
        assert_eq!(
            text_from_bytes(p, b"\xEF\xBB\xBFa: 1\n".to_vec()).unwrap(),
            "a: 1\n"
        );
    }

    #[cfg(unix)]
    #[test]
    fn special_files_are_refused_without_blocking() {
        let e = read_text(Path::new("/dev/zero"), InputKind::Model).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::NotRegular {
                    what: "a device",
                    ..
                }
            ),
            "{e}"
        );
        let e = read_text(Path::new("/"), InputKind::Task).unwrap_err();
        assert!(matches!(
            e,
            ReadError::NotRegular {
                what: "a directory",
                ..
            }
        ));
        let dir = std::env::temp_dir().join(format!("agimus-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("pipe");
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.map(|s| s.success()).unwrap_or(false) {
            let e = read_text(&fifo, InputKind::Model).unwrap_err();
            assert!(
                matches!(e, ReadError::NotRegular { what: "a FIFO", .. }),
                "{e}"
            );
        } else {
            assert!(
                std::env::var_os("CI").is_none(),
                "mkfifo is needed under CI"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn files_over_the_bound_are_refused() {
        let dir = std::env::temp_dir().join(format!("agimus-big-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let big = dir.join("big.urdf");
        let f = File::create(&big).unwrap();
        f.set_len(InputKind::Model.max_bytes() + 1).unwrap();
        let e = read_text(&big, InputKind::Model).unwrap_err();
        assert!(matches!(e, ReadError::TooLarge { .. }), "{e}");
        assert!(e.to_string().contains("64 MiB") || e.hint().contains("64 MiB"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
