//! Robot models: an immutable [`Model`] built from URDF/SRDF and a scratch [`Data`].
//!
//! Conventions: frames and joints of the composed system are named `<owner>/<name>`, where
//! the owner is the robot, object or environment body name of the task. Placements `X_AB`
//! map B coordinates to A coordinates; W is the world, J a joint frame, F a frame.
//! Spatial velocities and Jacobian rows are ordered (linear, angular). Algorithms are free
//! functions over `(&Model, &mut Data)`, one per file; none allocates once the `Data` exists.
//! Vectors `q` (length nq) and `v` (length nv) are passed as `&[f64]` (use `as_slice()` on
//! nalgebra vectors); matrices as any nalgebra matrix or view of the documented size.

mod build;
mod center_of_mass;
pub mod configuration;
mod data;
mod error;
mod forward_kinematics;
mod frame;
mod frame_placement;
mod geometry;
mod ids;
mod inertia;
mod jacobian;
mod joint;
mod limits;
mod mesh_model;
mod mesh_store;
#[allow(clippy::module_inception)]
mod model;
mod named_configuration;
mod package;
mod reference_frame;
pub mod srdf;
mod system;
pub mod urdf;
mod xacro;

pub use build::{BuildOptions, MeshPolicy};
pub(crate) use center_of_mass::subtree_moment_columns;
pub use center_of_mass::{
    body_center_of_mass, body_center_of_mass_from_placements, center_of_mass,
    jacobian_body_center_of_mass, jacobian_center_of_mass,
};
pub use data::Data;
pub use error::ModelError;
pub use forward_kinematics::{forward_kinematics, forward_kinematics_of_joints};
pub use frame::{Frame, FrameKind};
pub use frame_placement::{frame_placement, update_frame_placements};
pub use geometry::{Geometry, GeometryShape};
pub use ids::{BodyId, FrameId, JointId};
pub use inertia::Inertia;
pub use jacobian::{compute_frame_jacobian, frame_jacobian};
pub use joint::{Joint, JointKind, Mimic};
pub use limits::{saturate, within_limits};
pub use mesh_model::{BodyCollision, Decomposition, MeshCollision, MeshModel};
pub use mesh_store::{MeshSource, MeshStore};
pub use model::{Body, JointGroup, Model, ModelWarning};
pub use named_configuration::{configuration_from_named, NamedConfigurationError};
pub use package::PackageResolver;
pub use reference_frame::ReferenceFrame;
pub use srdf::{
    parse_srdf, DisabledCollision, GroupState, JointValue, Srdf, SrdfChain, SrdfContact,
    SrdfGripper, SrdfGroup, SrdfHandle, SrdfPosition,
};
pub use system::{BodyDescription, ExtraFrame, RootJoint, SystemDescription, UrdfSource};
pub use xacro::is_xacro;
