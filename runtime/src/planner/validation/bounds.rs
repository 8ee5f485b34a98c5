//! [`MotionBounds`]: upper bounds on how fast the distance of a collision pair can change
//! along a path, from the kinematic chain (HPP's body-displacement bounds).
//!
//! For a geometry g moved by joints j₁ (its own joint), j₂ (the parent of j₁), …, the speed
//! of any point of g relative to the frame of joint jₖ's parent is bounded by
//! `Σ_{i ≤ k} (lin_i + ang_i · r_{g,i})`, where `lin_i`, `ang_i` bound the linear speed of
//! joint i's origin and its angular speed along the path (per unit path parameter), and
//! `r_{g,i}` bounds the distance from joint i's axis (revolute and continuous joints) or
//! origin (other joints) to any point of g: the radius of g's shape about its frame origin,
//! plus the distance of that origin from joint 1's axis or origin, plus, further up, the
//! lengths `|X_PJ.translation|` (and prismatic travel) of the joints between, the last one
//! measured to joint i's axis. The distance of a pair (a, b) depends only on the joints that move one
//! but not both (joints common to both chains move them rigidly together), so it changes at
//! most at the rate `Σ` over those joints of both chains.
//!
//! Conventions: lengths in m, angles in rad, speeds per unit path parameter (m and rad per
//! unit of t ∈ [0, 1]). Velocity coordinates follow [`crate::math::JointSpace`]: free-flyer
//! and planar velocities are body-frame twists, (linear, angular).

use crate::geometry::{CollisionPairs, GeometryModel};
use crate::model::{JointId, JointKind, Model};

use crate::planner::ValidationError;

/// Bounds on the speed of one joint along a path, per unit path parameter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointSpeed {
    /// Linear speed of the joint origin (m per unit t).
    pub linear: f64,
    /// Angular speed (rad per unit t).
    pub angular: f64,
}

/// One joint of a pair's relative chain with the lever arm of the pair's geometry about it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Term {
    joint: u32,
    radius_m: f64,
}

/// Per-pair motion bounds for one geometry model and pair set (allocated once).
#[derive(Clone, Debug)]
pub struct MotionBounds {
    /// Terms of pair k: `terms[starts[k]..starts[k + 1]]`.
    starts: Vec<u32>,
    terms: Vec<Term>,
}

/// Bound on the translation a joint adds between its parent frame and its own frame beyond
/// `|X_PJ.translation|` (m): prismatic travel from the limits; infinite for planar and
/// free-flyer joints with unbounded translation.
fn travel_m(model: &Model, joint: JointId) -> f64 {
    let j = model.joint(joint);
    let lower = model.lower_limits().as_slice();
    let upper = model.upper_limits().as_slice();
    let coordinate_bound = |k: usize| lower[k].abs().max(upper[k].abs());
    match j.kind {
        JointKind::Revolute { .. } | JointKind::Continuous { .. } => 0.0,
        JointKind::Prismatic { .. } => match j.mimic {
            Some(m) => {
                let src = model.joint(m.joint);
                m.multiplier.abs() * coordinate_bound(src.idx_q) + m.offset.abs()
            }
            None => coordinate_bound(j.idx_q),
        },
        JointKind::Planar => coordinate_bound(j.idx_q).hypot(coordinate_bound(j.idx_q + 1)),
        JointKind::FreeFlyer => (0..3)
            .map(|k| coordinate_bound(j.idx_q + k).powi(2))
            .sum::<f64>()
            .sqrt(),
        #[allow(unreachable_patterns)]
        _ => f64::INFINITY,
    }
}

impl MotionBounds {
    /// Precomputes the chain terms of every pair of `pairs`.
    pub fn new(
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
    ) -> Result<MotionBounds, ValidationError> {
        let n = geometry.len();
        if pairs.pairs().iter().any(|p| p.b.index() >= n) {
            return Err(ValidationError::PairsMismatch {
                pairs_geometries: pairs
                    .pairs()
                    .iter()
                    .map(|p| p.b.index() + 1)
                    .max()
                    .unwrap_or(0),
                model_geometries: n,
            });
        }
        // Chain of each geometry, from its own joint to the root: (joint, lever arm).
        // Walking up, `offset` is the position, in the current joint's frame, of a point
        // (the geometry origin, then the child joint's origin) around which every point of
        // the geometry lies within `radius`. A revolute joint's lever arm is measured to its
        // axis (rotation about the axis keeps the distance to it), any other joint's to its
        // origin.
        let mut chains: Vec<Vec<Term>> = Vec::with_capacity(n);
        for object in geometry.objects() {
            let mut chain = Vec::new();
            let t = object.X_JS.translation;
            let mut offset = nalgebra::Vector3::new(t.x, t.y, t.z);
            let mut radius = object.shape.radius_m;
            let mut joint = object.parent_joint;
            while let Some(j) = joint {
                let kind = model.joint(j).kind;
                let lever = match kind {
                    JointKind::Revolute { axis } | JointKind::Continuous { axis } => {
                        (offset - axis * axis.dot(&offset)).norm()
                    }
                    _ => offset.norm(),
                };
                chain.push(Term {
                    joint: j.index() as u32,
                    radius_m: lever + radius,
                });
                let parent = geometry.joint_parent(j);
                if parent.is_some() {
                    let travel = travel_m(model, j);
                    if !travel.is_finite() {
                        return Err(ValidationError::UnboundedLeverArm {
                            joint: model.joint(j).name.clone(),
                            geometry: object.name.clone(),
                            travel_m: travel,
                        });
                    }
                    // Radius about this joint's origin (prismatic travel included), then
                    // this joint's origin seen from its parent.
                    radius += offset.norm() + travel;
                    offset = model.joint(j).placement.translation;
                }
                joint = parent;
            }
            chains.push(chain);
        }
        let mut starts = Vec::with_capacity(pairs.len() + 1);
        let mut terms = Vec::new();
        starts.push(0);
        for pair in pairs.pairs() {
            let (ca, cb) = (&chains[pair.a.index()], &chains[pair.b.index()]);
            let in_chain = |c: &[Term], j: u32| c.iter().any(|t| t.joint == j);
            terms.extend(ca.iter().filter(|t| !in_chain(cb, t.joint)).copied());
            terms.extend(cb.iter().filter(|t| !in_chain(ca, t.joint)).copied());
            starts.push(terms.len() as u32);
        }
        Ok(MotionBounds { starts, terms })
    }

    /// These bounds for paths along which the frames of the joints of each pair of `rigid`
    /// (`None`: the world) keep their relative pose, as a held object's root and its
    /// gripper's joint do under a rigid grasp. Joints so joined, directly or through other
    /// pairs, move as one body: a pair of geometries hanging from such joints keeps its
    /// distance, gets no terms (rate 0) and is checked once per path.
    pub fn with_rigid_joints(
        self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        rigid: &[(Option<JointId>, Option<JointId>)],
    ) -> MotionBounds {
        if rigid.is_empty() {
            return self;
        }
        // Union-find over the joints, node 0 the world.
        let mut group: Vec<usize> = (0..=model.joints().len()).collect();
        fn root(group: &mut [usize], mut i: usize) -> usize {
            while group[i] != i {
                group[i] = group[group[i]];
                i = group[i];
            }
            i
        }
        let node = |j: Option<JointId>| j.map_or(0, |j| j.index() + 1);
        for &(a, b) in rigid {
            let (ra, rb) = (root(&mut group, node(a)), root(&mut group, node(b)));
            group[ra.max(rb)] = ra.min(rb);
        }
        let objects = geometry.objects();
        let mut starts = Vec::with_capacity(self.starts.len());
        let mut terms = Vec::with_capacity(self.terms.len());
        starts.push(0);
        for (k, pair) in pairs.pairs().iter().enumerate() {
            let ga = root(&mut group, node(objects[pair.a.index()].parent_joint));
            let gb = root(&mut group, node(objects[pair.b.index()].parent_joint));
            if ga != gb {
                let (s, e) = (self.starts[k] as usize, self.starts[k + 1] as usize);
                terms.extend_from_slice(&self.terms[s..e]);
            }
            starts.push(terms.len() as u32);
        }
        MotionBounds { starts, terms }
    }

    /// Upper bound on the rate of change of pair `pair`'s distance (m per unit t) for joint
    /// speed bounds `speeds` (one per model joint). 0 when nothing moves the pair apart.
    #[inline]
    pub fn pair_rate(&self, pair: usize, speeds: &[JointSpeed]) -> f64 {
        let (s, e) = (self.starts[pair] as usize, self.starts[pair + 1] as usize);
        self.terms[s..e]
            .iter()
            .map(|t| {
                let v = speeds[t.joint as usize];
                v.linear + v.angular * t.radius_m
            })
            .sum()
    }
}

/// Joint speed bounds from bounds on the absolute velocity coordinates `v_abs` (length nv,
/// per unit path parameter), written into `out` (one per model joint). Mimic joints get
/// `|multiplier|` times their source's speed.
pub fn joint_speeds(model: &Model, v_abs: &[f64], out: &mut [JointSpeed]) {
    for (joint, speed) in model.joints().iter().zip(out.iter_mut()) {
        let (iv, multiplier) = model.velocity_column(joint);
        let src_kind = multiplier.abs();
        *speed = match joint.kind {
            JointKind::Revolute { .. } | JointKind::Continuous { .. } => JointSpeed {
                linear: 0.0,
                angular: src_kind * v_abs[iv].abs(),
            },
            JointKind::Prismatic { .. } => JointSpeed {
                linear: src_kind * v_abs[iv].abs(),
                angular: 0.0,
            },
            JointKind::Planar => JointSpeed {
                linear: v_abs[iv].hypot(v_abs[iv + 1]),
                angular: v_abs[iv + 2].abs(),
            },
            JointKind::FreeFlyer => {
                let norm = |k: usize| {
                    (v_abs[iv + k].powi(2) + v_abs[iv + k + 1].powi(2) + v_abs[iv + k + 2].powi(2))
                        .sqrt()
                };
                JointSpeed {
                    linear: norm(0),
                    angular: norm(3),
                }
            }
            #[allow(unreachable_patterns)]
            _ => JointSpeed {
                linear: f64::INFINITY,
                angular: f64::INFINITY,
            },
        };
    }
}
