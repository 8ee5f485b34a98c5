//! Timing of a geometric path: [`time_parameterize`] gives each configuration of a
//! [`Polyline`](crate::planner::Polyline) a time, the fastest the joint velocity and
//! acceleration limits allow (TOPP-RA: reachability analysis on a grid), at rest at both
//! ends.
//!
//! Contract: limits per tangent coordinate (rad/s or m/s, rad/s² or m/s²), times in
//! seconds from 0; the timed path passes through the polyline's configurations in order
//! and never exceeds a limit at a grid point.

mod toppra;

pub use toppra::{time_parameterize, TimedPath, TimingLimits};
