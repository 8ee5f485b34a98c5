//! [`GeometryModel`]: the loaded collision geometry of a [`Model`], built once by
//! [`GeometryModel::build`].
//!
//! Conventions: geometries keep the order of [`Model::collision_geometries`]; each is placed
//! in its parent joint frame (`X_JS`, see [`super::GeometryObject`]). Meshes are read from
//! their resolved paths with their URDF scale and become the shape their body's collision
//! settings choose for their link ([`crate::model::MeshModel`]).

use std::collections::HashMap;
use std::path::PathBuf;

use super::collision_shape::MeshShapeFailure;
use super::{
    load_mesh, load_mesh_bytes, shape_pose_from_se3, CollisionShape, GeometryError, GeometryId,
    GeometryObject,
};
use crate::artifact::ConvexParts;
use crate::model::{GeometryShape, JointId, MeshCollision, MeshModel, Model};

/// The collision geometry of a model: one [`GeometryObject`] per URDF `<collision>`.
#[derive(Clone, Debug)]
pub struct GeometryModel {
    objects: Vec<GeometryObject>,
    /// Parent of each model joint (copied from the model: pair rules and motion bounds).
    joint_parents: Vec<Option<JointId>>,
    names: HashMap<String, GeometryId>,
}

fn positive(
    value: f64,
    field: &'static str,
    link: &str,
    geometry: &str,
    allow_zero: bool,
) -> Result<f64, GeometryError> {
    let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
    if ok {
        Ok(value)
    } else {
        Err(GeometryError::InvalidDimension {
            link: link.to_string(),
            geometry: geometry.to_string(),
            field,
            value_m: value,
        })
    }
}

fn check_scale(scale: &[f64; 3], link: &str, geometry: &str) -> Result<(), GeometryError> {
    for (k, field) in ["scale.x", "scale.y", "scale.z"].into_iter().enumerate() {
        if !scale[k].is_finite() || scale[k] == 0.0 {
            return Err(GeometryError::InvalidDimension {
                link: link.to_string(),
                geometry: geometry.to_string(),
                field,
                value_m: scale[k],
            });
        }
    }
    Ok(())
}

/// The collision shape of a loaded mesh, in the model its geometry was given.
fn mesh_shape(
    mesh: &super::TriangleMesh,
    collision: &MeshCollision,
    parts: &ConvexParts,
    link: &str,
    geometry: &str,
    path: &std::path::Path,
) -> Result<(CollisionShape, MeshModel, Option<String>), GeometryError> {
    CollisionShape::from_mesh(mesh, collision, parts).map_err(|failure| match failure {
        MeshShapeFailure::DegenerateHull => GeometryError::DegenerateHull {
            link: link.to_string(),
            geometry: geometry.to_string(),
            path: path.to_path_buf(),
        },
        MeshShapeFailure::EmptyDecomposition => GeometryError::EmptyDecomposition {
            link: link.to_string(),
            geometry: geometry.to_string(),
            path: path.to_path_buf(),
        },
        MeshShapeFailure::TriMesh(source) => GeometryError::TriMesh {
            link: link.to_string(),
            geometry: geometry.to_string(),
            path: path.to_path_buf(),
            source,
        },
    })
}

/// The mesh of a mesh geometry, read and scaled, with the path that names it; `None` for
/// a primitive.
fn read_mesh(
    model: &Model,
    geometry: &crate::model::Geometry,
) -> Option<Result<(super::TriangleMesh, PathBuf), GeometryError>> {
    let link_name = model.frame(geometry.frame).name.as_str();
    let name = geometry.name.as_str();
    let mesh_error = |source| GeometryError::Mesh {
        link: link_name.to_string(),
        geometry: name.to_string(),
        source,
    };
    let read = match &geometry.shape {
        GeometryShape::Mesh { path, scale } => check_scale(scale, link_name, name)
            .and_then(|()| load_mesh(path, *scale).map_err(mesh_error))
            .map(|mesh| (mesh, path.clone())),
        GeometryShape::EmbeddedMesh { uri, data, scale } => {
            let path = PathBuf::from(uri);
            check_scale(scale, link_name, name)
                .and_then(|()| load_mesh_bytes(&path, data, *scale).map_err(mesh_error))
                .map(|mesh| (mesh, path))
        }
        _ => return None,
    };
    Some(read)
}

impl GeometryModel {
    /// Loads the shapes of every collision geometry of `model` (meshes read from disk;
    /// convex decompositions computed).
    pub fn build(model: &Model) -> Result<GeometryModel, GeometryError> {
        GeometryModel::build_with_parts(model, &ConvexParts::new())
    }

    /// Like [`GeometryModel::build`], taking the convex decompositions found in `parts`
    /// (an artifact's, computed when it was compiled) instead of computing them.
    pub fn build_with_parts(
        model: &Model,
        parts: &ConvexParts,
    ) -> Result<GeometryModel, GeometryError> {
        // Every mesh read once, first: the decompositions `parts` lacks are computed
        // together, in parallel, before the shapes are made.
        let meshes: Vec<_> = model
            .collision_geometries()
            .iter()
            .map(|g| read_mesh(model, g))
            .collect();
        let jobs: Vec<_> = model
            .collision_geometries()
            .iter()
            .zip(&meshes)
            .filter(|(g, _)| g.mesh_collision.model == MeshModel::ConvexDecomposition)
            .filter_map(|(g, m)| {
                Some((
                    &m.as_ref()?.as_ref().ok()?.0,
                    g.mesh_collision.decomposition,
                ))
            })
            .collect();
        let computed = super::collision_shape::decompose_all(&jobs, parts);
        let all_parts;
        let parts = if computed.is_empty() {
            parts
        } else {
            all_parts = parts
                .iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .chain(computed)
                .collect();
            &all_parts
        };
        let mut objects = Vec::with_capacity(model.collision_geometries().len());
        for (geometry, mesh) in model.collision_geometries().iter().zip(meshes) {
            let link = model.frame(geometry.frame);
            let link_name = link.name.as_str();
            let name = geometry.name.as_str();
            let (mut mesh_path, mut mesh_model, mut decomposition_key) = (None, None, None);
            let shape = match (&geometry.shape, mesh) {
                (_, Some(read)) => {
                    let (mesh, path) = read?;
                    let (shape, model, key) = mesh_shape(
                        &mesh,
                        &geometry.mesh_collision,
                        parts,
                        link_name,
                        name,
                        &path,
                    )?;
                    (mesh_path, mesh_model, decomposition_key) = (Some(path), Some(model), key);
                    shape
                }
                (GeometryShape::Box { half_extents }, None) => {
                    let fields = ["half_extents.x", "half_extents.y", "half_extents.z"];
                    for (k, field) in fields.into_iter().enumerate() {
                        let _ = positive(half_extents[k], field, link_name, name, true)?;
                    }
                    CollisionShape::cuboid(*half_extents)
                }
                (GeometryShape::Sphere { radius }, None) => {
                    CollisionShape::sphere(positive(*radius, "radius", link_name, name, false)?)
                }
                (
                    GeometryShape::Cylinder {
                        radius,
                        half_length,
                    },
                    None,
                ) => CollisionShape::cylinder(
                    positive(*radius, "radius", link_name, name, false)?,
                    positive(*half_length, "half_length", link_name, name, false)?,
                ),
                (
                    GeometryShape::Capsule {
                        radius,
                        half_length,
                    },
                    None,
                ) => CollisionShape::capsule(
                    positive(*radius, "radius", link_name, name, false)?,
                    positive(*half_length, "half_length", link_name, name, true)?,
                ),
                // A shape kind added to the model later and not handled here: refuse it
                // with a clear error rather than ignore it.
                #[allow(unreachable_patterns)]
                _ => {
                    return Err(GeometryError::UnsupportedShape {
                        link: link_name.to_string(),
                        geometry: name.to_string(),
                    })
                }
            };
            // X_JG = X_JL · X_LG, then X_JS = X_JG · X_GS.
            let X_JG = link.placement * geometry.placement;
            let X_JS = shape_pose_from_se3(&X_JG) * shape.X_GS;
            let radius_about_joint_m = X_JG.translation.norm() + shape.radius_m;
            objects.push(GeometryObject {
                name: geometry.name.clone(),
                link: geometry.frame,
                parent_joint: link.parent_joint,
                body: link.body,
                X_JS,
                shape,
                radius_about_joint_m,
                mesh_path,
                mesh_model,
                decomposition_key,
            });
        }
        let names = objects
            .iter()
            .enumerate()
            .map(|(i, o)| (o.name.clone(), GeometryId::new(i)))
            .collect();
        Ok(GeometryModel {
            objects,
            joint_parents: model.joints().iter().map(|j| j.parent).collect(),
            names,
        })
    }

    /// The convex decompositions of its geometries, by key: what an artifact embeds so that
    /// [`GeometryModel::build_with_parts`] need not compute them again.
    pub fn convex_parts(&self) -> ConvexParts {
        self.objects
            .iter()
            .filter_map(|o| Some((o.decomposition_key.clone()?, o.shape.convex_parts()?)))
            .collect()
    }

    /// The geometries, in model order (index = [`GeometryId::index`]).
    #[inline]
    pub fn objects(&self) -> &[GeometryObject] {
        &self.objects
    }

    /// One geometry.
    #[inline]
    pub fn object(&self, id: GeometryId) -> &GeometryObject {
        &self.objects[id.index()]
    }

    /// Number of geometries.
    #[inline]
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    /// Whether there is no geometry.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// The id of the geometry named `name`.
    pub fn geometry_id(&self, name: &str) -> Option<GeometryId> {
        self.names.get(name).copied()
    }

    /// The parent of a model joint (`None` for a joint attached to the world).
    #[inline]
    pub fn joint_parent(&self, joint: JointId) -> Option<JointId> {
        self.joint_parents[joint.index()]
    }

    /// Number of joints of the model this geometry was built for.
    #[inline]
    pub fn joint_count(&self) -> usize {
        self.joint_parents.len()
    }
}
