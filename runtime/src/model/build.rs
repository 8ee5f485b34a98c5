//! [`Model::build`]: the URDF (and SRDF) builder of the system model. (Longer than most
//! files: the tree walk, its number checks and the SRDF application are one builder.)
//!
//! Each body's URDF is parsed with urdf-rs and walked depth first from its root link, the
//! child joints of a link in increasing name order (Pinocchio's order). Fixed joints are
//! merged: their child link becomes a frame of the parent joint and its inertia is added to
//! the parent joint's body. The root link is attached to the world by the body's
//! [`RootJoint`] placed at `base_pose`. URDF `floating` joints become free-flyers, `planar`
//! joints (plane normal z only) planar joints; `spherical` joints are refused.
//! Velocity or effort limits given as 0 (or absent) are taken as unknown (`+∞`).
//! Mesh file names are resolved with the [`PackageResolver`] (relative paths against the
//! URDF's directory) under the [`MeshPolicy`]. Finally the SRDF, if any, gives disabled
//! collision pairs and groups; names it uses that the URDF lacks are skipped with a
//! [`ModelWarning`].

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

use nalgebra::{DVector, Matrix3, Vector3};

use super::mesh_store::{MeshSource, MeshStore};
use super::urdf::UrdfRobot;
use super::xacro::is_xacro;
use super::{
    parse_srdf, Body, BodyCollision, BodyDescription, BodyId, Frame, FrameId, FrameKind, Geometry,
    GeometryShape, Inertia, Joint, JointGroup, JointId, JointKind, MeshCollision, Mimic, Model,
    ModelError, ModelWarning, PackageResolver, RootJoint, Srdf, SystemDescription, UrdfSource,
};
use crate::math::{Pose, Se3};

/// What to do with a mesh whose file cannot be found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MeshPolicy {
    /// The mesh URI must resolve and the file must exist; otherwise building fails.
    #[default]
    Require,
    /// Keep the description: a resolvable URI gives its path (existing or not), an
    /// unresolvable one is kept as written in [`GeometryShape::Mesh::path`]. For tools that
    /// only need kinematics (and tests on models whose meshes are not shipped).
    Describe,
}

/// Options of [`Model::build_with_options`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct BuildOptions {
    /// Mesh resolution policy.
    pub mesh_policy: MeshPolicy,
}

impl Model {
    /// Builds the model of `system` with [`BuildOptions::default`] (meshes required).
    pub fn build(
        system: &SystemDescription,
        resolver: &PackageResolver,
    ) -> Result<Model, ModelError> {
        Model::build_with_options(system, resolver, &BuildOptions::default())
    }

    /// Builds the model of `system`.
    pub fn build_with_options(
        system: &SystemDescription,
        resolver: &PackageResolver,
        options: &BuildOptions,
    ) -> Result<Model, ModelError> {
        Model::build_with_meshes(system, resolver, options, &MeshStore::new())
    }

    /// Builds the model of `system`, taking the meshes `meshes` knows from it (embedded
    /// bytes or resolved files) and the others through `resolver`. When `meshes` holds
    /// embedded bytes (an artifact), a visual mesh that resolves nowhere is kept as written
    /// (artifacts embed only the collision meshes).
    pub fn build_with_meshes(
        system: &SystemDescription,
        resolver: &PackageResolver,
        options: &BuildOptions,
        meshes: &MeshStore,
    ) -> Result<Model, ModelError> {
        Model::build_from_parsed(system, resolver, options, meshes, &HashMap::new())
    }

    /// [`Model::build_with_meshes`], with the URDFs of the bodies named in `parsed` already
    /// read (by [`super::urdf::read_urdf`], from the text their `urdf` source gives): those
    /// are neither read nor parsed again (the task compiler reads every URDF once).
    pub fn build_from_parsed(
        system: &SystemDescription,
        resolver: &PackageResolver,
        options: &BuildOptions,
        meshes: &MeshStore,
        parsed: &HashMap<String, UrdfRobot>,
    ) -> Result<Model, ModelError> {
        let mut b = Builder {
            resolver,
            options,
            meshes,
            joints: Vec::new(),
            frames: Vec::new(),
            bodies: Vec::new(),
            collision: Vec::new(),
            visual: Vec::new(),
            disabled: BTreeSet::new(),
            groups: Vec::new(),
            neutral: Vec::new(),
            lower: Vec::new(),
            upper: Vec::new(),
            velocity: Vec::new(),
            effort: Vec::new(),
            frame_names: HashMap::new(),
            joint_names: HashMap::new(),
            warnings: Vec::new(),
        };
        for (k, desc) in system.bodies.iter().enumerate() {
            if system.bodies[..k].iter().any(|o| o.name == desc.name) {
                return Err(ModelError::DuplicateName {
                    name: desc.name.clone(),
                });
            }
            b.add_body(BodyId::new(k), desc, parsed.get(&desc.name))?;
        }
        let total_mass = b.joints.iter().map(|j| j.inertia.mass).sum::<f64>();
        Ok(Model {
            nq: b.neutral.len(),
            nv: b.velocity.len(),
            neutral: DVector::from_vec(b.neutral),
            lower_limits: DVector::from_vec(b.lower),
            upper_limits: DVector::from_vec(b.upper),
            velocity_limits: DVector::from_vec(b.velocity),
            effort_limits: DVector::from_vec(b.effort),
            joints: b.joints,
            frames: b.frames,
            bodies: b.bodies,
            collision_geometries: b.collision,
            visual_geometries: b.visual,
            disabled_collision_pairs: b.disabled.into_iter().collect(),
            groups: b.groups,
            frame_names: b.frame_names,
            joint_names: b.joint_names,
            total_mass,
            warnings: b.warnings,
        })
    }
}

struct Builder<'a> {
    resolver: &'a PackageResolver,
    options: &'a BuildOptions,
    meshes: &'a MeshStore,
    joints: Vec<Joint>,
    frames: Vec<Frame>,
    bodies: Vec<Body>,
    collision: Vec<Geometry>,
    visual: Vec<Geometry>,
    disabled: BTreeSet<(FrameId, FrameId)>,
    groups: Vec<JointGroup>,
    neutral: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    velocity: Vec<f64>,
    effort: Vec<f64>,
    frame_names: HashMap<String, FrameId>,
    joint_names: HashMap<String, JointId>,
    warnings: Vec<ModelWarning>,
}

/// Limits and mimic tag of a joint, before q/v offsets are assigned.
struct Pending {
    lower: Vec<f64>,
    upper: Vec<f64>,
    velocity: f64,
    effort: f64,
    mimic: Option<urdf_rs::Mimic>,
}

/// Bounds of a free-flyer's coordinates (x y z qx qy qz qw): the translation unbounded
/// unless the body gives translation bounds, the quaternion's components in [-1, 1].
const FREE_FLYER_LOWER: [f64; 7] = [
    f64::NEG_INFINITY,
    f64::NEG_INFINITY,
    f64::NEG_INFINITY,
    -1.0,
    -1.0,
    -1.0,
    -1.0,
];
/// See [`FREE_FLYER_LOWER`].
const FREE_FLYER_UPPER: [f64; 7] = [
    f64::INFINITY,
    f64::INFINITY,
    f64::INFINITY,
    1.0,
    1.0,
    1.0,
    1.0,
];

/// One step of the tree walk: a link to add, or a joint from a link to its child.
enum Step {
    /// Add link `li` under `parent` at `x_jl`; `from_joint` is the joint it is the child of.
    Link {
        li: usize,
        parent: Option<JointId>,
        x_jl: Se3,
        from_joint: Option<JointId>,
    },
    /// Add URDF joint `ci`, whose parent link is placed `x_jl` in `parent`.
    Joint {
        ci: usize,
        parent: Option<JointId>,
        x_jl: Se3,
    },
}

/// The state of one body's tree walk.
struct Walk<'u> {
    body: BodyId,
    body_name: &'u str,
    robot: &'u urdf_rs::Robot,
    children: Vec<Vec<usize>>,
    link_index: HashMap<&'u str, usize>,
    base_dir: Option<PathBuf>,
    pending: Vec<Pending>,
    /// Local URDF joint name -> its joint (None for a fixed joint).
    local_joints: HashMap<String, Option<JointId>>,
    mass: f64,
    /// How the body's meshes become collision shapes.
    collision: &'u BodyCollision,
}

fn valid_pose(pose: &Pose, name: &str) -> Result<Se3, ModelError> {
    let n2: f64 = pose.quat_xyzw.iter().map(|c| c * c).sum();
    if !(n2 > 1e-12 && n2.is_finite()) || pose.xyz.iter().any(|c| !c.is_finite()) {
        return Err(ModelError::InvalidPlacement {
            name: name.to_owned(),
        });
    }
    Ok(Se3::from_pose(pose))
}

/// The numbers of a URDF pose, checked finite.
fn checked_pose(p: &urdf_rs::Pose, body: &str, element: &str) -> Result<Se3, ModelError> {
    check_finite(p.xyz.0.iter().chain(p.rpy.0.iter()), body, || {
        format!("{element} origin")
    })?;
    Ok(urdf_pose(p))
}

/// An error naming `element` unless every value is finite.
fn check_finite<'a>(
    values: impl IntoIterator<Item = &'a f64>,
    body: &str,
    element: impl FnOnce() -> String,
) -> Result<(), ModelError> {
    if values.into_iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    Err(ModelError::InvalidNumber {
        body: body.to_owned(),
        element: element(),
        reason: "not finite",
    })
}

/// An error naming `element` unless every value is finite and >= 0.
fn check_size<'a>(
    values: impl IntoIterator<Item = &'a f64> + Clone,
    body: &str,
    element: impl Fn() -> String,
) -> Result<(), ModelError> {
    check_finite(values.clone(), body, &element)?;
    if values.into_iter().all(|&v| v >= 0.0) {
        return Ok(());
    }
    Err(ModelError::InvalidNumber {
        body: body.to_owned(),
        element: element(),
        reason: "negative",
    })
}

fn urdf_pose(p: &urdf_rs::Pose) -> Se3 {
    Se3::from_rpy(p.rpy[0], p.rpy[1], p.rpy[2], Vector3::from(p.xyz.0))
}

fn unknown_to_infinity(x: f64) -> f64 {
    if x > 0.0 {
        x
    } else {
        f64::INFINITY
    }
}

impl Builder<'_> {
    /// Reads and parses the URDF of `desc` (a xacro file is refused).
    fn read_body_urdf(desc: &BodyDescription) -> Result<UrdfRobot, ModelError> {
        let (text, origin) = match &desc.urdf {
            UrdfSource::File(path) => {
                if is_xacro(Some(path), "") {
                    return Err(ModelError::Xacro {
                        body: desc.name.clone(),
                        origin: path.display().to_string(),
                    });
                }
                let text = crate::files::read_text(path, crate::files::InputKind::Model)?;
                (text, path.display().to_string())
            }
            UrdfSource::Text(t) => (t.clone(), "inline text".to_owned()),
        };
        if is_xacro(None, &text) {
            return Err(ModelError::Xacro {
                body: desc.name.clone(),
                origin,
            });
        }
        super::urdf::read_urdf(&text).map_err(|source| ModelError::Urdf {
            body: desc.name.clone(),
            source,
        })
    }

    fn add_body(
        &mut self,
        body: BodyId,
        desc: &BodyDescription,
        parsed: Option<&UrdfRobot>,
    ) -> Result<(), ModelError> {
        let read;
        let robot = match parsed {
            Some(robot) => robot,
            None => {
                read = Self::read_body_urdf(desc)?;
                &read
            }
        };
        let base_dir = match &desc.urdf {
            UrdfSource::File(path) => path.parent().map(Path::to_path_buf),
            UrdfSource::Text(_) => None,
        };
        let base_pose = valid_pose(&desc.base_pose, &format!("{}/base_pose", desc.name))?;

        let link_index: HashMap<&str, usize> = robot
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let mut parent_joint_of: HashMap<usize, usize> = HashMap::new();
        let mut children = vec![Vec::new(); robot.links.len()];
        for (ji, j) in robot.joints.iter().enumerate() {
            let lookup = |link: &str| {
                link_index
                    .get(link)
                    .copied()
                    .ok_or_else(|| ModelError::UnknownLink {
                        body: desc.name.clone(),
                        link: link.to_owned(),
                        referenced_by: format!("joint `{}`", j.name),
                    })
            };
            let parent = lookup(&j.parent.link)?;
            let child = lookup(&j.child.link)?;
            if let Some(&first) = parent_joint_of.get(&child) {
                return Err(ModelError::LinkWithTwoParents {
                    body: desc.name.clone(),
                    link: j.child.link.clone(),
                    first: robot.joints[first].name.clone(),
                    second: j.name.clone(),
                });
            }
            parent_joint_of.insert(child, ji);
            children[parent].push(ji);
        }
        for c in &mut children {
            c.sort_by(|&a, &b| robot.joints[a].name.cmp(&robot.joints[b].name));
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|i| !parent_joint_of.contains_key(i))
            .collect();
        if roots.len() != 1 {
            return Err(ModelError::RootLinks {
                body: desc.name.clone(),
                roots: roots.iter().map(|&i| robot.links[i].name.clone()).collect(),
            });
        }

        let first_joint = self.joints.len();
        let first_frame = self.frames.len();
        let q_start = self.neutral.len();
        let v_start = self.velocity.len();
        let mut walk = Walk {
            body,
            body_name: &desc.name,
            robot,
            children,
            link_index,
            base_dir,
            pending: Vec::new(),
            local_joints: HashMap::new(),
            mass: 0.0,
            collision: &desc.collision,
        };

        let root_kind = match desc.root_joint {
            RootJoint::Fixed => None,
            RootJoint::Freeflyer => Some(JointKind::FreeFlyer),
            RootJoint::Planar => Some(JointKind::Planar),
        };
        let (root_joint, root_placement) = match root_kind {
            None => (None, base_pose),
            Some(kind) => {
                let b = desc.translation_bounds;
                let (lower, upper) = match kind {
                    JointKind::FreeFlyer => {
                        let mut lo = FREE_FLYER_LOWER.to_vec();
                        let mut hi = FREE_FLYER_UPPER.to_vec();
                        if let Some(b) = b {
                            for k in 0..3 {
                                lo[k] = b[k][0];
                                hi[k] = b[k][1];
                            }
                        }
                        (lo, hi)
                    }
                    _ => {
                        let mut lo = vec![f64::NEG_INFINITY, f64::NEG_INFINITY, -1.0, -1.0];
                        let mut hi = vec![f64::INFINITY, f64::INFINITY, 1.0, 1.0];
                        if let Some(b) = b {
                            for k in 0..2 {
                                lo[k] = b[k][0];
                                hi[k] = b[k][1];
                            }
                        }
                        (lo, hi)
                    }
                };
                let name = format!("{}/root_joint", desc.name);
                for k in 0..lower.len() {
                    if lower[k] > upper[k] || lower[k].is_nan() || upper[k].is_nan() {
                        return Err(ModelError::InvalidLimits {
                            joint: name,
                            lower: lower[k],
                            upper: upper[k],
                        });
                    }
                }
                let id = self.push_joint(
                    &mut walk,
                    name,
                    kind,
                    None,
                    base_pose,
                    Pending {
                        lower,
                        upper,
                        velocity: f64::INFINITY,
                        effort: f64::INFINITY,
                        mimic: None,
                    },
                )?;
                (Some(id), Se3::identity())
            }
        };
        let frames_before = self.frames.len();
        let root_link = self.visit(&mut walk, roots[0], root_joint, root_placement)?;
        if let Some(j) = root_joint {
            self.joints[j.index()].child_link = root_link;
        }
        if self.frames.len() - frames_before < robot.links.len() {
            // Every frame of this body is named `<body>/<link>`.
            let reached: BTreeSet<&str> = self.frames[frames_before..]
                .iter()
                .map(|f| &f.name[desc.name.len() + 1..])
                .collect();
            return Err(ModelError::JointCycle {
                body: desc.name.clone(),
                links: robot
                    .links
                    .iter()
                    .map(|l| l.name.clone())
                    .filter(|n| !reached.contains(n.as_str()))
                    .collect(),
            });
        }
        self.resolve_joints(&mut walk, first_joint)?;

        // Extra frames.
        for extra in &desc.extra_frames {
            let link_name = format!("{}/{}", desc.name, extra.link);
            let link = self
                .frame_names
                .get(&link_name)
                .copied()
                .filter(|f| {
                    self.frames[f.index()].kind == FrameKind::Link
                        && self.frames[f.index()].body == body
                })
                .ok_or_else(|| ModelError::UnknownLink {
                    body: desc.name.clone(),
                    link: extra.link.clone(),
                    referenced_by: format!("extra frame `{}`", extra.name),
                })?;
            let name = format!("{}/{}", desc.name, extra.name);
            let x_lf = valid_pose(&extra.placement, &name)?;
            let lf = &self.frames[link.index()];
            let frame = Frame {
                name,
                kind: FrameKind::Extra,
                parent_joint: lf.parent_joint,
                placement: lf.placement * x_lf,
                link,
                body,
            };
            self.push_frame(frame)?;
        }

        let srdf = match &desc.srdf {
            Some(text) => Some(parse_srdf(text)?),
            None => None,
        };
        if let Some(srdf) = &srdf {
            self.apply_srdf(&walk, srdf);
        }

        let mass = walk.mass;
        self.bodies.push(Body {
            name: desc.name.clone(),
            root_joint,
            joints: first_joint..self.joints.len(),
            frames: first_frame..self.frames.len(),
            q_range: q_start..self.neutral.len(),
            v_range: v_start..self.velocity.len(),
            root_link,
            base_pose,
            mass,
            srdf,
        });
        Ok(())
    }

    fn push_frame(&mut self, frame: Frame) -> Result<FrameId, ModelError> {
        let id = FrameId::new(self.frames.len());
        if self.frame_names.insert(frame.name.clone(), id).is_some() {
            return Err(ModelError::DuplicateName { name: frame.name });
        }
        self.frames.push(frame);
        Ok(id)
    }

    fn push_joint(
        &mut self,
        walk: &mut Walk,
        name: String,
        kind: JointKind,
        parent: Option<JointId>,
        placement: Se3,
        pending: Pending,
    ) -> Result<JointId, ModelError> {
        let id = JointId::new(self.joints.len());
        if self.joint_names.insert(name.clone(), id).is_some() {
            return Err(ModelError::DuplicateName { name });
        }
        self.joints.push(Joint {
            name,
            kind,
            parent,
            body: walk.body,
            placement,
            idx_q: 0,
            nq: kind.space().nq(),
            idx_v: 0,
            nv: kind.space().nv(),
            mimic: None,
            inertia: Inertia::zero(),
            // Set by `visit` when the child link frame exists.
            child_link: FrameId::new(0),
        });
        walk.pending.push(pending);
        Ok(id)
    }

    /// Adds the subtree of link `li` (placed `x_jl` in `parent`): every link's frame,
    /// inertia and geometries, every joint, depth first, the child joints of a link in the
    /// order of `walk.children`. Returns the frame of `li`. The walk keeps its own stack (a
    /// chain of thousands of links must not overflow the thread's stack).
    fn visit(
        &mut self,
        walk: &mut Walk,
        li: usize,
        parent: Option<JointId>,
        x_jl: Se3,
    ) -> Result<FrameId, ModelError> {
        let robot = walk.robot;
        let first_frame = FrameId::new(self.frames.len());
        let mut stack = vec![Step::Link {
            li,
            parent,
            x_jl,
            from_joint: None,
        }];
        while let Some(step) = stack.pop() {
            match step {
                Step::Link {
                    li,
                    parent,
                    x_jl,
                    from_joint,
                } => {
                    let frame = self.add_link(walk, li, parent, x_jl)?;
                    if let Some(j) = from_joint {
                        self.joints[j.index()].child_link = frame;
                    }
                    // Reversed: the first child joint is popped (walked) first.
                    for &ci in walk.children[li].iter().rev() {
                        stack.push(Step::Joint { ci, parent, x_jl });
                    }
                }
                Step::Joint { ci, parent, x_jl } => {
                    let uj = &robot.joints[ci];
                    let child = walk.link_index[uj.child.link.as_str()];
                    let body_name = walk.body_name;
                    let element = || format!("joint `{}`", uj.name);
                    let x = x_jl * checked_pose(&uj.origin, body_name, &element())?;
                    if matches!(
                        uj.joint_type,
                        urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
                    ) {
                        check_finite([&uj.limit.lower, &uj.limit.upper], body_name, || {
                            format!("{} limit", element())
                        })?;
                    }
                    let jname = format!("{body_name}/{}", uj.name);
                    let axis = || {
                        let a = Vector3::from(uj.axis.xyz.0);
                        let n = a.norm();
                        if n > 1e-12 && n.is_finite() {
                            Ok(a / n)
                        } else {
                            Err(ModelError::ZeroAxis {
                                body: body_name.to_owned(),
                                joint: uj.name.clone(),
                            })
                        }
                    };
                    let lim = &uj.limit;
                    let scalar = |lower: f64, upper: f64| Pending {
                        lower: vec![lower],
                        upper: vec![upper],
                        velocity: unknown_to_infinity(lim.velocity),
                        effort: unknown_to_infinity(lim.effort),
                        mimic: uj.mimic.clone(),
                    };
                    let (kind, pending) = match uj.joint_type {
                        urdf_rs::JointType::Fixed => {
                            let _ = walk.local_joints.insert(uj.name.clone(), None);
                            stack.push(Step::Link {
                                li: child,
                                parent,
                                x_jl: x,
                                from_joint: None,
                            });
                            continue;
                        }
                        urdf_rs::JointType::Revolute => (
                            JointKind::Revolute { axis: axis()? },
                            scalar(lim.lower, lim.upper),
                        ),
                        urdf_rs::JointType::Continuous => (
                            JointKind::Continuous { axis: axis()? },
                            scalar(f64::NEG_INFINITY, f64::INFINITY),
                        ),
                        urdf_rs::JointType::Prismatic => (
                            JointKind::Prismatic { axis: axis()? },
                            scalar(lim.lower, lim.upper),
                        ),
                        urdf_rs::JointType::Floating => (
                            JointKind::FreeFlyer,
                            Pending {
                                lower: FREE_FLYER_LOWER.to_vec(),
                                upper: FREE_FLYER_UPPER.to_vec(),
                                velocity: f64::INFINITY,
                                effort: f64::INFINITY,
                                mimic: None,
                            },
                        ),
                        urdf_rs::JointType::Planar => {
                            let a = axis()?;
                            if (a - Vector3::z()).norm() > 1e-9 {
                                return Err(ModelError::UnsupportedJoint {
                                body: body_name.to_owned(),
                                joint: uj.name.clone(),
                                kind: "planar".to_owned(),
                                hint: "planar joints must have axis 0 0 1; rotate the joint origin instead",
                            });
                            }
                            (
                                JointKind::Planar,
                                Pending {
                                    lower: vec![f64::NEG_INFINITY, f64::NEG_INFINITY, -1.0, -1.0],
                                    upper: vec![f64::INFINITY, f64::INFINITY, 1.0, 1.0],
                                    velocity: f64::INFINITY,
                                    effort: f64::INFINITY,
                                    mimic: None,
                                },
                            )
                        }
                        urdf_rs::JointType::Spherical => {
                            return Err(ModelError::UnsupportedJoint {
                                body: body_name.to_owned(),
                                joint: uj.name.clone(),
                                kind: "spherical".to_owned(),
                                hint: "use three revolute joints",
                            })
                        }
                    };
                    if pending.lower[0] > pending.upper[0] {
                        return Err(ModelError::InvalidLimits {
                            joint: jname,
                            lower: pending.lower[0],
                            upper: pending.upper[0],
                        });
                    }
                    let id = self.push_joint(walk, jname, kind, parent, x, pending)?;
                    let _ = walk.local_joints.insert(uj.name.clone(), Some(id));
                    stack.push(Step::Link {
                        li: child,
                        parent: Some(id),
                        x_jl: Se3::identity(),
                        from_joint: Some(id),
                    });
                }
            }
        }
        Ok(first_frame)
    }

    /// Adds the frame of link `li` (placed `x_jl` in `parent`), its inertia (merged into
    /// the parent joint's body) and its geometries. Returns the link's frame.
    fn add_link(
        &mut self,
        walk: &mut Walk,
        li: usize,
        parent: Option<JointId>,
        x_jl: Se3,
    ) -> Result<FrameId, ModelError> {
        let link = &walk.robot.links[li];
        let name = format!("{}/{}", walk.body_name, link.name);
        let frame_id = FrameId::new(self.frames.len());
        self.push_frame(Frame {
            name: name.clone(),
            kind: FrameKind::Link,
            parent_joint: parent,
            placement: x_jl,
            link: frame_id,
            body: walk.body,
        })?;

        let inertial = &link.inertial;
        let i = &inertial.inertia;
        let body_name = walk.body_name;
        let element = format!("link `{}`", link.name);
        let r = checked_pose(&inertial.origin, body_name, &format!("{element} inertial"))?;
        check_size([&inertial.mass.value], body_name, || {
            format!("{element} mass")
        })?;
        check_finite(
            [&i.ixx, &i.ixy, &i.ixz, &i.iyy, &i.iyz, &i.izz],
            body_name,
            || format!("{element} inertia"),
        )?;
        let local = Inertia {
            mass: inertial.mass.value,
            com: Vector3::zeros(),
            rotational: Matrix3::new(
                i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
            ),
        }
        .transformed(&r);
        walk.mass += local.mass;
        if let Some(j) = parent {
            let joint = &mut self.joints[j.index()];
            joint.inertia = joint.inertia.merged(&local.transformed(&x_jl));
        }

        let mesh_collision = MeshCollision {
            model: walk.collision.model_of(&link.name),
            decomposition: walk.collision.decomposition,
        };
        for (k, c) in link.collision.iter().enumerate() {
            let mut g = self.geometry(walk, &name, frame_id, k, &c.origin, &c.geometry, false)?;
            g.mesh_collision = mesh_collision;
            self.collision.push(g);
        }
        for (k, v) in link.visual.iter().enumerate() {
            let g = self.geometry(walk, &name, frame_id, k, &v.origin, &v.geometry, true)?;
            self.visual.push(g);
        }
        Ok(frame_id)
    }

    #[allow(clippy::too_many_arguments)]
    fn geometry(
        &self,
        walk: &Walk,
        link_name: &str,
        frame: FrameId,
        k: usize,
        origin: &urdf_rs::Pose,
        geometry: &urdf_rs::Geometry,
        visual: bool,
    ) -> Result<Geometry, ModelError> {
        let body = walk.body_name;
        let element = || format!("link `{link_name}` geometry {k}");
        let placement = checked_pose(origin, body, &element())?;
        let size = || format!("{} size", element());
        match geometry {
            urdf_rs::Geometry::Box { size: s } => check_size(s.0.iter(), body, size)?,
            urdf_rs::Geometry::Cylinder { radius, length }
            | urdf_rs::Geometry::Capsule { radius, length } => {
                check_size([radius, length], body, size)?
            }
            urdf_rs::Geometry::Sphere { radius } => check_size([radius], body, size)?,
            urdf_rs::Geometry::Mesh { scale, .. } => {
                if let Some(s) = scale {
                    check_finite(s.0.iter(), body, size)?;
                }
            }
        }
        let shape = match geometry {
            urdf_rs::Geometry::Box { size } => GeometryShape::Box {
                half_extents: [0.5 * size[0], 0.5 * size[1], 0.5 * size[2]],
            },
            urdf_rs::Geometry::Cylinder { radius, length } => GeometryShape::Cylinder {
                radius: *radius,
                half_length: 0.5 * length,
            },
            urdf_rs::Geometry::Capsule { radius, length } => GeometryShape::Capsule {
                radius: *radius,
                half_length: 0.5 * length,
            },
            urdf_rs::Geometry::Sphere { radius } => GeometryShape::Sphere { radius: *radius },
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = scale.map(|s| s.0).unwrap_or([1.0, 1.0, 1.0]);
                match self.meshes.get(walk.body_name, filename) {
                    Some(MeshSource::Bytes(data)) => GeometryShape::EmbeddedMesh {
                        uri: filename.clone(),
                        data: data.clone(),
                        scale,
                    },
                    Some(MeshSource::File(path)) => GeometryShape::Mesh {
                        path: path.clone(),
                        scale,
                    },
                    None => GeometryShape::Mesh {
                        path: self.mesh_path(walk, link_name, filename, visual)?,
                        scale,
                    },
                }
            }
        };
        Ok(Geometry {
            name: format!("{link_name}/{k}"),
            frame,
            placement,
            shape,
            mesh_collision: MeshCollision::default(),
        })
    }

    /// The file of a mesh the model's bytes do not hold, resolved relative to the body's
    /// URDF directory; under [`MeshPolicy::Describe`] (or for a visual when bytes were
    /// given) an unresolved URI is kept as it is written.
    fn mesh_path(
        &self,
        walk: &Walk,
        link_name: &str,
        filename: &str,
        visual: bool,
    ) -> Result<PathBuf, ModelError> {
        let resolved = self
            .resolver
            .resolve_relative_to(filename, walk.base_dir.as_deref());
        let policy = if visual && self.meshes.has_bytes() {
            MeshPolicy::Describe
        } else {
            self.options.mesh_policy
        };
        match (policy, resolved) {
            (MeshPolicy::Require, Err(e)) => Err(e),
            (MeshPolicy::Require, Ok(p)) if !p.is_file() => Err(ModelError::MissingMesh {
                uri: filename.to_owned(),
                link: link_name.to_owned(),
                path: p,
            }),
            (_, Ok(p)) => Ok(p),
            (MeshPolicy::Describe, Err(_)) => Ok(PathBuf::from(filename)),
        }
    }

    /// Resolves mimic tags, then assigns q/v offsets, limits and neutral values of the
    /// joints of the body that starts at joint `first`.
    fn resolve_joints(&mut self, walk: &mut Walk, first: usize) -> Result<(), ModelError> {
        for k in 0..walk.pending.len() {
            let Some(m) = walk.pending[k].mimic.clone() else {
                continue;
            };
            let ji = first + k;
            let local = |name: &str| name.rsplit_once('/').map_or(name, |x| x.1).to_owned();
            let jname = local(&self.joints[ji].name);
            let target = walk.local_joints.get(&m.joint).copied().ok_or_else(|| {
                ModelError::UnknownMimickedJoint {
                    body: walk.body_name.to_owned(),
                    joint: jname.clone(),
                    mimicked: m.joint.clone(),
                }
            })?;
            let invalid = || ModelError::InvalidMimic {
                body: walk.body_name.to_owned(),
                joint: jname.clone(),
                mimicked: m.joint.clone(),
            };
            let target = target.ok_or_else(invalid)?;
            let t = target.index() - first;
            if walk.pending[t].mimic.is_some()
                || !self.joints[target.index()].kind.is_scalar()
                || !self.joints[ji].kind.is_scalar()
            {
                return Err(invalid());
            }
            let joint = &mut self.joints[ji];
            joint.mimic = Some(Mimic {
                joint: target,
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            });
            joint.nq = 0;
            joint.nv = 0;
        }
        for (k, p) in walk.pending.iter().enumerate() {
            let joint = &mut self.joints[first + k];
            joint.idx_q = self.neutral.len();
            joint.idx_v = self.velocity.len();
            if joint.mimic.is_some() {
                continue;
            }
            let space = joint.kind.space();
            let mut n = [0.0; crate::math::MAX_JOINT_NQ];
            space.neutral(&mut n);
            self.neutral.extend_from_slice(&n[..space.nq()]);
            self.lower.extend_from_slice(&p.lower);
            self.upper.extend_from_slice(&p.upper);
            for _ in 0..space.nv() {
                self.velocity.push(p.velocity);
                self.effort.push(p.effort);
            }
        }
        Ok(())
    }

    fn apply_srdf(&mut self, walk: &Walk, srdf: &Srdf) {
        let body = walk.body_name;
        let link_frame =
            |b: &Builder, link: &str| b.frame_names.get(&format!("{body}/{link}")).copied();
        for dc in &srdf.disabled_collisions {
            let a = link_frame(self, &dc.link1);
            let c = link_frame(self, &dc.link2);
            match (a, c) {
                (Some(a), Some(c)) => {
                    let _ = self.disabled.insert(if a <= c { (a, c) } else { (c, a) });
                }
                _ => {
                    let missing = if a.is_none() { &dc.link1 } else { &dc.link2 };
                    self.warnings.push(ModelWarning::SrdfUnknownName {
                        body: body.to_owned(),
                        name: missing.clone(),
                        element: "disable_collisions",
                        line: dc.position.line,
                    });
                }
            }
        }
        for g in &srdf.groups {
            let mut joints = BTreeSet::new();
            self.collect_group(walk, srdf, g, &mut joints, 0);
            self.groups.push(JointGroup {
                name: format!("{body}/{}", g.name),
                joints: joints.into_iter().collect(),
            });
        }
    }

    fn collect_group(
        &mut self,
        walk: &Walk,
        srdf: &Srdf,
        g: &super::SrdfGroup,
        out: &mut BTreeSet<JointId>,
        depth: usize,
    ) {
        let body = walk.body_name;
        let line = g.position.line;
        let warn = |w: &mut Vec<ModelWarning>, name: &str| {
            w.push(ModelWarning::SrdfUnknownName {
                body: body.to_owned(),
                name: name.to_owned(),
                element: "group",
                line,
            })
        };
        for j in &g.joints {
            match walk.local_joints.get(j) {
                Some(Some(id)) => {
                    let _ = out.insert(*id);
                }
                Some(None) => {}
                None => warn(&mut self.warnings, j),
            }
        }
        let link_joint = |b: &Builder, link: &str| {
            b.frame_names
                .get(&format!("{body}/{link}"))
                .map(|f| b.frames[f.index()].parent_joint)
        };
        for l in &g.links {
            match link_joint(self, l) {
                Some(Some(j))
                    if self.joints[j.index()].child_link
                        == self.frame_names[&format!("{body}/{l}")] =>
                {
                    let _ = out.insert(j);
                }
                Some(_) => {}
                None => warn(&mut self.warnings, l),
            }
        }
        for c in &g.chains {
            let (Some(base), Some(tip)) = (
                link_joint(self, &c.base_link),
                link_joint(self, &c.tip_link),
            ) else {
                warn(
                    &mut self.warnings,
                    &format!("{} .. {}", c.base_link, c.tip_link),
                );
                continue;
            };
            let mut j = tip;
            while let Some(id) = j {
                if Some(id) == base {
                    break;
                }
                let _ = out.insert(id);
                j = self.joints[id.index()].parent;
            }
        }
        if depth < 16 {
            for s in &g.subgroups {
                match srdf.groups.iter().find(|x| &x.name == s) {
                    Some(sub) => self.collect_group(walk, srdf, sub, out, depth + 1),
                    None => warn(&mut self.warnings, s),
                }
            }
        }
    }
}
