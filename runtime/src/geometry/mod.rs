//! Collision geometry: meshes, shapes, the geometry of a model, collision pairs and
//! configuration collision checking; and [`ConvexPolygon`], the planar contact polygon the
//! placement constraints and the execution layer share.
//!
//! Conventions: SI units (m); a placement `X_AB` maps coordinates in frame B to coordinates
//! in frame A; `W` is the world frame, `J` a joint frame, `L` a link frame, `G` a geometry
//! (URDF `<collision><origin>`) frame and `S` parry's own shape frame. Quaternions are stored
//! (x, y, z, w). parry works on glam types ([`ShapePose`]); the model's placements are
//! converted once per joint when world placements are updated.
//!
//! Use: [`GeometryModel::build`] once per model, [`CollisionPairs::base`] once, then
//! [`CollisionPairs::with_exclusions`] per graph state; per configuration, update a
//! [`GeometryData`] and call [`first_collision`] or [`compute_distances`].

#![allow(non_snake_case)]

mod collision_check;
mod collision_pairs;
mod collision_shape;
mod convex_polygon;
mod error;
mod geometry_data;
mod geometry_id;
mod geometry_model;
mod geometry_object;
mod mesh;
mod mesh_dae;
mod mesh_obj;
mod mesh_stl;
mod pose_conversion;
mod surface_gap;

pub use collision_check::{
    all_collisions, compute_distances, first_collision, pair_aabb_distance, pair_collides,
    pair_distance_lower_bound, pair_signed_distance, Collision, PairDistance,
};
pub use collision_pairs::{
    CollisionPair, CollisionPairs, ContactAllowance, GeometrySelector, PairExclusions,
};
pub use collision_shape::{CollisionShape, AUTO_CONCAVE_FRACTION};
pub use convex_polygon::{newell_normal, ConvexPolygon, DegeneratePolygon};
pub use error::{DaeProblem, GeometryError, MeshError};
pub use geometry_data::GeometryData;
pub use geometry_id::GeometryId;
pub use geometry_model::GeometryModel;
pub use geometry_object::GeometryObject;
pub use mesh::{load_mesh, load_mesh_bytes, TriangleMesh};
pub use pose_conversion::{shape_pose_from_se3, ShapePose};
