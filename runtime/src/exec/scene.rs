//! [`Scene`]: the grippers, objects, handles and supports of a system, resolved once
//! against a [`KinematicsPort`] so the simulation and the estimator work with indices.
//!
//! Its grippers and handles are the graph's, in the graph's (artifact) order: scene gripper
//! `g` is [`GripperId`] `g`, scene handle `h` is [`HandleId`] `h` ([`Scene::check_graph`]);
//! grasp vectors here hold scene handle indices, one entry per scene gripper.
//!
//! Conventions: a frame reference is a model frame and a fixed placement after it
//! (`X_WF = X_W,frame · offset`); object handles and faces are expressed in the object root
//! frame (`X_OH`, polygons in O), supports in their link frame; lengths in metres.

use super::{free_flyer_pose, ExecError, KinematicsPort, ScalarJoint};
use crate::artifact::Artifact;
use crate::geometry::ConvexPolygon;
use crate::graph::{ConstraintGraph, GripperId, HandleId};
use crate::math::Se3;

/// A model frame followed by a fixed placement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameRef {
    /// Model frame index.
    pub frame: usize,
    /// Placement after it.
    pub offset: Se3,
}

impl FrameRef {
    /// Resolves `name` directly, or the link (`link` as given, else `<owner>/<link>`)
    /// followed by `placement`.
    pub fn resolve(
        kin: &dyn KinematicsPort,
        name: &str,
        owner: &str,
        link: &str,
        placement: &Se3,
    ) -> Result<FrameRef, ExecError> {
        if let Some(frame) = kin.frame_index(name) {
            return Ok(FrameRef {
                frame,
                offset: Se3::identity(),
            });
        }
        let link_name = format!("{owner}/{link}");
        // The link may be given qualified (`<owner>/<link>`) or local.
        let found = kin
            .frame_index(link)
            .or_else(|| kin.frame_index(&link_name));
        match found {
            Some(frame) => Ok(FrameRef {
                frame,
                offset: *placement,
            }),
            None => Err(ExecError::UnknownFrame {
                frame: link_name,
                needed_by: name.to_string(),
            }),
        }
    }

    /// `X_WF` at `q`.
    pub fn placement(&self, kin: &mut dyn KinematicsPort, q: &[f64]) -> Se3 {
        kin.frame_placement(q, self.frame) * self.offset
    }
}

/// A gripper.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneGripper {
    /// Qualified name.
    pub name: String,
    /// Its frame.
    pub frame: FrameRef,
    /// Its finger joints (may be empty: the closure is then virtual).
    pub fingers: Vec<ScalarJoint>,
    /// The scene object whose body carries it (a magnet on a cylinder), if any: what it
    /// holds moves with that object.
    pub object: Option<usize>,
}

/// A handle of an object.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneHandle {
    /// Qualified name.
    pub name: String,
    /// Index of its object in [`Scene::objects`].
    pub object: usize,
    /// Placement in the object root frame, `X_OH`.
    pub x_oh: Se3,
    /// Constrained rows (x y z rx ry rz) of the grasp.
    pub mask: [bool; 6],
}

/// A movable object (free-flyer root).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneObject {
    /// Name.
    pub name: String,
    /// First `q` coordinate of its free-flyer.
    pub idx_q: usize,
    /// Base placement of its root joint.
    pub base: Se3,
    /// Its contact faces in the object root frame.
    pub faces: Vec<ConvexPolygon>,
    /// Names of the faces.
    pub face_names: Vec<String>,
}

impl SceneObject {
    /// `X_WO` at `q`.
    pub fn pose(&self, q: &[f64]) -> Se3 {
        free_flyer_pose(q, self.idx_q, &self.base)
    }
}

/// A support surface of the environment (a contact polygon of a body that is not an object).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSupport {
    /// Qualified contact name.
    pub name: String,
    /// Body it belongs to.
    pub owner: String,
    /// The link frame.
    pub frame: FrameRef,
    /// The polygon in the link frame.
    pub polygon: ConvexPolygon,
}

/// An environment body whose pose is estimated (free-flyer root, e.g. a table).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneFixture {
    /// Name.
    pub name: String,
    /// First `q` coordinate of its free-flyer.
    pub idx_q: usize,
    /// Base placement.
    pub base: Se3,
}

/// Everything the execution layer manipulates, resolved to indices.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Grippers, artifact order.
    pub grippers: Vec<SceneGripper>,
    /// Handles, artifact order.
    pub handles: Vec<SceneHandle>,
    /// Objects, artifact order.
    pub objects: Vec<SceneObject>,
    /// Supports (environment contacts).
    pub supports: Vec<SceneSupport>,
    /// Environment bodies with a free-flyer root (their pose is measured and estimated).
    pub fixtures: Vec<SceneFixture>,
}

impl Scene {
    /// Resolves the artifact's grippers, handles, objects and contacts; `q` is any valid
    /// configuration (used to express handles and faces in their object root frame).
    pub fn from_artifact(
        artifact: &Artifact,
        kin: &mut dyn KinematicsPort,
        q: &[f64],
    ) -> Result<Scene, ExecError> {
        let mut grippers = Vec::new();
        for g in &artifact.grippers {
            let frame = FrameRef::resolve(kin, &g.name, &g.robot, &g.link, &g.placement.to_se3())?;
            let mut fingers = Vec::new();
            for j in &g.joints {
                let joint = kin
                    .scalar_joint(j)
                    .or_else(|| kin.scalar_joint(&format!("{}/{j}", g.robot)))
                    .ok_or_else(|| ExecError::UnknownFrame {
                        frame: j.clone(),
                        needed_by: format!("gripper `{}` (finger joint)", g.name),
                    })?;
                fingers.push(joint);
            }
            grippers.push(SceneGripper {
                name: g.name.clone(),
                frame,
                fingers,
                object: None,
            });
        }
        let mut objects = Vec::new();
        for o in &artifact.objects {
            let root = kin
                .body_root(&o.name)
                .ok_or_else(|| ExecError::UnknownFrame {
                    frame: o.name.clone(),
                    needed_by: "an object (body root)".to_string(),
                })?;
            let idx_q = root.free_flyer_q.ok_or_else(|| ExecError::NotFreeFlyer {
                body: o.name.clone(),
                role: "an object",
            })?;
            objects.push(SceneObject {
                name: o.name.clone(),
                idx_q,
                base: root.base_pose,
                faces: Vec::new(),
                face_names: Vec::new(),
            });
        }
        let object_index =
            |objects: &[SceneObject], name: &str| objects.iter().position(|o| o.name == name);
        for (g, ag) in grippers.iter_mut().zip(&artifact.grippers) {
            g.object = object_index(&objects, &ag.robot);
        }
        let mut handles = Vec::new();
        for h in &artifact.handles {
            let Some(oi) = object_index(&objects, &h.object) else {
                return Err(ExecError::UnknownFrame {
                    frame: h.object.clone(),
                    needed_by: format!("handle `{}`", h.name),
                });
            };
            let frame = FrameRef::resolve(kin, &h.name, &h.object, &h.link, &h.placement.to_se3())?;
            let x_wh = frame.placement(kin, q);
            let x_oh = objects[oi].pose(q).inverse_mul(&x_wh);
            handles.push(SceneHandle {
                name: h.name.clone(),
                object: oi,
                x_oh,
                mask: h.mask,
            });
        }
        let mut supports = Vec::new();
        let mut fixtures: Vec<SceneFixture> = Vec::new();
        for c in &artifact.contacts {
            let polygon =
                ConvexPolygon::new(&c.points).map_err(|e| ExecError::DegeneratePolygon {
                    contact: c.name.clone(),
                    reason: e.reason,
                })?;
            let frame = FrameRef::resolve(
                kin,
                &format!("{}/{}", c.owner, c.link),
                &c.owner,
                &c.link,
                &Se3::identity(),
            )?;
            if let Some(oi) = object_index(&objects, &c.owner) {
                let x_wl = frame.placement(kin, q);
                let x_ol = objects[oi].pose(q).inverse_mul(&x_wl);
                objects[oi].faces.push(polygon.transformed(&x_ol));
                objects[oi].face_names.push(c.name.clone());
            } else {
                if let Some(root) = kin.body_root(&c.owner) {
                    if let Some(idx_q) = root.free_flyer_q {
                        if !fixtures.iter().any(|f| f.name == c.owner) {
                            fixtures.push(SceneFixture {
                                name: c.owner.clone(),
                                idx_q,
                                base: root.base_pose,
                            });
                        }
                    }
                }
                supports.push(SceneSupport {
                    name: c.name.clone(),
                    owner: c.owner.clone(),
                    frame,
                    polygon,
                });
            }
        }
        Ok(Scene {
            grippers,
            handles,
            objects,
            supports,
            fixtures,
        })
    }

    /// Checks that the scene's grippers and handles are `graph`'s, in its order, so that
    /// scene indices are the graph's [`GripperId`] and [`HandleId`] indices.
    pub fn check_graph(&self, graph: &ConstraintGraph) -> Result<(), ExecError> {
        let check = |what: &'static str, scene: Vec<&str>, graph: &[String]| {
            if scene.len() == graph.len() && scene.iter().zip(graph).all(|(a, b)| *a == b) {
                Ok(())
            } else {
                Err(ExecError::GraphMismatch {
                    what,
                    scene: scene.join(", "),
                    graph: graph.join(", "),
                })
            }
        };
        check(
            "grippers",
            self.grippers.iter().map(|g| g.name.as_str()).collect(),
            graph.grippers(),
        )?;
        check(
            "handles",
            self.handles.iter().map(|h| h.name.as_str()).collect(),
            graph.handles(),
        )
    }

    /// The index of a gripper by name.
    pub fn gripper_index(&self, name: &str) -> Option<usize> {
        self.grippers.iter().position(|g| g.name == name)
    }

    /// The index of a handle by name.
    pub fn handle_index(&self, name: &str) -> Option<usize> {
        self.handles.iter().position(|h| h.name == name)
    }

    /// The index of an object by name.
    pub fn object_index(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    /// The supports in the world at `q`, written into `out` (resized to the supports).
    pub fn world_supports(
        &self,
        kin: &mut dyn KinematicsPort,
        q: &[f64],
        out: &mut Vec<ConvexPolygon>,
    ) {
        if out.len() != self.supports.len() {
            *out = self.supports.iter().map(|s| s.polygon.clone()).collect();
        }
        for (s, o) in self.supports.iter().zip(out.iter_mut()) {
            let x = s.frame.placement(kin, q);
            s.polygon.transform_into(&x, o);
        }
    }
}

/// The grasps of `graph`'s state `name` as a scene grasp vector (see the module doc);
/// `None` when the graph has no such state.
pub fn state_grasps(graph: &ConstraintGraph, name: &str) -> Option<Vec<Option<usize>>> {
    let state = graph.state(graph.state_by_name(name)?);
    Some(
        state
            .grasps
            .iter()
            .map(|h| h.map(HandleId::index))
            .collect(),
    )
}

/// The (gripper, handle) scene indices of the grasp `graph`'s transition `name` adds or
/// removes; `None` for a transition that changes no grasp or is not in the graph.
pub fn transition_grasp(graph: &ConstraintGraph, name: &str) -> Option<(usize, usize)> {
    let (g, h): (GripperId, HandleId) = graph.transition(graph.transition_by_name(name)?).grasp?;
    Some((g.index(), h.index()))
}

/// The grasp error of gripper frame `x_wg` on handle frame `x_wh`: (norm of the handle
/// position in the gripper frame (m), norm of `log3` of the relative rotation (rad)), over
/// the rows of `mask`.
pub fn grasp_error(x_wg: &Se3, x_wh: &Se3, mask: &[bool; 6]) -> (f64, f64) {
    let x_gh = x_wg.inverse_mul(x_wh);
    let w = crate::math::log3(&x_gh.rotation);
    let mut p = 0.0;
    let mut r = 0.0;
    for k in 0..3 {
        if mask[k] {
            p += x_gh.translation[k] * x_gh.translation[k];
        }
        if mask[k + 3] {
            r += w[k] * w[k];
        }
    }
    (p.sqrt(), r.sqrt())
}
