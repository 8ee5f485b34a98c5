//! The bodies of a task — robots, objects, environment — read with their models (URDF,
//! SRDF, xacro expansion), their base poses, translation bounds and collision settings;
//! then, once everything else is checked, the system they make built the way `plan` and
//! `run` build it (model and collision geometry), so that a task the runtime would refuse
//! is refused here, with the body's place in the file.
//!
//! Names are unique across the three sections; a body whose URDF cannot be read keeps
//! `urdf: None` and is skipped by the link and joint checks (its own error is reported).

use std::collections::HashMap;
use std::path::PathBuf;

use agimus_runtime::geometry::{newell_normal, GeometryError, GeometryModel};
use agimus_runtime::math::Pose;
use agimus_runtime::model::urdf::{read_urdf, UrdfRobot};
use agimus_runtime::model::{
    BodyCollision, BodyDescription, BuildOptions, ExtraFrame, Model, ModelError, RootJoint,
    SystemDescription, UrdfSource,
};

use super::checker::{error_chain, valid, Checker};
use super::srdf_pairs;
use crate::ir::{BalanceIr, ContactIr, MeshIr};
use crate::spec::diagnostic::{Code, Diagnostic};
use crate::spec::models::{read_srdf, SrdfInfo, UrdfInfo};
use crate::spec::path::DocPath;
use crate::spec::task_file::{
    CollisionSpec, EnvironmentSpec, ObjectSpec, PoseSpec, RobotSpec, TaskFile,
};
use crate::spec::tolerant::Tolerant;

/// The kind of a body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum BodyKind {
    Robot,
    Object,
    Environment,
}

/// A body with what was read of its models.
pub(super) struct Body<'t> {
    pub(super) name: String,
    pub(super) kind: BodyKind,
    pub(super) path: DocPath,
    pub(super) root_joint: RootJoint,
    pub(super) base_pose: Pose,
    pub(super) translation_bounds: Option<[[f64; 2]; 3]>,
    pub(super) urdf_path: Option<PathBuf>,
    /// The URDF text to use instead of the file's (xacro output, `<mimic>` tags dropped).
    pub(super) urdf_text: Option<String>,
    /// `None` when the URDF could not be read (the error is reported).
    pub(super) urdf: Option<UrdfInfo>,
    /// The URDF as read, handed to the model build so that it is not read twice.
    pub(super) urdf_robot: Option<UrdfRobot>,
    /// The SRDF file name as the task file writes it.
    pub(super) srdf_file: Option<&'t str>,
    pub(super) srdf_text: Option<String>,
    pub(super) srdf: Option<SrdfInfo>,
    pub(super) robot: Option<&'t RobotSpec>,
    pub(super) object: Option<&'t ObjectSpec>,
    pub(super) environment: Option<&'t EnvironmentSpec>,
    pub(super) extra_frames: Vec<ExtraFrame>,
    /// How its meshes become collision shapes.
    pub(super) collision: BodyCollision,
}

/// What the three sections write alike of a body.
struct BodySource<'t> {
    kind: BodyKind,
    urdf: &'t str,
    srdf: Option<&'t str>,
    root_joint: RootJoint,
    base_pose: Option<&'t PoseSpec>,
    translation_bounds: Option<[[f64; 2]; 3]>,
    collision: Option<&'t CollisionSpec>,
    robot: Option<&'t RobotSpec>,
    object: Option<&'t ObjectSpec>,
    environment: Option<&'t EnvironmentSpec>,
}

/// The bodies of `file`, in order robots, objects, environment, each with its models
/// read; a body whose name is invalid or taken is reported and left out.
pub(super) fn read_bodies<'t>(c: &mut Checker<'_>, file: &'t TaskFile) -> Vec<Body<'t>> {
    let top = DocPath::root();
    let mut sources: Vec<(&'t str, DocPath, BodySource<'t>)> = Vec::new();
    let root = |j: &Option<Tolerant<RootJoint>>, default| {
        j.as_ref()
            .and_then(Tolerant::valid)
            .copied()
            .unwrap_or(default)
    };
    // The fields the three sections share, read off a robot, object or environment spec.
    macro_rules! source {
        ($kind:expr, $spec:expr, $default_root:expr) => {
            BodySource {
                kind: $kind,
                urdf: &$spec.urdf,
                srdf: $spec.srdf.as_deref(),
                root_joint: root(&$spec.root_joint, $default_root),
                base_pose: $spec.base_pose.as_ref(),
                translation_bounds: $spec.translation_bounds,
                collision: $spec.collision.as_ref().and_then(Tolerant::valid),
                robot: None,
                object: None,
                environment: None,
            }
        };
    }
    for (n, r) in valid(&file.robots).into_iter().flat_map(|m| m.iter()) {
        let source = BodySource {
            robot: Some(r),
            ..source!(BodyKind::Robot, r, RootJoint::Fixed)
        };
        sources.push((n, top.key("robots").key(n), source));
    }
    for (n, o) in valid(&file.objects).into_iter().flat_map(|m| m.iter()) {
        let source = BodySource {
            object: Some(o),
            ..source!(BodyKind::Object, o, RootJoint::Freeflyer)
        };
        sources.push((n, top.key("objects").key(n), source));
    }
    for (n, e) in valid(&file.environment).into_iter().flat_map(|m| m.iter()) {
        let source = BodySource {
            environment: Some(e),
            ..source!(BodyKind::Environment, e, RootJoint::Fixed)
        };
        sources.push((n, top.key("environment").key(n), source));
    }
    let mut bodies: Vec<Body<'t>> = Vec::new();
    let mut seen: Vec<(&str, DocPath)> = Vec::new();
    for (name, path, source) in sources {
        if name.is_empty() || name.contains('/') {
            c.report_key(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("body name `{name}` must be non-empty and contain no `/`"),
                )
                .with_label("invalid name"),
                &path,
            );
            continue;
        }
        if let Some((_, first)) = seen.iter().find(|(n, _)| *n == name) {
            let first = first.to_string();
            c.report_key(
                Diagnostic::error(
                    Code::DuplicateName,
                    format!("body name `{name}` is already used by `{first}`"),
                )
                .with_label("second body of this name")
                .with_help(
                    "robots, objects and environment bodies share one namespace; rename one",
                ),
                &path,
            );
            continue;
        }
        seen.push((name, path.clone()));
        bodies.push(load_body(c, name, path, source));
    }
    bodies
}

/// The balance of a robot body (its `balance.feet`, links of the body), if it has one.
pub(super) fn balance(c: &mut Checker<'_>, body: &Body<'_>) -> Option<BalanceIr> {
    let bal = body.robot.and_then(|r| r.balance.as_ref())?;
    let path = body.path.key("balance").key("feet");
    if bal.feet.is_empty() {
        c.report(
            Diagnostic::error(Code::InvalidValue, "balance needs at least one foot link")
                .with_label("no feet"),
            &path,
        );
    }
    let mut ok = true;
    for (i, f) in bal.feet.iter().enumerate() {
        ok &= c.check_link(body, f, &path.index(i), "balance foot");
    }
    (ok && !bal.feet.is_empty()).then(|| BalanceIr {
        robot: body.name.clone(),
        feet: bal
            .feet
            .iter()
            .map(|f| format!("{}/{f}", body.name))
            .collect(),
    })
}

/// A body and its models, read and checked.
fn load_body<'t>(
    c: &mut Checker<'_>,
    name: &str,
    path: DocPath,
    source: BodySource<'t>,
) -> Body<'t> {
    let BodySource {
        kind,
        urdf,
        srdf,
        root_joint,
        base_pose,
        translation_bounds,
        collision,
        robot,
        object,
        environment,
    } = source;
    let base_pose = c
        .pose(base_pose, &path.key("base_pose"))
        .unwrap_or_default();
    if let Some(tb) = translation_bounds {
        if tb
            .iter()
            .any(|[lo, hi]| !lo.is_finite() || !hi.is_finite() || lo > hi)
        {
            c.report(
                Diagnostic::error(
                    Code::InvalidValue,
                    "translation bounds must be finite [min, max] (m) with min <= max",
                )
                .with_label("empty or unbounded interval")
                .with_help(
                    "bound each axis by the workspace, e.g. [[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]]",
                ),
                &path.key("translation_bounds"),
            );
        }
        if root_joint == RootJoint::Fixed {
            c.report(
                Diagnostic::warning(
                    Code::InvalidValue,
                    format!(
                        "body `{name}` has a fixed root joint: its translation bounds are ignored"
                    ),
                )
                .with_label("ignored"),
                &path.key("translation_bounds"),
            );
        }
    }
    let mut body = Body {
        name: name.to_string(),
        kind,
        path: path.clone(),
        root_joint,
        base_pose,
        translation_bounds,
        urdf_path: None,
        urdf_text: None,
        urdf: None,
        urdf_robot: None,
        srdf_file: srdf,
        srdf_text: None,
        srdf: None,
        robot,
        object,
        environment,
        extra_frames: Vec::new(),
        collision: BodyCollision::default(),
    };
    let urdf_path = path.key("urdf");
    if let Some(model_file) = c.read_model_file(urdf, "URDF", &urdf_path) {
        match read_urdf(&model_file.text) {
            Ok(robot) => {
                body.urdf = Some(UrdfInfo::of(&robot));
                body.urdf_robot = Some(robot);
            }
            Err(e) => c.report(
                Diagnostic::error(
                    Code::InvalidUrdf,
                    format!("the URDF `{urdf}` cannot be read: {e}"),
                )
                .with_label("invalid URDF"),
                &urdf_path,
            ),
        }
        body.urdf_path = Some(model_file.path);
        if model_file.expanded {
            body.urdf_text = Some(model_file.text);
        }
    }
    if let Some(srdf) = srdf {
        let srdf_path = path.key("srdf");
        if let Some(model_file) = c.read_model_file(srdf, "SRDF", &srdf_path) {
            let text = model_file.text;
            match read_srdf(&text) {
                Ok(info) => {
                    srdf_pairs::check_link_names(c, &body, &info);
                    body.srdf = Some(info);
                }
                Err(e) => c.report(
                    Diagnostic::error(
                        Code::InvalidSrdf,
                        format!("the SRDF `{srdf}` cannot be read: {e}"),
                    )
                    .with_label("invalid SRDF"),
                    &srdf_path,
                ),
            }
            body.srdf_text = Some(text);
        }
    }
    if let Some(spec) = collision {
        body.collision = c.collision(&body, spec, &path.key("collision"));
    }
    body
}

/// The system the bodies make, built as `plan` and `run` build it: its model (one root
/// link per URDF, supported joints, meshes that exist, ...) and collision geometry
/// (meshes that load, shapes of positive size); `contacts` (of objects and environment)
/// must have their normal pointing out of their link, and a contact that lies off its link's
/// collision geometry (or cuts into it) by more than a millimetre is warned about. `None`
/// when an error was reported.
pub(super) fn build_system<'c>(
    c: &mut Checker<'_>,
    bodies: Vec<Body<'_>>,
    meshes: &[MeshIr],
    contacts: impl Iterator<Item = &'c ContactIr>,
) -> Option<(SystemDescription, GeometryModel)> {
    let contacts: Vec<&ContactIr> = contacts.collect();
    let seen_paths: Vec<(String, DocPath)> = bodies
        .iter()
        .map(|b| (b.name.clone(), b.path.clone()))
        .collect();
    let environment: Vec<String> = bodies
        .iter()
        .filter(|b| b.kind == BodyKind::Environment)
        .map(|b| b.name.clone())
        .collect();
    let contact_path = |contact: &ContactIr| {
        let local = contact.name.split_once('/').map_or("", |(_, n)| n);
        seen_paths
            .iter()
            .find(|(n, _)| *n == contact.owner)
            .map_or_else(DocPath::root, |(_, p)| {
                p.key("contacts").key(local).key("polygon")
            })
    };
    let mut parsed = HashMap::new();
    let system = SystemDescription {
        bodies: bodies
            .into_iter()
            .map(|mut b| {
                if let Some(robot) = b.urdf_robot.take() {
                    parsed.insert(b.name.clone(), robot);
                }
                b
            })
            .map(|b| BodyDescription {
                name: b.name,
                urdf: match b.urdf_text {
                    Some(text) => UrdfSource::Text(text),
                    None => UrdfSource::File(b.urdf_path.unwrap_or_default()),
                },
                srdf: b.srdf_text,
                root_joint: b.root_joint,
                base_pose: b.base_pose,
                extra_frames: b.extra_frames,
                translation_bounds: b.translation_bounds,
                collision: b.collision,
            })
            .collect(),
    };
    let urdf_of = |body: Option<&str>| {
        body.and_then(|b| seen_paths.iter().find(|(n, _)| *n == b))
            .map_or_else(DocPath::root, |(_, p)| p.key("urdf"))
    };
    let store = crate::ir::mesh_store_of(meshes);
    let model = match Model::build_from_parsed(
        &system,
        &c.resolver,
        &BuildOptions::default(),
        &store,
        &parsed,
    ) {
        Ok(model) => model,
        Err(e) => {
            let (code, body) = model_error_place(&e);
            c.report(
                Diagnostic::error(code, format!("the system model cannot be built: {e}"))
                    .with_label("while building this model"),
                &urdf_of(body),
            );
            return None;
        }
    };
    let geometry = match GeometryModel::build(&model) {
        Ok(geometry) => geometry,
        Err(e) => {
            let body = geometry_error_body(&e);
            c.report(
                Diagnostic::error(
                    Code::InvalidUrdf,
                    format!(
                        "the collision geometry cannot be built: {}",
                        error_chain(&e)
                    ),
                )
                .with_label("while building this model's collision geometry")
                .with_help("use STL, OBJ or DAE meshes that load, and shapes of positive size"),
                &urdf_of(body),
            );
            return None;
        }
    };
    for &contact in &contacts {
        if !normal_points_into_body(&model, contact) {
            continue;
        }
        c.report(
            Diagnostic::error(
                Code::ClockwisePolygon,
                format!(
                    "contact `{}`: its points turn clockwise seen from outside, so its normal points into `{}`",
                    contact.name, contact.owner
                ),
            )
            .with_label("clockwise")
            .with_help("list the points counter-clockwise seen from outside the body (reverse their order): the outward normal is (p1 - p0) x (p2 - p1)"),
            &contact_path(contact),
        );
    }
    for &contact in &contacts {
        let Some(gap) = model
            .frame_id(&contact.link)
            .and_then(|link| geometry.surface_gap(&model, link, &contact.points))
        else {
            continue;
        };
        if gap.abs() <= CONTACT_GAP_TOLERANCE_M {
            continue;
        }
        let environment = environment.contains(&contact.owner);
        let (where_, effect) = match (gap > 0.0, environment) {
            (true, false) => ("lies", "an object placed by it hovers that high in the plans and drops onto its support in the physical world"),
            (true, true) => ("lies", "objects placed on it hover that high over the collision surface in the plans and sink onto it in the physical world"),
            (false, false) => ("cuts", "an object placed by it overlaps its support by that much"),
            (false, true) => ("cuts", "objects placed on it overlap the environment's collision geometry by that much"),
        };
        let side = if gap > 0.0 { "off" } else { "into" };
        c.report(
            Diagnostic::warning(
                Code::ContactOffGeometry,
                format!(
                    "contact `{}` {where_} {:.1} mm {side} the collision geometry of `{}`: {effect}",
                    contact.name,
                    gap.abs() * 1e3,
                    contact.link
                ),
            )
            .with_label("not on the collision geometry"),
            &contact_path(contact),
        );
    }
    (!c.diagnostics.iter().any(Diagnostic::is_error)).then_some((system, geometry))
}

/// How far a contact polygon may lie from its link's collision geometry before it is
/// reported (m).
const CONTACT_GAP_TOLERANCE_M: f64 = 1e-3;

/// Whether a contact polygon's normal ((p1 - p0) x (p2 - p1), by Newell's sum) points
/// into its link's collision geometry: every geometry centre of the link lies in front of
/// the polygon's plane. A link without collision geometry says nothing.
fn normal_points_into_body(model: &Model, contact: &ContactIr) -> bool {
    let Some(frame) = model.frame_id(&contact.link) else {
        return false;
    };
    let p = &contact.points;
    if p.len() < 3 {
        return false;
    }
    let n = newell_normal(p);
    let mut centroid = [0.0; 3];
    for a in p {
        for k in 0..3 {
            centroid[k] += a[k] / p.len() as f64;
        }
    }
    let mut centres = model
        .collision_geometries()
        .iter()
        .filter(|g| g.frame == frame)
        .map(|g| g.placement.translation)
        .peekable();
    centres.peek().is_some()
        && centres.all(|g| (0..3).map(|k| n[k] * (g[k] - centroid[k])).sum::<f64>() > 1e-12)
}

/// The body a collision-geometry error is about (its link is named `<body>/<link>`).
fn geometry_error_body(e: &GeometryError) -> Option<&str> {
    let link = match e {
        GeometryError::Mesh { link, .. }
        | GeometryError::DegenerateHull { link, .. }
        | GeometryError::TriMesh { link, .. }
        | GeometryError::EmptyDecomposition { link, .. }
        | GeometryError::InvalidDimension { link, .. }
        | GeometryError::UnsupportedShape { link, .. } => link.as_str(),
        _ => return None,
    };
    link.split_once('/').map(|(b, _)| b)
}

/// The code of a model-build error and the body it is about, when it names one.
fn model_error_place(e: &ModelError) -> (Code, Option<&str>) {
    match e {
        ModelError::MissingMesh { link, .. } => {
            (Code::MissingFile, link.split_once('/').map(|(b, _)| b))
        }
        ModelError::UnresolvedPackage { .. } => (Code::UnresolvedPackage, None),
        ModelError::Xacro { body, .. } => (Code::XacroFile, Some(body)),
        ModelError::Urdf { body, .. }
        | ModelError::RootLinks { body, .. }
        | ModelError::LinkWithTwoParents { body, .. }
        | ModelError::UnknownLink { body, .. }
        | ModelError::UnknownMimickedJoint { body, .. }
        | ModelError::InvalidMimic { body, .. }
        | ModelError::ZeroAxis { body, .. }
        | ModelError::InvalidNumber { body, .. }
        | ModelError::JointCycle { body, .. }
        | ModelError::UnsupportedJoint { body, .. } => (Code::InvalidUrdf, Some(body)),
        ModelError::Read(_) => (Code::Io, None),
        _ => (Code::InvalidUrdf, None),
    }
}
