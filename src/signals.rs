//! SIGINT and SIGTERM during `plan` and `run`: the first one raises the command's
//! [`StopFlag`] (the planner stops at its next iteration, the run at its next control tick);
//! the command then finishes its outputs (report.json and report.html say "stopped by
//! signal at t = …", the MCAP gets its footer) and exits with 128 + the signal's number (130
//! for SIGINT, 143 for SIGTERM). The first signal restores the default action, so a second
//! one ends the process at once.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, OnceLock};

use agimus_runtime::stop::StopFlag;

/// The first signal received (0: none).
static RECEIVED: AtomicI32 = AtomicI32::new(0);
/// The flag the handler raises.
static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

#[cfg(unix)]
extern "C" fn on_signal(signal: libc::c_int) {
    // Only async-signal-safe operations: atomic stores and `signal`.
    let _ = RECEIVED.compare_exchange(0, signal, Ordering::SeqCst, Ordering::SeqCst);
    if let Some(flag) = FLAG.get() {
        flag.store(true, Ordering::SeqCst);
    }
    // SAFETY: restoring the default disposition is async-signal-safe.
    unsafe {
        let _ = libc::signal(signal, libc::SIG_DFL);
    }
}

/// Installs the handlers of SIGINT and SIGTERM and returns the flag they raise.
pub fn install() -> StopFlag {
    let shared = FLAG
        .get_or_init(|| Arc::new(AtomicBool::new(false)))
        .clone();
    #[cfg(unix)]
    // SAFETY: `on_signal` only does async-signal-safe work; the handler is a valid
    // `extern "C" fn(c_int)`.
    unsafe {
        let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        let _ = libc::signal(libc::SIGINT, handler);
        let _ = libc::signal(libc::SIGTERM, handler);
    }
    StopFlag::from_shared(shared)
}

/// The signal received, if any (its number).
pub fn received() -> Option<i32> {
    match RECEIVED.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}
