//! Newton-Raphson projection onto constraint sets, and progressive projection of paths.
//!
//! Conventions: configurations `q` have the model's `nq` coordinates, steps and velocities
//! `v` its `nv` tangent coordinates; `q ⊕ v` is the model's `integrate` (joint by joint on
//! [`crate::math::JointSpace`]). Errors are `f(q) ⊖ rhs` in the units of each constraint
//! (m, rad); distances between configurations are Euclidean norms of `q1 ⊖ q0`.

mod error;
mod explicit;
mod hierarchical_least_squares;
mod joint_bounds;
mod path_projector;
mod projector;
mod report;
mod settings;

pub use error::SolverError;
pub use hierarchical_least_squares::{HierarchicalLeastSquares, RankSettings};
pub use path_projector::{PathEnd, PathProjector, PathProjectorSettings, ProjectedPath};
pub use projector::Projector;
pub use report::{FailureReason, ProjectionReport};
pub use settings::ProjectorSettings;
