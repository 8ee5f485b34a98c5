//! Newton-Raphson projection onto constraint sets, and progressive projection of paths.
//!
//! Conventions: configurations `q` have the model's `nq` coordinates, steps and velocities
//! `v` its `nv` tangent coordinates; `q ⊕ v` is the model's `integrate`. Errors are
//! `f(q) ⊖ rhs` in the units of each constraint (m, rad).

mod hierarchical_least_squares;

pub use hierarchical_least_squares::{HierarchicalLeastSquares, RankSettings};
