//! Files in and out, within bounds: every input file (task, URDF, SRDF, mesh, artifact) is
//! read through [`read_text`] / [`open_regular`], every output file is written through
//! [`write_atomic`] / [`AtomicFile`], and a run directory is claimed with [`DirLock`].
//!
//! Contract:
//! - an input must be a regular file (a FIFO, a device, a socket or a directory is refused
//!   before it is opened, so `/dev/zero` or a FIFO never blocks or fills the memory) of at
//!   most its [`InputKind`]'s size bound;
//! - text inputs must be UTF-8 (a leading byte-order mark is dropped); the error names the
//!   line and column of the first invalid byte;
//! - an output is written to a hidden temporary file in the destination directory, synced
//!   and renamed over the destination: a reader sees the old file or the new one, never a
//!   half-written one; a symbolic link at the destination is replaced, never followed;
//! - a [`DirLock`] (`.agimus.lock`, created exclusively) refuses a second writer of one
//!   directory; it is removed when dropped.
//!
//! [`xml_escape`] is the one escape of text written into XML, SVG and HTML outputs.
//!
//! Bounds are in bytes and are the same on every machine (documented in the README).

mod lock;
mod read;
mod write;

pub use lock::{DirLock, LockError, LOCK_FILE};
pub(crate) use read::text_from_bytes;
pub use read::{open_regular, read_bytes, read_text, InputKind, ReadError};
pub use write::{write_atomic, xml_escape, AtomicFile};
