//! Collision validation of configurations and paths on a real model: the pair set of a
//! graph state checked at one configuration ([`ConfigurationValidator`]), and certified
//! continuous validation of a path ([`ContinuousValidator`], HPP's progressive method)
//! driven by upper bounds on how fast each pair's distance can change ([`MotionBounds`]).
//!
//! Contract: distances in metres, joint speeds in the model's tangent space (rad or m per
//! unit of path parameter); a path is valid when every pair keeps a positive distance
//! (minus its margin) over the whole parameter interval, and a certified "valid" is a
//! guarantee, not a sampling result. A check allocates nothing once its validator is built
//! (tested with a counting allocator).

mod bounds;
mod configuration;
mod continuous;
mod error;

pub use bounds::{joint_speeds, JointSpeed, MotionBounds};
pub use configuration::ConfigurationValidator;
pub use continuous::{
    ConfigurationPath, ContinuousOptions, ContinuousValidator, PathFailure, PathFailureKind,
    PathValidation, PolylinePath, StraightPath,
};
pub use error::ValidationError;
