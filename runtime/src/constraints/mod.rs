//! Numerical constraints: differentiable functions of the configuration with analytic
//! Jacobians, their right-hand sides, and sets of them in priority levels.
//!
//! Conventions (see [`DifferentiableFunction`]): the error of a constraint is
//! `f(q) ⊖ rhs`, its Jacobian is taken in the tangent space at q
//! (`d/dv (f(q ⊕ v) ⊖ rhs)` at `v = 0`, `⊕` = the model's `integrate`); poses are `X_AB`
//! (frame B in A), twists and error rows (linear, angular) = (x, y, z, rx, ry, rz); lengths
//! in m, angles in rad, stored quaternions (x, y, z, w). The kinds:
//! - [`RelativeTransformation`]: grasp, pregrasp, grasp complement (masked `log6(X_GH)`);
//! - [`Placement`] / [`PlacementComplement`]: an object face on a support (placement,
//!   preplacement) and the leaf coordinates it leaves free (x, y, yaw);
//! - [`LockedJoint`]: a joint at a configuration;
//! - [`ComBetweenFeet`] and [`WorldPoses`]: static balance (centre of mass over the middle
//!   of the feet, feet at their poses).
//!
//! [`from_definition`] builds them from the artifact's constraint definitions.

mod attached_frame;
mod com_between_feet;
mod constraint;
mod constraint_set;
mod contact_pair;
mod contact_polygon;
mod error;
mod from_definition;
mod function;
mod kinematics;
mod locked_joint;
mod placement;
mod placement_complement;
mod relative_transformation;
mod world_pose;

pub(crate) use attached_frame::zero_column;
pub use attached_frame::AttachedFrame;
pub use com_between_feet::ComBetweenFeet;
pub use constraint::Constraint;
pub use constraint_set::{ConstraintSet, PriorityLevel, DEFAULT_ERROR_THRESHOLD};
pub use contact_pair::{ContactPairs, SelectedPair};
pub use contact_polygon::ContactPolygon;
pub use error::ConstraintError;
pub use from_definition::{from_definition, set_from_definitions};
pub(crate) use function::zero_columns;
pub use function::{DifferentiableFunction, ExplicitForm, Requirements, Workspace};
pub use kinematics::{update_kinematics, update_subtree_masses};
pub use locked_joint::LockedJoint;
pub use placement::Placement;
pub use placement_complement::PlacementComplement;
pub use relative_transformation::RelativeTransformation;
pub use world_pose::WorldPoses;
