//! [`CollisionShape`]: a parry shape with the offset from the URDF geometry frame to parry's
//! own shape frame, and a bound on its extent.
//!
//! Conventions: the geometry frame `G` is the URDF `<collision><origin>` frame. URDF
//! cylinders and capsules have their axis along z of `G`; parry's cylinder has its axis along
//! y, so a cylinder carries `X_GS` = rotation of +90° about x (parry y -> URDF z). Lengths in
//! metres.

use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::{SharedShape, TriMeshFlags};

use super::mesh::TriangleMesh;

/// How a mesh is turned into a collision shape.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum MeshCollisionMode {
    /// The convex hull of the vertices (default): fast, allocation-free queries, and a
    /// conservative (never smaller) shape.
    #[default]
    ConvexHull,
    /// The triangles themselves with a BVH: exact surface, slower queries. A triangle mesh
    /// is a surface: a body entirely inside a closed mesh is not detected.
    TriMesh,
}

/// Why a mesh could not be turned into a shape (the caller adds file and link names).
#[derive(Debug)]
pub(crate) enum MeshShapeFailure {
    /// The hull is flat or has fewer than 4 distinct points.
    DegenerateHull,
    /// parry refused the triangle mesh.
    TriMesh(parry3d_f64::shape::TriMeshBuilderError),
}

/// A collision shape: the parry shape, its placement in the geometry frame, and its extent.
#[derive(Clone)]
pub struct CollisionShape {
    /// The parry shape, in its own frame `S`.
    pub shape: SharedShape,
    /// Placement of the shape frame in the geometry frame, `X_GS`.
    pub X_GS: Pose,
    /// Largest distance from the geometry-frame origin to a point of the shape (m).
    pub radius_m: f64,
}

impl std::fmt::Debug for CollisionShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionShape")
            .field("shape_type", &self.shape.shape_type())
            .field("X_GS", &self.X_GS)
            .field("radius_m", &self.radius_m)
            .finish()
    }
}

impl CollisionShape {
    /// A box centred on the geometry frame, with half sizes along x, y, z (m).
    pub fn cuboid(half_extents: [f64; 3]) -> Self {
        let [x, y, z] = half_extents;
        CollisionShape {
            shape: SharedShape::cuboid(x, y, z),
            X_GS: Pose::IDENTITY,
            radius_m: (x * x + y * y + z * z).sqrt(),
        }
    }

    /// A sphere centred on the geometry frame (m).
    pub fn sphere(radius: f64) -> Self {
        CollisionShape {
            shape: SharedShape::ball(radius),
            X_GS: Pose::IDENTITY,
            radius_m: radius,
        }
    }

    /// A cylinder centred on the geometry frame, axis along z (m).
    pub fn cylinder(radius: f64, half_length: f64) -> Self {
        CollisionShape {
            shape: SharedShape::cylinder(half_length, radius),
            X_GS: Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2)),
            radius_m: (radius * radius + half_length * half_length).sqrt(),
        }
    }

    /// A capsule centred on the geometry frame, segment along z from `-half_length` to
    /// `+half_length`, swept by a sphere of `radius` (m).
    pub fn capsule(radius: f64, half_length: f64) -> Self {
        CollisionShape {
            shape: SharedShape::capsule_z(half_length, radius),
            X_GS: Pose::IDENTITY,
            radius_m: half_length + radius,
        }
    }

    /// A shape from a mesh already scaled into the geometry frame.
    pub(crate) fn from_mesh(
        mesh: &TriangleMesh,
        mode: MeshCollisionMode,
    ) -> Result<Self, MeshShapeFailure> {
        let points: Vec<Vector> = mesh
            .vertices
            .iter()
            .map(|v| Vector::new(v[0], v[1], v[2]))
            .collect();
        let shape = match mode {
            MeshCollisionMode::ConvexHull => {
                SharedShape::convex_hull(&points).ok_or(MeshShapeFailure::DegenerateHull)?
            }
            MeshCollisionMode::TriMesh => SharedShape::trimesh_with_flags(
                points,
                mesh.triangles.clone(),
                TriMeshFlags::MERGE_DUPLICATE_VERTICES
                    | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES
                    | TriMeshFlags::DELETE_DUPLICATE_TRIANGLES,
            )
            .map_err(MeshShapeFailure::TriMesh)?,
        };
        Ok(CollisionShape {
            shape,
            X_GS: Pose::IDENTITY,
            radius_m: mesh.max_vertex_norm(),
        })
    }
}
