//! Collision geometry: meshes, shapes, the geometry of a model, collision pairs and
//! configuration collision checking.
//!
//! Conventions: SI units (m); a placement `X_AB` maps coordinates in frame B to coordinates
//! in frame A; `W` is the world frame, `L` a link (joint) frame, `G` a geometry (URDF
//! `<collision><origin>`) frame and `S` parry's own shape frame. Quaternions are stored
//! (x, y, z, w). parry works on glam types ([`parry3d_f64::math::Pose`]); conversion from the
//! model's placements happens once per geometry when world placements are updated.

#![allow(non_snake_case)]

mod collision_shape;
mod error;
mod mesh;
mod mesh_dae;
mod mesh_obj;
mod mesh_stl;

pub use collision_shape::{CollisionShape, MeshCollisionMode};
pub use error::{DaeProblem, GeometryError, MeshError};
pub use mesh::{load_mesh, TriangleMesh};
