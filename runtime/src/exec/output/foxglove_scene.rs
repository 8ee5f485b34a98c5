//! What Foxglove's 3D panel draws of a model, as Foxglove's own schemas: [`scene_update`]
//! (one entity per link, locked to the link's frame, with its geometry as primitives) and
//! [`static_frames`] (the gripper, handle and contact frames in their link's frame).
//!
//! Conventions: an entity's id and frame are the link frame's name (`<body>/<link>`); the
//! links themselves move through the transforms of `/tf` (world frame `world`). A link is
//! drawn with its visual geometries, or its collision geometries when it has no visual one.
//! Boxes, spheres and cylinders are primitives of their own kind, a capsule a cylinder and
//! two spheres, a mesh a triangle list; a mesh of more than [`MAX_MESH_TRIANGLES`]
//! triangles is drawn as its convex hull, which keeps the log small. Lengths in metres.

use foxglove::schemas::{
    Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, Point3, Pose,
    Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, TriangleListPrimitive,
    Vector3,
};
use parry3d_f64::math::Vector as HullPoint;
use parry3d_f64::transformation::convex_hull;

use crate::geometry::{load_mesh, load_mesh_bytes, TriangleMesh};
use crate::math::Se3;
use crate::model::{FrameKind, Geometry, GeometryShape, Model};

/// Meshes with more triangles than this are drawn as their convex hull.
pub const MAX_MESH_TRIANGLES: usize = 2000;

/// Colours of the bodies, by body index (RGB, opaque).
const BODY_COLOURS: [[f64; 3]; 6] = [
    [0.62, 0.66, 0.74],
    [0.90, 0.55, 0.20],
    [0.55, 0.42, 0.30],
    [0.30, 0.60, 0.45],
    [0.55, 0.45, 0.75],
    [0.80, 0.35, 0.40],
];

/// The scene of `model` at time 0, and a sentence per geometry that could not be drawn.
pub fn scene_update(model: &Model) -> (SceneUpdate, Vec<String>) {
    let mut entities = Vec::new();
    let mut problems = Vec::new();
    for (k, frame) in model.frames().iter().enumerate() {
        if frame.kind != FrameKind::Link {
            continue;
        }
        let on_link = |g: &&Geometry| g.frame.index() == k;
        let mut geometries: Vec<&Geometry> =
            model.visual_geometries().iter().filter(on_link).collect();
        if geometries.is_empty() {
            geometries = model
                .collision_geometries()
                .iter()
                .filter(on_link)
                .collect();
        }
        if geometries.is_empty() {
            continue;
        }
        let c = BODY_COLOURS[frame.body.index() % BODY_COLOURS.len()];
        let color = Some(Color {
            r: c[0],
            g: c[1],
            b: c[2],
            a: 1.0,
        });
        let mut entity = SceneEntity {
            timestamp: Some(Timestamp::new(0, 0)),
            frame_id: frame.name.clone(),
            id: frame.name.clone(),
            frame_locked: true,
            ..SceneEntity::default()
        };
        for g in geometries {
            if let Err(why) = add_geometry(&mut entity, g, color) {
                problems.push(format!("geometry `{}` is not drawn: {why}", g.name));
            }
        }
        entities.push(entity);
    }
    let update = SceneUpdate {
        deletions: Vec::new(),
        entities,
    };
    (update, problems)
}

/// The frames of `model` that are not links (grippers, handles, contact surfaces), each in
/// its link's frame: they are rigid, one message at time 0 places them for the whole run.
pub fn static_frames(model: &Model) -> FrameTransforms {
    let transforms = model
        .frames()
        .iter()
        .filter(|f| f.kind != FrameKind::Link)
        .map(|f| {
            let link = model.frame(f.link);
            // Both placements are in the same parent joint frame (or the world).
            let x_lf = link.placement.inverse() * f.placement;
            let p = x_lf.to_pose();
            FrameTransform {
                timestamp: Some(Timestamp::new(0, 0)),
                parent_frame_id: link.name.clone(),
                child_frame_id: f.name.clone(),
                translation: Some(vector(p.xyz)),
                rotation: Some(quaternion(p.quat_xyzw)),
            }
        })
        .collect();
    FrameTransforms { transforms }
}

fn add_geometry(
    entity: &mut SceneEntity,
    g: &Geometry,
    color: Option<Color>,
) -> Result<(), String> {
    let pose = Some(pose(&g.placement));
    let size = |x: f64, y: f64, z: f64| Some(Vector3 { x, y, z });
    match &g.shape {
        GeometryShape::Box { half_extents: h } => entity.cubes.push(CubePrimitive {
            pose,
            size: size(2.0 * h[0], 2.0 * h[1], 2.0 * h[2]),
            color,
        }),
        GeometryShape::Sphere { radius: r } => entity.spheres.push(SpherePrimitive {
            pose,
            size: size(2.0 * r, 2.0 * r, 2.0 * r),
            color,
        }),
        GeometryShape::Cylinder {
            radius: r,
            half_length: h,
        } => entity.cylinders.push(cylinder(pose, *r, *h, color)),
        GeometryShape::Capsule {
            radius: r,
            half_length: h,
        } => {
            entity.cylinders.push(cylinder(pose, *r, *h, color));
            for z in [-h, *h] {
                let end = g.placement * Se3::from_translation([0.0, 0.0, z].into());
                entity.spheres.push(SpherePrimitive {
                    pose: Some(self::pose(&end)),
                    size: size(2.0 * r, 2.0 * r, 2.0 * r),
                    color,
                });
            }
        }
        GeometryShape::Mesh { path, scale } => {
            let mesh = load_mesh(path, *scale).map_err(|e| e.to_string())?;
            entity.triangles.push(triangle_list(pose, &mesh, color));
        }
        GeometryShape::EmbeddedMesh { uri, data, scale } => {
            let mesh = load_mesh_bytes(std::path::Path::new(uri), data, *scale)
                .map_err(|e| e.to_string())?;
            entity.triangles.push(triangle_list(pose, &mesh, color));
        }
    }
    Ok(())
}

fn cylinder(pose: Option<Pose>, r: f64, h: f64, color: Option<Color>) -> CylinderPrimitive {
    CylinderPrimitive {
        pose,
        size: Some(Vector3 {
            x: 2.0 * r,
            y: 2.0 * r,
            z: 2.0 * h,
        }),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color,
    }
}

/// The mesh's triangles (indexed), or its convex hull's when it has too many.
fn triangle_list(
    pose: Option<Pose>,
    mesh: &TriangleMesh,
    color: Option<Color>,
) -> TriangleListPrimitive {
    let point = |v: &[f64; 3]| Point3 {
        x: v[0],
        y: v[1],
        z: v[2],
    };
    let (points, indices) = if mesh.triangles.len() > MAX_MESH_TRIANGLES {
        let vertices: Vec<HullPoint> = mesh
            .vertices
            .iter()
            .map(|v| HullPoint::new(v[0], v[1], v[2]))
            .collect();
        let (hull, triangles) = convex_hull(&vertices);
        let points = hull.iter().map(|p| point(&[p.x, p.y, p.z])).collect();
        (points, triangles.into_iter().flatten().collect())
    } else {
        let points = mesh.vertices.iter().map(point).collect();
        (points, mesh.triangles.iter().flatten().copied().collect())
    };
    TriangleListPrimitive {
        pose,
        points,
        color,
        colors: Vec::new(),
        indices,
    }
}

fn pose(x: &Se3) -> Pose {
    let p = x.to_pose();
    Pose {
        position: Some(vector(p.xyz)),
        orientation: Some(quaternion(p.quat_xyzw)),
    }
}

fn vector(v: [f64; 3]) -> Vector3 {
    Vector3 {
        x: v[0],
        y: v[1],
        z: v[2],
    }
}

fn quaternion(q: [f64; 4]) -> Quaternion {
    Quaternion {
        x: q[0],
        y: q[1],
        z: q[2],
        w: q[3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_mesh_is_drawn_as_its_hull() {
        // The corners of a unit cube and many points inside it (a fixed sequence), joined
        // by more triangles than the limit: the hull is the cube's 12 triangles.
        let mut mesh = TriangleMesh::default();
        for c in 0..8 {
            mesh.vertices
                .push([(c & 1) as f64, ((c >> 1) & 1) as f64, ((c >> 2) & 1) as f64]);
        }
        let n = MAX_MESH_TRIANGLES + 10;
        for k in 1..=n {
            let f = |m: usize| 0.1 + 0.8 * ((k * m) % 997) as f64 / 997.0;
            mesh.vertices.push([f(13), f(31), f(71)]);
        }
        for k in 0..n as u32 {
            mesh.triangles.push([k, k + 1, k + 2]);
        }
        let small = triangle_list(None, &mesh, None);
        assert!(small.indices.len() % 3 == 0);
        assert_eq!(small.indices.len(), 3 * 12);
        assert_eq!(small.points.len(), 8);
        assert!(small
            .indices
            .iter()
            .all(|&i| (i as usize) < small.points.len()));
        mesh.triangles.truncate(10);
        let kept = triangle_list(None, &mesh, None);
        assert_eq!(kept.indices.len(), 30);
        assert_eq!(kept.points.len(), mesh.vertices.len());
    }
}
