//! Writing on the standard streams without panicking: `println!` panics when stdout is
//! closed or full (`agimus check ... > /dev/full`). [`outln!`] writes a line of a command's
//! result and turns a failed write into a [`Failure::Error`] (exit status 2); [`errln!`]
//! writes a message on stderr and ignores a failure (there is nowhere left to say it).

use std::io::Write;

use crate::Failure;

/// Writes one line on stdout; `?` on the result.
pub fn line(args: std::fmt::Arguments<'_>) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush())
        .map_err(|e| Failure::error("cannot write to standard output", e))
}

/// Writes text on stderr, ignoring a failure.
pub fn err(args: std::fmt::Arguments<'_>) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_fmt(args);
}

/// `println!` that returns a [`Failure`] instead of panicking (use it with `?` semantics:
/// it returns from the enclosing function on failure).
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::output::line(format_args!($($arg)*))?
    };
}

/// `eprintln!` that never panics.
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::output::err(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprint!` that never panics.
macro_rules! errprint {
    ($($arg:tt)*) => {
        $crate::output::err(format_args!($($arg)*))
    };
}

pub(crate) use {errln, errprint, outln};
