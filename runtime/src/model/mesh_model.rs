//! How the meshes of a body become collision shapes: [`MeshModel`] per link, chosen in the
//! task file and carried by the artifact's [`super::BodyDescription`].
//!
//! Contract: only mesh geometries are affected (boxes, spheres, cylinders and capsules are
//! exact). [`MeshModel::Auto`] is resolved when the geometry is loaded (see
//! `crate::geometry::CollisionShape::from_mesh`): a closed mesh enclosing less than half its
//! convex hull's volume becomes [`MeshModel::Mesh`], anything else its hull.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// How a mesh becomes a collision shape.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum MeshModel {
    /// The hull, unless the mesh is closed and strongly concave (it encloses less than half
    /// its hull's volume): then the exact mesh. Open meshes keep the hull (conservative).
    #[default]
    Auto,
    /// The convex hull of the vertices: fastest, never smaller than the mesh, fills
    /// openings.
    ConvexHull,
    /// Convex parts from an approximate convex decomposition (VHACD) of the mesh: close
    /// to the mesh's volume, solid, slower to build (at load) and query than the hull.
    ConvexDecomposition,
    /// The triangles themselves (BVH): the exact surface. A closed mesh is solid (a body
    /// entirely inside it collides); an open one is a surface only.
    Mesh,
}

impl MeshModel {
    /// The name used in task files and artifacts.
    pub fn as_str(self) -> &'static str {
        match self {
            MeshModel::Auto => "auto",
            MeshModel::ConvexHull => "convex_hull",
            MeshModel::ConvexDecomposition => "convex_decomposition",
            MeshModel::Mesh => "mesh",
        }
    }
}

/// Parameters of the convex decomposition (parry's VHACD).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Decomposition {
    /// Voxel grid resolution along the longest axis of the mesh (8 to 512).
    pub resolution: u32,
    /// Largest concavity of a part, as a fraction of the mesh's size (0 to 1; smaller =
    /// more parts, closer to the mesh).
    pub concavity: f64,
    /// Most convex parts (≥ 1).
    pub max_parts: u32,
}

impl Default for Decomposition {
    fn default() -> Self {
        Decomposition {
            resolution: 64,
            concavity: 0.01,
            max_parts: 32,
        }
    }
}

/// The collision models of one body's meshes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyCollision {
    /// The model of the body's meshes, unless `links` names their link.
    #[serde(default)]
    pub model: MeshModel,
    /// Link name (local, no body prefix) -> model of that link's meshes.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub links: BTreeMap<String, MeshModel>,
    /// Parameters of [`MeshModel::ConvexDecomposition`] wherever it applies in this body.
    #[serde(default, skip_serializing_if = "is_default_decomposition")]
    pub decomposition: Decomposition,
}

fn is_default_decomposition(d: &Decomposition) -> bool {
    *d == Decomposition::default()
}

impl BodyCollision {
    /// Whether this is the default (every mesh [`MeshModel::Auto`]).
    pub fn is_default(&self) -> bool {
        *self == BodyCollision::default()
    }

    /// The model of the meshes of `link` (local name).
    pub fn model_of(&self, link: &str) -> MeshModel {
        self.links.get(link).copied().unwrap_or(self.model)
    }
}

/// The collision model of one mesh geometry, resolved from its body's [`BodyCollision`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshCollision {
    /// The model.
    pub model: MeshModel,
    /// Decomposition parameters (used by [`MeshModel::ConvexDecomposition`]).
    pub decomposition: Decomposition,
}
