//! Lie groups SO(3) and SE(3) and the configuration spaces of joints.
//!
//! Conventions: SI units; quaternions stored (x, y, z, w); a placement `X_AB` maps
//! coordinates in frame B to coordinates in frame A; spatial velocities are ordered
//! (linear, angular).

mod pose;

pub use pose::Pose;
