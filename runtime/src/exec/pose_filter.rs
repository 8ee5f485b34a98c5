//! [`PoseFilter`]: the filter of a pose measured again and again (camera frames, marker
//! measurements) — the running mean of its samples while it is young, then an exponential
//! filter.
//!
//! The mean moves the translation by `(x − x̄) / n` and the rotation along the geodesic by
//! `1/n` of `log(R̄ᵀ R)`, so `n` samples of a static pose average to within `σ / √n`; once
//! `n` reaches `1 / MIN_GAIN` the gain stays at `MIN_GAIN`, which follows a slow drift (a
//! camera bias seen from a turning gripper). Conventions: poses `X_WF`, rotations in rad.

use crate::math::{exp3, log3, Se3};

/// A filtered pose (see the module documentation); it can start from a prior worth `n`
/// samples.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PoseFilter {
    /// Samples taken (the prior's weight included).
    pub(crate) n: usize,
    /// The filtered pose, once there is one.
    pub(crate) x: Option<Se3>,
}

/// Gain of the filter once past its first `1 / MIN_GAIN` samples.
const MIN_GAIN: f64 = 0.02;

impl PoseFilter {
    /// A filter starting at `x`, worth `n` samples.
    pub(crate) fn with_prior(x: Se3, n: usize) -> Self {
        PoseFilter { n, x: Some(x) }
    }

    /// Adds a sample; returns the filtered pose.
    pub(crate) fn add(&mut self, sample: &Se3) -> Se3 {
        self.n += 1;
        let gain = (1.0 / self.n as f64).max(MIN_GAIN);
        let x = match self.x {
            None => *sample,
            Some(x) => Se3::new(
                x.rotation * exp3(&(log3(&x.rotation.tr_mul(&sample.rotation)) * gain)),
                x.translation + (sample.translation - x.translation) * gain,
            ),
        };
        self.x = Some(x);
        x
    }
}
