//! [`CollisionShape`]: a parry shape with the offset from the URDF geometry frame to parry's
//! own shape frame, and a bound on its extent.
//!
//! Conventions: the geometry frame `G` is the URDF `<collision><origin>` frame. URDF
//! cylinders and capsules have their axis along z of `G`; parry's cylinder has its axis along
//! y, so a cylinder carries `X_GS` = rotation of +90° about x (parry y -> URDF z). Lengths in
//! metres.

use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::{ConvexPolyhedron, Shape, SharedShape, TriMeshFlags};
use parry3d_f64::transformation::vhacd::VHACDParameters;

use super::mesh::TriangleMesh;
use crate::artifact::{sha256_bytes_hex, ConvexParts};
use crate::model::{Decomposition, MeshCollision, MeshModel};

/// A closed mesh enclosing less than this fraction of its convex hull's volume is
/// "strongly concave": [`MeshModel::Auto`] keeps it exact ([`MeshModel::Mesh`]).
pub const AUTO_CONCAVE_FRACTION: f64 = 0.5;

/// Why a mesh could not be turned into a shape (the caller adds file and link names).
#[derive(Debug)]
pub(crate) enum MeshShapeFailure {
    /// The hull is flat or has fewer than 4 distinct points.
    DegenerateHull,
    /// The convex decomposition produced no part.
    EmptyDecomposition,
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
    /// For a shape that is not convex (a triangle mesh, a decomposition), a convex shape
    /// in the same frame `S` that contains it (its hull): a cheap first test and a lower
    /// bound of its distances. `None` for convex shapes.
    pub bound: Option<SharedShape>,
}

impl std::fmt::Debug for CollisionShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionShape")
            .field("shape_type", &self.shape.shape_type())
            .field("X_GS", &self.X_GS)
            .field("radius_m", &self.radius_m)
            .field("bound", &self.bound.as_ref().map(|b| b.shape_type()))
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
            bound: None,
        }
    }

    /// A sphere centred on the geometry frame (m).
    pub fn sphere(radius: f64) -> Self {
        CollisionShape {
            shape: SharedShape::ball(radius),
            X_GS: Pose::IDENTITY,
            radius_m: radius,
            bound: None,
        }
    }

    /// A cylinder centred on the geometry frame, axis along z (m).
    pub fn cylinder(radius: f64, half_length: f64) -> Self {
        CollisionShape {
            shape: SharedShape::cylinder(half_length, radius),
            X_GS: Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2)),
            radius_m: (radius * radius + half_length * half_length).sqrt(),
            bound: None,
        }
    }

    /// A capsule centred on the geometry frame, segment along z from `-half_length` to
    /// `+half_length`, swept by a sphere of `radius` (m).
    pub fn capsule(radius: f64, half_length: f64) -> Self {
        CollisionShape {
            shape: SharedShape::capsule_z(half_length, radius),
            X_GS: Pose::IDENTITY,
            radius_m: half_length + radius,
            bound: None,
        }
    }

    /// A shape from a mesh already scaled into the geometry frame, and the model it was
    /// given ([`MeshModel::Auto`] resolved).
    ///
    /// # Method
    /// The hull is computed first (every model needs it or its volume). `Mesh` keeps the
    /// triangles (merged vertices, degenerate and duplicate triangles dropped); a closed
    /// mesh is oriented outward (flipped if its signed volume is negative) and gets parry's
    /// pseudo-normals, which make its inside testable. `ConvexDecomposition` runs VHACD with
    /// the given parameters and keeps the parts as one compound.
    pub(crate) fn from_mesh(
        mesh: &TriangleMesh,
        collision: &MeshCollision,
        parts: &ConvexParts,
    ) -> Result<(Self, MeshModel, Option<String>), MeshShapeFailure> {
        let points: Vec<Vector> = mesh
            .vertices
            .iter()
            .map(|v| Vector::new(v[0], v[1], v[2]))
            .collect();
        let hull =
            ConvexPolyhedron::from_convex_hull(&points).ok_or(MeshShapeFailure::DegenerateHull)?;
        let closed = mesh.is_closed();
        let volume = mesh.signed_volume();
        let model = match collision.model {
            MeshModel::Auto => {
                let hull_volume = hull.mass_properties(1.0).mass();
                if closed && volume.abs() < AUTO_CONCAVE_FRACTION * hull_volume {
                    MeshModel::Mesh
                } else {
                    MeshModel::ConvexHull
                }
            }
            other => other,
        };
        let mut radius_m = mesh.max_vertex_norm();
        let mut bound = None;
        let mut key = None;
        let shape = match model {
            MeshModel::Auto | MeshModel::ConvexHull => SharedShape::new(hull),
            MeshModel::Mesh => {
                let mut triangles = mesh.triangles.clone();
                if closed && volume < 0.0 {
                    for t in &mut triangles {
                        t.swap(1, 2);
                    }
                }
                let mut flags = TriMeshFlags::MERGE_DUPLICATE_VERTICES
                    | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES
                    | TriMeshFlags::DELETE_DUPLICATE_TRIANGLES;
                if closed {
                    flags |= TriMeshFlags::ORIENTED;
                }
                bound = Some(SharedShape::new(hull));
                SharedShape::trimesh_with_flags(points, triangles, flags)
                    .map_err(MeshShapeFailure::TriMesh)?
            }
            MeshModel::ConvexDecomposition => {
                let d = &collision.decomposition;
                let k = decomposition_key(mesh, d);
                let shape = match parts.get(&k) {
                    Some(known) => compound_of_parts(known)?,
                    None => decompose(mesh, &points, d),
                };
                key = Some(k);
                let Some(compound) = shape.as_compound().filter(|c| !c.shapes().is_empty()) else {
                    return Err(MeshShapeFailure::EmptyDecomposition);
                };
                // The parts may reach a voxel beyond the mesh: their own hull bounds them.
                let mut corners: Vec<Vector> = Vec::new();
                let all_polyhedra = compound.shapes().iter().all(|(pose, part)| {
                    part.as_convex_polyhedron().is_some_and(|p| {
                        corners.extend(p.points().iter().map(|v| pose.transform_point(*v)));
                        true
                    })
                });
                if all_polyhedra {
                    bound = ConvexPolyhedron::from_convex_hull(&corners).map(SharedShape::new);
                }
                // The parts are hulls of voxel points: they may reach a voxel beyond the
                // vertices. Bound them by their local box.
                let aabb = shape.compute_local_aabb();
                let corner = aabb.mins.abs().max(aabb.maxs.abs());
                radius_m = radius_m.max(corner.length());
                shape
            }
        };
        Ok((
            CollisionShape {
                shape,
                X_GS: Pose::IDENTITY,
                radius_m,
                bound,
            },
            model,
            key,
        ))
    }

    /// The parts of a decomposition (a compound of convex polyhedra): each part's vertices
    /// in the shape frame. `None` for any other shape.
    pub fn convex_parts(&self) -> Option<Vec<Vec<[f64; 3]>>> {
        parts_of(&self.shape)
    }
}

/// VHACD on `mesh` (its vertices as `points`) with the parameters `d`.
fn decompose(mesh: &TriangleMesh, points: &[Vector], d: &Decomposition) -> SharedShape {
    let params = VHACDParameters {
        resolution: d.resolution,
        concavity: d.concavity,
        max_convex_hulls: d.max_parts,
        ..VHACDParameters::default()
    };
    SharedShape::convex_decomposition_with_params(points, &mesh.triangles, &params)
}

/// The convex decompositions of `meshes` whose key `known` lacks, by key, computed on the
/// machine's cores (each mesh alone on one thread: the parts do not depend on the number of
/// threads). A mesh whose decomposition is empty is left out (its geometry reports it).
pub(crate) fn decompose_all(
    meshes: &[(&TriangleMesh, Decomposition)],
    known: &ConvexParts,
) -> ConvexParts {
    let mut jobs: Vec<(String, &TriangleMesh, &Decomposition)> = Vec::new();
    for &(mesh, ref d) in meshes {
        let key = decomposition_key(mesh, d);
        if !known.contains_key(&key) && !jobs.iter().any(|(k, _, _)| *k == key) {
            jobs.push((key, mesh, d));
        }
    }
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(jobs.len());
    if threads == 0 {
        return ConvexParts::new();
    }
    let run = |first: usize| {
        jobs.iter()
            .skip(first)
            .step_by(threads)
            .filter_map(|(key, mesh, d)| {
                let points: Vec<Vector> = mesh
                    .vertices
                    .iter()
                    .map(|v| Vector::new(v[0], v[1], v[2]))
                    .collect();
                // As `from_mesh`: a mesh without a hull is refused before any decomposition.
                ConvexPolyhedron::from_convex_hull(&points)?;
                Some((key.clone(), parts_of(&decompose(mesh, &points, d))?))
            })
            .collect::<Vec<_>>()
    };
    std::thread::scope(|scope| {
        let handles: Vec<_> = (1..threads).map(|t| scope.spawn(move || run(t))).collect();
        let mut out: ConvexParts = run(0).into_iter().collect();
        for h in handles {
            // A panic in VHACD on another thread is one here as well.
            out.extend(h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
        }
        out
    })
}

/// The parts of a compound of convex polyhedra, each part's vertices in the compound's
/// frame; `None` for any other shape (or an empty compound).
fn parts_of(shape: &SharedShape) -> Option<Vec<Vec<[f64; 3]>>> {
    let compound = shape.as_compound().filter(|c| !c.shapes().is_empty())?;
    compound
        .shapes()
        .iter()
        .map(|(pose, part)| {
            let polyhedron = part.as_convex_polyhedron()?;
            Some(
                polyhedron
                    .points()
                    .iter()
                    .map(|v| {
                        let p = pose.transform_point(*v);
                        [p.x, p.y, p.z]
                    })
                    .collect(),
            )
        })
        .collect()
}

/// The key of a decomposition: the sha256 of the scaled mesh (vertex and index bits) and
/// the parameters. The same mesh and parameters give the same parts.
fn decomposition_key(mesh: &TriangleMesh, d: &Decomposition) -> String {
    let mut bytes = Vec::with_capacity(24 * mesh.vertices.len() + 12 * mesh.triangles.len() + 16);
    for v in &mesh.vertices {
        for c in v {
            bytes.extend_from_slice(&c.to_bits().to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        for i in t {
            bytes.extend_from_slice(&i.to_le_bytes());
        }
    }
    bytes.extend_from_slice(&d.resolution.to_le_bytes());
    bytes.extend_from_slice(&d.concavity.to_bits().to_le_bytes());
    bytes.extend_from_slice(&d.max_parts.to_le_bytes());
    sha256_bytes_hex(&bytes)
}

/// A compound of the hulls of `parts` (vertex lists), in the shape frame.
fn compound_of_parts(parts: &[Vec<[f64; 3]>]) -> Result<SharedShape, MeshShapeFailure> {
    let shapes = parts
        .iter()
        .map(|part| {
            let points: Vec<Vector> = part.iter().map(|p| Vector::new(p[0], p[1], p[2])).collect();
            ConvexPolyhedron::from_convex_hull(&points)
                .map(|hull| (Pose::IDENTITY, SharedShape::new(hull)))
                .ok_or(MeshShapeFailure::DegenerateHull)
        })
        .collect::<Result<Vec<_>, _>>()?;
    if shapes.is_empty() {
        return Err(MeshShapeFailure::EmptyDecomposition);
    }
    Ok(SharedShape::compound(shapes))
}
