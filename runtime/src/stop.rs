//! [`StopFlag`]: a request to stop a long computation early, shared between whoever asks
//! (a signal handler, a test) and the loops that honour it (the planner checks it once per
//! search and shortcut iteration, the execution once per control tick and per stage).
//!
//! Raising the flag is one atomic store, safe from a signal handler. A flag raised without
//! a reason was raised by a signal; [`StopFlag::raise_because`] says another (a client
//! canceled its goal), which the run's report then gives.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

/// Why a flag raised without a reason was raised.
pub const BY_SIGNAL: &str = "stopped by signal";

/// A shared stop request; clones share the flag. The default flag is never raised unless
/// [`StopFlag::raise`] is called on it or a clone.
#[derive(Clone, Debug, Default)]
pub struct StopFlag(Arc<AtomicBool>, Arc<OnceLock<String>>);

impl StopFlag {
    /// A new, lowered flag.
    pub fn new() -> StopFlag {
        StopFlag::default()
    }

    /// Asks every holder to stop.
    pub fn raise(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Asks every holder to stop, saying why (the first reason given is kept).
    pub fn raise_because(&self, reason: &str) {
        let _ = self.1.set(reason.to_string());
        self.raise();
    }

    /// Why the stop was asked: the reason given, else [`BY_SIGNAL`].
    pub fn reason(&self) -> &str {
        self.1.get().map_or(BY_SIGNAL, String::as_str)
    }

    /// Whether a stop was asked.
    pub fn is_raised(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// A flag over an atomic shared with someone else (a signal handler keeps its atomic
    /// in a static and raises it by a plain store).
    pub fn from_shared(flag: Arc<AtomicBool>) -> StopFlag {
        StopFlag(flag, Arc::default())
    }
}

/// Flags are equal when they are the same flag.
impl PartialEq for StopFlag {
    fn eq(&self, other: &StopFlag) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clones_share_the_flag() {
        let a = StopFlag::new();
        let b = a.clone();
        assert!(!b.is_raised());
        a.raise();
        assert!(b.is_raised());
        assert_eq!(a, b);
        assert_ne!(a, StopFlag::new());
        assert_eq!(b.reason(), BY_SIGNAL);
    }

    #[test]
    fn a_reason_is_shared_and_the_first_one_kept() {
        let a = StopFlag::new();
        let b = a.clone();
        b.raise_because("canceled by its client");
        a.raise_because("another");
        assert!(a.is_raised());
        assert_eq!(a.reason(), "canceled by its client");
    }
}
