//! The tasks of a stack: each gives an error `e(q, t)`, its Jacobian and a feed-forward from
//! its reference (see [`Task`]).
//!
//! Conventions: frames and velocities as [`crate::model`] (Jacobians `dim × nv` in the tangent
//! space, rows (linear, angular) for poses), SI units; `ė* = −λ e + feed-forward`.

mod center_of_mass;
mod posture;
mod relative_pose;
mod support_polygon;
mod task;
mod translation_along_axis;

pub use center_of_mass::CenterOfMassTask;
pub use posture::PostureTask;
pub use relative_pose::RelativePoseTask;
pub use support_polygon::SupportPolygon;
pub use task::{ErrorUnit, Task, TaskOutput};
pub use translation_along_axis::TranslationAlongAxisTask;
