//! [`WallPacer`]: holds a loop to a schedule on the wall clock — the live view's simulated
//! time, a robot node's control period.
//!
//! Contract: each [`WallPacer::wait`] advances the schedule by a step and sleeps until it is
//! due. A caller more than `max_lag` behind the schedule (it was planning, or not scheduled)
//! restarts the schedule from now instead of running the missed time in a burst.

use std::time::{Duration, Instant};

/// A schedule on the wall clock.
#[derive(Clone, Debug)]
pub struct WallPacer {
    /// When the last step was due (none before the first).
    due: Option<Instant>,
    max_lag: Duration,
}

impl WallPacer {
    /// A schedule that starts at the first [`WallPacer::wait`].
    pub fn new(max_lag: Duration) -> WallPacer {
        WallPacer { due: None, max_lag }
    }

    /// A schedule started now.
    pub fn started(max_lag: Duration) -> WallPacer {
        WallPacer {
            due: Some(Instant::now()),
            max_lag,
        }
    }

    /// Restarts the schedule from now.
    pub fn restart(&mut self) {
        self.due = Some(Instant::now());
    }

    /// Advances the schedule by `step` and sleeps until it is due (the first call of a
    /// schedule that has not started starts it, without sleeping).
    pub fn wait(&mut self, step: Duration) {
        let now = Instant::now();
        let Some(last) = self.due else {
            self.due = Some(now);
            return;
        };
        let due = last + step;
        if due + self.max_lag < now {
            self.due = Some(now);
            return;
        }
        if due > now {
            std::thread::sleep(due - now);
        }
        self.due = Some(due);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_late_caller_restarts_the_schedule_instead_of_bursting() {
        let mut pacer = WallPacer::started(Duration::ZERO);
        std::thread::sleep(Duration::from_millis(20));
        // 20 ms late for a 1 ms step: restarted at now, so the next step sleeps its 5 ms.
        pacer.wait(Duration::from_millis(1));
        let before = Instant::now();
        pacer.wait(Duration::from_millis(5));
        assert!(before.elapsed() >= Duration::from_millis(4));
    }

    #[test]
    fn steps_within_the_lag_are_kept_on_schedule() {
        let mut pacer = WallPacer::started(Duration::from_secs(1));
        let start = Instant::now();
        for _ in 0..5 {
            pacer.wait(Duration::from_millis(2));
        }
        assert!(start.elapsed() >= Duration::from_millis(9));
    }
}
