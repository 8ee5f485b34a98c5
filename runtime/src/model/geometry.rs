//! [`Geometry`]: the description (not the loaded shape) of a collision or visual geometry.
//!
//! Conventions: lengths in metres; a geometry is attached to a link frame with placement
//! `X_LG` (geometry in link). Cylinders and capsules are centred on their frame with their
//! axis along z, as in URDF; boxes are centred. Mesh paths are resolved file paths (see
//! [`super::MeshPolicy`] for unresolved ones).

use std::path::PathBuf;

use super::{FrameId, MeshCollision};
use crate::math::Se3;

/// The shape of a geometry, in its own frame G.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum GeometryShape {
    /// A box centred at the origin.
    Box {
        /// Half side lengths along x, y, z (m).
        half_extents: [f64; 3],
    },
    /// A cylinder centred at the origin, axis z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half of the length along z (m).
        half_length: f64,
    },
    /// A sphere centred at the origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A capsule centred at the origin, axis z: the segment `z ∈ [-half_length, half_length]`
    /// inflated by `radius`.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half of the length of the segment (m).
        half_length: f64,
    },
    /// A triangle mesh file (not loaded here).
    Mesh {
        /// The file (resolved from `package://`, `file://` or a relative path; under
        /// [`super::MeshPolicy::Describe`] an unresolvable URI is kept as written).
        path: PathBuf,
        /// Scale factors along x, y, z applied to the mesh vertices.
        scale: [f64; 3],
    },
    /// A triangle mesh whose file content came with the model (an artifact's embedded
    /// collision mesh; not parsed here).
    EmbeddedMesh {
        /// The file name as the URDF writes it (its extension picks the reader).
        uri: String,
        /// The file's bytes.
        data: std::sync::Arc<[u8]>,
        /// Scale factors along x, y, z applied to the mesh vertices.
        scale: [f64; 3],
    },
}

/// A geometry attached to a link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// Name `<body>/<link>/<index>` (or `<body>/<urdf name>` when the URDF names it).
    pub name: String,
    /// The link frame it is attached to.
    pub frame: FrameId,
    /// Placement of the geometry in the link frame, `X_LG`.
    pub placement: Se3,
    /// The shape.
    pub shape: GeometryShape,
    /// How a mesh shape becomes a collision shape (its body's choice for its link;
    /// ignored by the other shapes and by visual geometries).
    pub mesh_collision: MeshCollision,
}
