//! Validation: a deserialized [`TaskFile`] checked against its models and turned into the
//! [`TaskIr`], with every problem found reported as a [`Diagnostic`]. (Longer than most
//! files: the checks of bodies, grippers, handles and contacts share one `Checker` and one
//! reporting order; each construct that stands alone has its file in `validate/`.)
//!
//! Checks run as far as they can: a body whose URDF cannot be read is skipped by the link
//! and joint checks (its own error is reported), an invalid item of a map is skipped (its
//! error came from deserialization), so one mistake does not cascade into many.

use std::path::{Path, PathBuf};

use agimus_runtime::geometry::{GeometryError, GeometryModel};
use agimus_runtime::math::Pose;
use agimus_runtime::model::{
    BodyCollision, BodyDescription, BuildOptions, ExtraFrame, Model, ModelError, PackageResolver,
    RootJoint, SystemDescription, UrdfSource,
};

use super::diagnostic::{Code, Diagnostic};
use super::models::{read_srdf, read_urdf, SrdfInfo, UrdfInfo};
use super::options::LoadOptions;
use super::path::DocPath;
use super::polygon::{check_polygon, PolygonProblem};
use super::pose::{pose_from_spec, PoseProblem};
use super::rules::{full_match_regex, matching};
use super::source::SourceFile;
use super::suggest::closest_names;
use super::task_file::*;
use super::tolerant::{NamedMap, Tolerant};
use super::yaml::Node;
use crate::ir::*;

mod collision;
mod handle_masks;
mod joints;
mod meshes;
mod model_files;
mod patterns;
mod physics;
mod planner;
mod selection;
mod srdf_pairs;
mod weights;

/// Numbers of YAML and SRDF definitions that differ by less than this are equal.
const SAME_TOLERANCE: f64 = 1e-9;

/// The kind of a body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BodyKind {
    Robot,
    Object,
    Environment,
}

/// A body with what was read of its models.
struct Body<'t> {
    name: String,
    kind: BodyKind,
    path: DocPath,
    root_joint: RootJoint,
    base_pose: Pose,
    translation_bounds: Option<[[f64; 2]; 3]>,
    urdf_path: Option<PathBuf>,
    /// The URDF text to use instead of the file's (xacro output, `<mimic>` tags dropped).
    urdf_text: Option<String>,
    /// `None` when the URDF could not be read (the error is reported).
    urdf: Option<UrdfInfo>,
    srdf_text: Option<String>,
    srdf: Option<SrdfInfo>,
    robot: Option<&'t RobotSpec>,
    object: Option<&'t ObjectSpec>,
    environment: Option<&'t EnvironmentSpec>,
    extra_frames: Vec<ExtraFrame>,
    /// How its meshes become collision shapes.
    collision: BodyCollision,
}

/// A gripper, handle or contact before qualification, with where it was defined.
#[derive(Clone, Debug, PartialEq)]
enum Origin {
    /// In the YAML, at this path (the item's key).
    Yaml(DocPath),
    /// In the SRDF of the body (diagnostics point at the body's `srdf` key).
    Srdf,
}

struct Checker<'a> {
    source: &'a SourceFile,
    root: &'a Node,
    dir: PathBuf,
    resolver: PackageResolver,
    /// The xacro program, if any.
    xacro: Option<PathBuf>,
    diagnostics: Vec<Diagnostic>,
}

impl<'a> Checker<'a> {
    fn report(&mut self, d: Diagnostic, path: &DocPath) {
        let (span, _) = self.root.locate(path, false);
        self.diagnostics.push(
            d.with_path(path.to_string())
                .located(self.source, Some(span)),
        );
    }

    fn report_key(&mut self, d: Diagnostic, path: &DocPath) {
        let (span, _) = self.root.locate(path, true);
        self.diagnostics.push(
            d.with_path(path.to_string())
                .located(self.source, Some(span)),
        );
    }

    fn pose(&mut self, spec: Option<&PoseSpec>, path: &DocPath) -> Option<Pose> {
        let Some(spec) = spec else {
            return Some(Pose::IDENTITY);
        };
        let (pose, problems) = pose_from_spec(spec);
        for p in problems {
            match p {
                PoseProblem::BothRotations => self.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        "give the rotation once: `rpy` or `quat_xyzw`, not both",
                    )
                    .with_label("two rotations"),
                    path,
                ),
                PoseProblem::NotFinite => self.report(
                    Diagnostic::error(Code::InvalidValue, "a pose number is not finite")
                        .with_label("not finite"),
                    path,
                ),
                PoseProblem::ZeroQuaternion => self.report(
                    Diagnostic::error(Code::InvalidValue, "the quaternion is zero")
                        .with_label("zero quaternion"),
                    &path.key("quat_xyzw"),
                ),
                PoseProblem::NonUnit { norm } => self.report(
                    Diagnostic::warning(
                        Code::NonUnitQuaternion,
                        format!(
                            "quaternion of norm {} is not unit; it is normalised",
                            if (1e-6..1e6).contains(&norm) {
                                format!("{norm}")
                            } else {
                                format!("{norm:e}")
                            }
                        ),
                    )
                    .with_label("not unit")
                    .with_help("write a unit quaternion (x, y, z, w)"),
                    &path.key("quat_xyzw"),
                ),
            }
        }
        pose
    }

    fn check_link(&mut self, body: &Body<'_>, link: &str, path: &DocPath, what: &str) -> bool {
        let Some(urdf) = &body.urdf else {
            return false;
        };
        if urdf.has_link(link) {
            return true;
        }
        let suggestions = closest_names(link, urdf.links.iter().map(String::as_str));
        let d = Diagnostic::error(
            Code::UnknownLink,
            format!("{what}: body `{}` has no link `{link}`", body.name),
        )
        .with_label("unknown link")
        .with_suggestions(suggestions);
        self.report(d, path);
        false
    }

    fn check_joint(&mut self, body: &Body<'_>, joint: &str, path: &DocPath, what: &str) -> bool {
        let Some(urdf) = &body.urdf else {
            return false;
        };
        if urdf.joint(joint).is_some() {
            return true;
        }
        let suggestions = closest_names(joint, urdf.joints.iter().map(|j| j.name.as_str()));
        self.report(
            Diagnostic::error(
                Code::UnknownJoint,
                format!("{what}: body `{}` has no joint `{joint}`", body.name),
            )
            .with_label("unknown joint")
            .with_suggestions(suggestions),
            path,
        );
        false
    }

    fn clearance(&mut self, value: f64, path: &DocPath) -> bool {
        if value.is_finite() && value >= 0.0 {
            return true;
        }
        self.report(
            Diagnostic::error(
                Code::InvalidValue,
                format!("clearance must be a distance >= 0 (m), found {value}"),
            )
            .with_label("negative clearance"),
            path,
        );
        false
    }

    /// Reports a YAML definition that the SRDF also has: an error if they differ.
    fn same_as_srdf(
        &mut self,
        body: &Body<'_>,
        kind: &str,
        name: &str,
        same: bool,
        path: &DocPath,
    ) {
        let srdf = body
            .robot
            .and_then(|r| r.srdf.as_deref())
            .or(body.object.and_then(|o| o.srdf.as_deref()))
            .or(body.environment.and_then(|e| e.srdf.as_deref()))
            .unwrap_or("the SRDF");
        if same {
            self.report_key(
                Diagnostic::warning(
                    Code::RedundantDefinition,
                    format!("{kind} `{name}` is also defined, identically, in `{srdf}`"),
                )
                .with_label("also in the SRDF")
                .with_help("define it in one place"),
                path,
            );
        } else {
            self.report_key(
                Diagnostic::error(
                    Code::ConflictingDefinition,
                    format!("{kind} `{name}` is defined here and, differently, in `{srdf}`"),
                )
                .with_label("conflicts with the SRDF")
                .with_help("a name is defined once: remove it here or from the SRDF (or make both identical)"),
                path,
            );
        }
    }

    /// Reports a problem of an SRDF-defined item at the body's `srdf` key.
    /// Whether an SRDF gripper's or handle's clearance is a distance >= 0 (else an error).
    fn srdf_clearance(
        &mut self,
        body: &Body<'_>,
        what: &str,
        name: &str,
        line: u32,
        clearance: f64,
    ) -> bool {
        if clearance.is_finite() && clearance >= 0.0 {
            return true;
        }
        self.srdf_problem(
            body,
            Diagnostic::error(
                Code::InvalidSrdf,
                format!(
                    "{what} `{name}` of the SRDF (line {line}) has clearance {clearance}: a clearance is a distance >= 0 (m)"
                ),
            )
            .with_label("in this SRDF")
            .with_help("write clearance=\"0.05\" (m) or another non-negative distance"),
        );
        false
    }

    fn srdf_problem(&mut self, body: &Body<'_>, d: Diagnostic) {
        let path = body.path.key("srdf");
        self.report(d, &path);
    }

    fn polygon(&mut self, points: &[[f64; 3]], path: &DocPath) -> bool {
        let Some(problem) = check_polygon(points) else {
            return true;
        };
        let (code, msg, at) = match problem {
            PolygonProblem::TooFewPoints { count } => (
                Code::DegeneratePolygon,
                format!("a contact polygon needs at least 3 points, found {count}"),
                None,
            ),
            PolygonProblem::ZeroArea => (Code::DegeneratePolygon, "the contact polygon has zero area".to_string(), None),
            PolygonProblem::RepeatedPoint { index } => (
                Code::DegeneratePolygon,
                format!("point {index} repeats the point before it"),
                Some(index),
            ),
            PolygonProblem::NotFinite { index } => (Code::InvalidValue, format!("point {index} is not finite"), Some(index)),
            PolygonProblem::NotPlanar { index, distance_m } => (
                Code::NonPlanarPolygon,
                format!("the contact polygon is not planar: point {index} is {distance_m:.3e} m off the mean plane"),
                Some(index),
            ),
            PolygonProblem::NotConvex { index } => (
                Code::NonConvexPolygon,
                if index == 0 {
                    "the contact polygon is not convex (it winds more than once)".to_string()
                } else {
                    format!("the contact polygon is not convex at point {index}")
                },
                Some(index),
            ),
        };
        let at_path = match at {
            Some(i) => path.index(i),
            None => path.clone(),
        };
        self.report(
            Diagnostic::error(code, msg).with_label("here").with_help(
                "contact surfaces are convex planar polygons, counter-clockwise seen from outside",
            ),
            &at_path,
        );
        false
    }
}

fn valid<T>(field: &Option<Tolerant<T>>) -> Option<&T> {
    field.as_ref().and_then(Tolerant::valid)
}

fn poses_equal(a: &Pose, b: &Pose) -> bool {
    let dq: f64 = a
        .quat_xyzw
        .iter()
        .zip(&b.quat_xyzw)
        .map(|(x, y)| x * y)
        .sum::<f64>()
        .abs();
    a.xyz
        .iter()
        .zip(&b.xyz)
        .all(|(x, y)| (x - y).abs() < SAME_TOLERANCE)
        && (dq - 1.0).abs() < SAME_TOLERANCE
}

/// A frame on a contact polygon: origin at the centroid, z along the outward normal, x along
/// the first edge.
fn contact_frame(points: &[[f64; 3]]) -> Pose {
    let n = points.len() as f64;
    let c = points
        .iter()
        .fold([0.0; 3], |c, p| [c[0] + p[0], c[1] + p[1], c[2] + p[2]])
        .map(|v| v / n);
    let mut normal = [0.0; 3];
    for i in 0..points.len() {
        let (a, b) = (points[i], points[(i + 1) % points.len()]);
        normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
        normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
        normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    let unit = |v: [f64; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / l)
    };
    let z = unit(normal);
    let e = [
        points[1][0] - points[0][0],
        points[1][1] - points[0][1],
        points[1][2] - points[0][2],
    ];
    let d = e[0] * z[0] + e[1] * z[1] + e[2] * z[2];
    let x = unit([e[0] - d * z[0], e[1] - d * z[1], e[2] - d * z[2]]);
    let y = [
        z[1] * x[2] - z[2] * x[1],
        z[2] * x[0] - z[0] * x[2],
        z[0] * x[1] - z[1] * x[0],
    ];
    // Rotation matrix columns x, y, z -> quaternion (Shepperd's method).
    let m = [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]];
    let tr = m[0][0] + m[1][1] + m[2][2];
    let q = if tr > 0.0 {
        let s = (tr + 1.0).sqrt() * 2.0;
        [
            (m[2][1] - m[1][2]) / s,
            (m[0][2] - m[2][0]) / s,
            (m[1][0] - m[0][1]) / s,
            0.25 * s,
        ]
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
        [
            0.25 * s,
            (m[0][1] + m[1][0]) / s,
            (m[0][2] + m[2][0]) / s,
            (m[2][1] - m[1][2]) / s,
        ]
    } else if m[1][1] > m[2][2] {
        let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
        [
            (m[0][1] + m[1][0]) / s,
            0.25 * s,
            (m[1][2] + m[2][1]) / s,
            (m[0][2] - m[2][0]) / s,
        ]
    } else {
        let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
        [
            (m[0][2] + m[2][0]) / s,
            (m[1][2] + m[2][1]) / s,
            0.25 * s,
            (m[1][0] - m[0][1]) / s,
        ]
    };
    Pose {
        xyz: c,
        quat_xyzw: q,
    }
}

/// Validates a deserialized task file; `root` is its YAML tree (for spans), `source` its
/// text. Returns the IR when no error was found, and all diagnostics (errors and warnings).
#[allow(clippy::needless_range_loop)] // bodies[b] is re-borrowed mutably in the loop
pub fn validate(
    file: &TaskFile,
    source: &SourceFile,
    root: &Node,
    options: &LoadOptions,
) -> (Option<TaskIr>, Vec<Diagnostic>) {
    let dir = source
        .path()
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let mut c = Checker {
        source,
        root,
        dir,
        resolver: options.resolver(),
        xacro: options.xacro.clone(),
        diagnostics: Vec::new(),
    };
    let top = DocPath::root();

    // version
    match &file.version {
        None => c.report(
            Diagnostic::error(Code::MissingField, "missing required key `version`")
                .with_label("task file starts here")
                .with_help("start the file with `version: 1`"),
            &top,
        ),
        Some(Tolerant::Valid(1)) | Some(Tolerant::Invalid) => {}
        Some(Tolerant::Valid(v)) => c.report(
            Diagnostic::error(
                Code::UnsupportedVersion,
                format!("unsupported task-file version {v}"),
            )
            .with_label("unsupported")
            .with_help("this agimus reads version 1"),
            &top.key("version"),
        ),
    }
    if file.robots.is_none() {
        c.report(
            Diagnostic::error(Code::MissingField, "missing required key `robots`")
                .with_label("task file starts here")
                .with_help("declare at least one robot under `robots:`"),
            &top,
        );
    }
    let name = valid(&file.name).cloned().unwrap_or_else(|| {
        source
            .path()
            .file_stem()
            .map_or_else(|| "task".to_string(), |s| s.to_string_lossy().into_owned())
    });

    // Bodies, in order robots, objects, environment; names unique across sections.
    let mut bodies: Vec<Body<'_>> = Vec::new();
    let mut seen: Vec<(String, DocPath)> = Vec::new();
    let mut declare = |c: &mut Checker<'_>, name: &str, path: &DocPath| -> bool {
        if name.is_empty() || name.contains('/') {
            c.report_key(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("body name `{name}` must be non-empty and contain no `/`"),
                )
                .with_label("invalid name"),
                path,
            );
            return false;
        }
        if let Some((_, first)) = seen.iter().find(|(n, _)| n == name) {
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
                path,
            );
            return false;
        }
        seen.push((name.to_string(), path.clone()));
        true
    };
    if let Some(robots) = valid(&file.robots) {
        for (n, r) in robots.iter() {
            let path = top.key("robots").key(n);
            if declare(&mut c, n, &path) {
                bodies.push(load_body(
                    &mut c,
                    n,
                    BodyKind::Robot,
                    path,
                    &r.urdf,
                    r.srdf.as_deref(),
                    r.root_joint
                        .as_ref()
                        .and_then(Tolerant::valid)
                        .copied()
                        .unwrap_or(RootJoint::Fixed),
                    r.base_pose.as_ref(),
                    r.translation_bounds,
                    Some(r),
                    None,
                    None,
                ));
            }
        }
    }
    if let Some(objects) = valid(&file.objects) {
        for (n, o) in objects.iter() {
            let path = top.key("objects").key(n);
            if declare(&mut c, n, &path) {
                bodies.push(load_body(
                    &mut c,
                    n,
                    BodyKind::Object,
                    path,
                    &o.urdf,
                    o.srdf.as_deref(),
                    o.root_joint
                        .as_ref()
                        .and_then(Tolerant::valid)
                        .copied()
                        .unwrap_or(RootJoint::Freeflyer),
                    o.base_pose.as_ref(),
                    o.translation_bounds,
                    None,
                    Some(o),
                    None,
                ));
            }
        }
    }
    if let Some(env) = valid(&file.environment) {
        for (n, e) in env.iter() {
            let path = top.key("environment").key(n);
            if declare(&mut c, n, &path) {
                bodies.push(load_body(
                    &mut c,
                    n,
                    BodyKind::Environment,
                    path,
                    &e.urdf,
                    e.srdf.as_deref(),
                    e.root_joint
                        .as_ref()
                        .and_then(Tolerant::valid)
                        .copied()
                        .unwrap_or(RootJoint::Fixed),
                    e.base_pose.as_ref(),
                    e.translation_bounds,
                    None,
                    None,
                    Some(e),
                ));
            }
        }
    }

    // Grippers, handles, contacts.
    let mut grippers: Vec<GripperIr> = Vec::new();
    let mut handles: Vec<HandleIr> = Vec::new();
    let mut objects: Vec<ObjectIr> = Vec::new();
    let mut environment_contacts: Vec<ContactIr> = Vec::new();
    let mut balance: Vec<BalanceIr> = Vec::new();
    for b in 0..bodies.len() {
        let (frames, body_grippers, body_handles, contacts) = {
            let body = &bodies[b];
            let mut frames: Vec<(ExtraFrame, Origin)> = Vec::new();
            let mut g_out = Vec::new();
            let mut h_out = Vec::new();
            if let Some(r) = body.robot {
                g_out = collect_grippers(&mut c, body, r.grippers.as_ref(), &mut frames);
                if let Some(bal) = &r.balance {
                    let path = body.path.key("balance").key("feet");
                    if bal.feet.is_empty() {
                        c.report(
                            Diagnostic::error(
                                Code::InvalidValue,
                                "balance needs at least one foot link",
                            )
                            .with_label("no feet"),
                            &path,
                        );
                    }
                    let mut ok = true;
                    for (i, f) in bal.feet.iter().enumerate() {
                        ok &= c.check_link(body, f, &path.index(i), "balance foot");
                    }
                    if ok && !bal.feet.is_empty() {
                        balance.push(BalanceIr {
                            robot: body.name.clone(),
                            feet: bal
                                .feet
                                .iter()
                                .map(|f| format!("{}/{f}", body.name))
                                .collect(),
                        });
                    }
                }
            }
            if let Some(o) = body.object {
                g_out = collect_grippers(&mut c, body, o.grippers.as_ref(), &mut frames);
                h_out = collect_handles(&mut c, body, o, &mut frames);
                c.apply_handle_masks(body, o.handle_masks.as_ref(), &mut h_out);
                let before: Vec<String> = h_out.iter().map(|h| h.name.clone()).collect();
                h_out = c.select(
                    body,
                    o.use_handles.as_deref(),
                    "use_handles",
                    "handle",
                    h_out,
                    |h: &HandleIr| &h.name,
                );
                drop_unused_frames(body, &mut frames, &before, h_out.iter().map(|h| &h.name));
            }
            let contact_specs = body
                .object
                .and_then(|o| o.contacts.as_ref())
                .or(body.environment.and_then(|e| e.contacts.as_ref()));
            let contacts = collect_contacts(&mut c, body, contact_specs, &mut frames);
            let use_contacts = body
                .object
                .and_then(|o| o.use_contacts.as_deref())
                .or(body.environment.and_then(|e| e.use_contacts.as_deref()));
            let before: Vec<String> = contacts.iter().map(|k| k.name.clone()).collect();
            let contacts = c.select(
                body,
                use_contacts,
                "use_contacts",
                "contact",
                contacts,
                |k: &ContactIr| &k.name,
            );
            drop_unused_frames(body, &mut frames, &before, contacts.iter().map(|k| &k.name));
            (frames, g_out, h_out, contacts)
        };
        // Extra frames: unique per body, distinct from link names.
        let body = &mut bodies[b];
        for (i, (frame, origin)) in frames.iter().enumerate() {
            let clash_frame = frames[..i].iter().any(|(f, _)| f.name == frame.name);
            let clash_link = body.urdf.as_ref().is_some_and(|u| u.has_link(&frame.name));
            if clash_frame || clash_link {
                let what = if clash_link {
                    "a link of the URDF"
                } else {
                    "another gripper, handle or contact"
                };
                let d = Diagnostic::error(
                    Code::DuplicateName,
                    format!("frame name `{}/{}` is also the name of {what}", body.name, frame.name),
                )
                .with_label("name used twice")
                .with_help("grippers, handles, contacts and links of one body share one namespace; rename one");
                match origin {
                    Origin::Yaml(p) => c.report_key(d, p),
                    Origin::Srdf => c.report(d, &body.path.key("srdf")),
                }
            }
        }
        body.extra_frames = frames.into_iter().map(|(f, _)| f).collect();
        grippers.extend(body_grippers);
        match body.kind {
            BodyKind::Object => {
                let first = handles.len();
                handles.extend(body_handles);
                let physics = body
                    .object
                    .and_then(|o| o.physics.as_ref())
                    .and_then(|p| c.physics(p, &body.path.key("physics")));
                objects.push(ObjectIr {
                    name: body.name.clone(),
                    handles: (first..handles.len()).collect(),
                    contacts,
                    physics,
                });
            }
            BodyKind::Environment => environment_contacts.extend(contacts),
            BodyKind::Robot => {}
        }
    }

    // Names as declared (including items with errors, already reported), so that a bad
    // gripper or handle does not make every rule naming it look wrong too.
    let mut gripper_names: Vec<String> = Vec::new();
    let mut handle_names: Vec<String> = Vec::new();
    for body in &bodies {
        let yaml_grippers: Vec<&str> = body
            .robot
            .and_then(|r| r.grippers.as_ref())
            .or(body.object.and_then(|o| o.grippers.as_ref()))
            .map_or(vec![], |g| g.names().collect());
        let srdf_grippers: Vec<&str> = match (&body.srdf, body.kind) {
            (Some(s), BodyKind::Robot | BodyKind::Object) => {
                s.grippers.iter().map(|g| g.name.as_str()).collect()
            }
            _ => vec![],
        };
        for n in yaml_grippers
            .iter()
            .chain(srdf_grippers.iter().filter(|n| !yaml_grippers.contains(n)))
        {
            gripper_names.push(format!("{}/{n}", body.name));
        }
        let Some(o) = body.object else {
            continue;
        };
        let yaml: Vec<&str> = o.handles.as_ref().map_or(vec![], |h| h.names().collect());
        let srdf: Vec<&str> = body.srdf.as_ref().map_or(vec![], |s| {
            s.handles.iter().map(|h| h.name.as_str()).collect()
        });
        match &o.use_handles {
            Some(used) => handle_names.extend(used.iter().map(|n| format!("{}/{n}", body.name))),
            None => {
                for n in yaml.iter().chain(srdf.iter().filter(|n| !yaml.contains(n))) {
                    handle_names.push(format!("{}/{n}", body.name));
                }
            }
        }
    }
    let grippers = c.order_grippers(file.grippers.as_deref(), grippers, &mut gripper_names);
    let mut grippers = grippers;

    // possible_grasps
    for body in &bodies {
        let Some(pg) = body.robot.and_then(|r| r.possible_grasps.as_ref()) else {
            continue;
        };
        for (gname, patterns) in pg.iter() {
            let path = body.path.key("possible_grasps").key(gname);
            let qualified = format!("{}/{gname}", body.name);
            let Some(gi) = grippers.iter().position(|g| g.name == qualified) else {
                let local: Vec<&str> = grippers
                    .iter()
                    .filter(|g| g.robot == body.name)
                    .map(|g| &g.name[body.name.len() + 1..])
                    .collect();
                c.report_key(
                    Diagnostic::error(
                        Code::UnknownGripper,
                        format!("robot `{}` has no gripper `{gname}`", body.name),
                    )
                    .with_label("unknown gripper")
                    .with_suggestions(closest_names(gname, local)),
                    &path,
                );
                continue;
            };
            let mut allowed: Vec<String> = Vec::new();
            for (i, p) in patterns.iter().enumerate() {
                let ppath = path.index(i);
                match full_match_regex(p) {
                    Err(e) => c.report(regex_error(p, &e), &ppath),
                    Ok(re) => {
                        let m = matching(&re, &handle_names);
                        if m.is_empty() {
                            if let Some(d) = patterns::no_match("handle", p, &handle_names) {
                                c.report(d, &ppath);
                            }
                        }
                        for h in m {
                            if !allowed.iter().any(|a| a == h) {
                                allowed.push(h.to_string());
                            }
                        }
                    }
                }
            }
            // Keep the handle declaration order.
            let allowed = handle_names
                .iter()
                .filter(|h| allowed.contains(h))
                .cloned()
                .collect();
            grippers[gi].possible_handles = Some(allowed);
        }
    }

    // As HPP (`grasps.get(gripper, [])`): once possible grasps are given, a gripper that no
    // `possible_grasps` lists holds nothing.
    if bodies
        .iter()
        .any(|b| b.robot.is_some_and(|r| r.possible_grasps.is_some()))
    {
        for g in &mut grippers {
            if g.possible_handles.is_none() {
                g.possible_handles = Some(Vec::new());
            }
        }
    }

    // Rules
    let (rules, rules_written_at) = check_rules(&mut c, file, &gripper_names, &handle_names)
        .map_or((None, Vec::new()), |(r, at)| (Some(r), at));

    // Settings
    let mut settings = GraphSettings::default();
    if let Some(s) = valid(&file.settings) {
        if let Some(d) = s.preplacement_distance {
            if d.is_finite() && d > 0.0 {
                settings.preplacement_distance = d;
            } else {
                c.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("preplacement_distance must be > 0 (m), found {d}"),
                    )
                    .with_label("not > 0"),
                    &top.key("settings").key("preplacement_distance"),
                );
            }
        }
        if let Some(g) = s.preplace_guide {
            settings.preplace_guide = g;
        }
        if let Some(weights) = &s.transition_weights {
            let path = top.key("settings").key("transition_weights");
            settings.transition_weights = c.transition_weights(weights, &path);
        }
        if let Some(m) = s.placement_margin {
            if m.is_finite() && m >= 0.0 {
                settings.placement_margin = m;
            } else {
                c.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("placement_margin must be >= 0 (m), found {m}"),
                    )
                    .with_label("negative"),
                    &top.key("settings").key("placement_margin"),
                );
            }
        }
    }

    if let Some(choice) = valid(&file.settings).and_then(|s| s.mimic_joints) {
        if choice == MimicJoints::Independent {
            for body in &mut bodies {
                joints::drop_mimic_tags(body);
            }
        }
    }
    let planner = planner::planner_settings(&mut c, valid(&file.planner));
    let (locked_joints, joint_bounds) = joints::locks_and_bounds(&mut c, &bodies);

    // Problem
    let mut problem = ProblemIr::default();
    if let Some(p) = valid(&file.problem) {
        let ppath = top.key("problem");
        if let Some(init) = valid(&p.initial) {
            if let Some(ig) = &init.grasps {
                problem.initial_grasps = Some(grasp_state(
                    &mut c,
                    ig,
                    "initial",
                    &grippers,
                    &gripper_names,
                    &handle_names,
                    &ppath.key("initial").key("grasps"),
                ));
            }
            problem.initial = configuration(
                &mut c,
                &bodies,
                init.joints.as_ref(),
                init.poses.as_ref(),
                init.group_states.as_ref(),
                &ppath.key("initial"),
            );
        }
        if let Some(goal) = valid(&p.goal) {
            let gpath = ppath.key("goal");
            problem.goal = configuration(
                &mut c,
                &bodies,
                goal.joints.as_ref(),
                goal.poses.as_ref(),
                goal.group_states.as_ref(),
                &gpath,
            );
            if let Some(gg) = &goal.grasps {
                problem.goal_grasps = Some(grasp_state(
                    &mut c,
                    gg,
                    "goal",
                    &grippers,
                    &gripper_names,
                    &handle_names,
                    &gpath.key("grasps"),
                ));
            }
        }
    }
    check_problem(&mut c, &bodies, file.problem.as_ref(), &problem);
    if let Some(rules) = &rules {
        if !c.diagnostics.iter().any(Diagnostic::is_error) {
            check_problem_states_allowed(
                &mut c,
                rules,
                &rules_written_at,
                &gripper_names,
                &problem,
            );
        }
    }

    joints::apply_locks(&mut c, &mut problem, &locked_joints);
    joints::check_start_bounds(&mut c, &bodies, &problem, &joint_bounds);
    let meshes = meshes::collision_meshes(&c, &bodies);

    if c.diagnostics.iter().any(Diagnostic::is_error) {
        return (None, c.diagnostics);
    }
    let seen_paths: Vec<(String, DocPath)> = bodies
        .iter()
        .map(|b| (b.name.clone(), b.path.clone()))
        .collect();
    let system = SystemDescription {
        bodies: bodies
            .into_iter()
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
    // The runtime must accept the system as well (one root link per URDF, supported
    // joints, meshes that exist, ...): build its model once.
    let urdf_of = |body: Option<&str>| {
        body.and_then(|b| seen_paths.iter().find(|(n, _)| *n == b))
            .map_or_else(DocPath::root, |(_, p)| p.key("urdf"))
    };
    let store = crate::ir::mesh_store_of(&meshes);
    let model =
        match Model::build_with_meshes(&system, &c.resolver, &BuildOptions::default(), &store) {
            Ok(model) => model,
            Err(e) => {
                let (code, body) = model_error_place(&e);
                c.report(
                    Diagnostic::error(code, format!("the system model cannot be built: {e}"))
                        .with_label("while building this model"),
                    &urdf_of(body),
                );
                return (None, c.diagnostics);
            }
        };
    // And its collision geometry (meshes that load, shapes of positive size), which
    // `plan` and `run` build.
    let geometry = GeometryModel::build(&model);
    if let Err(e) = &geometry {
        let body = geometry_error_body(e);
        c.report(
            Diagnostic::error(
                Code::InvalidUrdf,
                format!("the collision geometry cannot be built: {}", error_chain(e)),
            )
            .with_label("while building this model's collision geometry")
            .with_help("use STL, OBJ or DAE meshes that load, and shapes of positive size"),
            &urdf_of(body),
        );
        return (None, c.diagnostics);
    }
    let contacts = objects
        .iter()
        .flat_map(|o| o.contacts.iter())
        .chain(environment_contacts.iter());
    for contact in contacts {
        if !normal_points_into_body(&model, contact) {
            continue;
        }
        let local = contact.name.split_once('/').map_or("", |(_, n)| n);
        let path = seen_paths
            .iter()
            .find(|(n, _)| *n == contact.owner)
            .map_or_else(DocPath::root, |(_, p)| {
                p.key("contacts").key(local).key("polygon")
            });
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
            &path,
        );
    }
    if c.diagnostics.iter().any(Diagnostic::is_error) {
        return (None, c.diagnostics);
    }
    let ir = TaskIr {
        name,
        system,
        grippers,
        objects,
        handles,
        environment_contacts,
        rules,
        balance,
        settings,
        problem,
        locked_joints,
        joint_bounds,
        planner,
        meshes,
        convex_parts: geometry.map(|g| g.convex_parts()).unwrap_or_default(),
    };
    (Some(ir), c.diagnostics)
}

/// Removes the extra frames of the items (`before`, qualified names) that a `use_...` list
/// left out (`kept`): an unused SRDF contact may share its name with a link, as HPP allows.
fn drop_unused_frames<'k>(
    body: &Body<'_>,
    frames: &mut Vec<(ExtraFrame, Origin)>,
    before: &[String],
    kept: impl Iterator<Item = &'k String>,
) {
    let kept: Vec<&String> = kept.collect();
    let prefix = format!("{}/", body.name);
    let dropped: Vec<&str> = before
        .iter()
        .filter(|n| !kept.contains(n))
        .map(|n| n.strip_prefix(&prefix).unwrap_or(n))
        .collect();
    frames.retain(|(f, _)| !dropped.contains(&f.name.as_str()));
}

/// What `plan` and `run` need of a problem, when there is one (a task without a problem
/// compiles): an initial configuration with a pose of every object, poses within their
/// bodies' translation bounds.
fn check_problem(
    c: &mut Checker<'_>,
    bodies: &[Body<'_>],
    written: Option<&Tolerant<ProblemSpec>>,
    problem: &ProblemIr,
) {
    let Some(spec) = written.and_then(Tolerant::valid) else {
        return;
    };
    let ppath = DocPath::root().key("problem");
    let objects: Vec<&str> = bodies
        .iter()
        .filter(|b| b.kind == BodyKind::Object)
        .map(|b| b.name.as_str())
        .collect();
    match &spec.initial {
        None if !objects.is_empty() => c.report(
            Diagnostic::error(
                Code::MissingField,
                format!(
                    "the problem has no `initial` configuration: `plan` and `run` need the start pose of {}",
                    objects.iter().map(|o| format!("`{o}`")).collect::<Vec<_>>().join(", ")
                ),
            )
            .with_label("no initial configuration")
            .with_help("add `initial: {poses: {<object>: {xyz: [x, y, z]}}}`: where every object starts"),
            &ppath,
        ),
        // An initial section that failed to parse, or that names an unknown body, was
        // reported already: no follow-on error.
        Some(init) => {
            let written_names_known = init.valid().is_some_and(|i| {
                i.poses
                    .as_ref()
                    .is_none_or(|p| p.iter().all(|(n, _)| bodies.iter().any(|b| b.name == n)))
            });
            if written_names_known {
                for object in &objects {
                    if problem.initial.poses.iter().any(|(n, _)| n == object) {
                        continue;
                    }
                    c.report(
                        Diagnostic::error(
                            Code::MissingField,
                            format!("the initial configuration gives no pose of object `{object}`"),
                        )
                        .with_label("its pose is missing")
                        .with_help(format!(
                            "add `{object}: {{xyz: [x, y, z]}}` under `poses`: an object starts resting on a support"
                        )),
                        &ppath.key("initial"),
                    );
                }
            }
        }
        None => {}
    }
    for (which, config) in [("initial", &problem.initial), ("goal", &problem.goal)] {
        for (name, pose) in &config.poses {
            let Some(body) = bodies.iter().find(|b| b.name == *name) else {
                continue;
            };
            let Some(bounds) = body
                .translation_bounds
                .filter(|_| body.root_joint != RootJoint::Fixed)
            else {
                continue;
            };
            let axes = if body.root_joint == RootJoint::Planar {
                2
            } else {
                3
            };
            if let Some(k) =
                (0..axes).find(|&k| !(bounds[k][0]..=bounds[k][1]).contains(&pose.xyz[k]))
            {
                c.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!(
                            "the {which} pose of `{name}` has {} = {} m, outside its translation bounds [{}, {}]",
                            ["x", "y", "z"][k], pose.xyz[k], bounds[k][0], bounds[k][1]
                        ),
                    )
                    .with_label("out of bounds")
                    .with_help(format!(
                        "move the pose inside the bounds, or widen `objects.{name}.translation_bounds`"
                    )),
                    &ppath.key(which).key("poses").key(name.as_str()),
                );
            }
        }
    }
}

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
    let mut n = [0.0; 3];
    let mut centroid = [0.0; 3];
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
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

/// An error and its sources, joined by ": ".
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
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

fn regex_error(pattern: &str, error: &str) -> Diagnostic {
    let first = error
        .lines()
        .last()
        .unwrap_or(error)
        .trim()
        .trim_start_matches("error: ");
    Diagnostic::error(
        Code::InvalidRegex,
        format!("invalid regular expression `{pattern}`: {first}"),
    )
    .with_label("invalid regex")
    .with_help(
        "patterns are regular expressions matched against whole qualified names, e.g. `box/h[12]`",
    )
}

#[allow(clippy::too_many_arguments)]
fn load_body<'t>(
    c: &mut Checker<'_>,
    name: &str,
    kind: BodyKind,
    path: DocPath,
    urdf: &str,
    srdf: Option<&str>,
    root_joint: RootJoint,
    base_pose: Option<&PoseSpec>,
    translation_bounds: Option<[[f64; 2]; 3]>,
    robot: Option<&'t RobotSpec>,
    object: Option<&'t ObjectSpec>,
    environment: Option<&'t EnvironmentSpec>,
) -> Body<'t> {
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
            Ok(info) => body.urdf = Some(info),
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
    let collision = robot
        .and_then(|r| r.collision.as_ref())
        .or_else(|| object.and_then(|o| o.collision.as_ref()))
        .or_else(|| environment.and_then(|e| e.collision.as_ref()))
        .and_then(Tolerant::valid);
    if let Some(spec) = collision {
        body.collision = c.collision(&body, spec, &path.key("collision"));
    }
    body
}

fn collect_grippers(
    c: &mut Checker<'_>,
    body: &Body<'_>,
    yaml: Option<&NamedMap<GripperSpec>>,
    frames: &mut Vec<(ExtraFrame, Origin)>,
) -> Vec<GripperIr> {
    let mut out = Vec::new();
    let empty = NamedMap::default();
    let yaml = yaml.unwrap_or(&empty);
    let srdf: &[super::models::SrdfGripper] = body.srdf.as_ref().map_or(&[], |s| &s.grippers);
    for (gname, g) in yaml.iter() {
        let path = body.path.key("grippers").key(gname);
        let mut ok = c.check_link(
            body,
            &g.link,
            &path.key("link"),
            &format!("gripper `{gname}`"),
        );
        ok &= c.clearance(g.clearance, &path.key("clearance"));
        let joints = g.joints.clone().unwrap_or_default();
        for (i, j) in joints.iter().enumerate() {
            ok &= c.check_joint(
                body,
                j,
                &path.key("joints").index(i),
                &format!("gripper `{gname}`"),
            );
        }
        let Some(pose) = c.pose(g.pose.as_ref(), &path.key("pose")) else {
            continue;
        };
        if let Some(s) = srdf.iter().find(|s| s.name == gname) {
            let same = s.link == g.link
                && poses_equal(&s.pose, &pose)
                && (s.clearance - g.clearance).abs() < SAME_TOLERANCE
                && s.joints == joints;
            c.same_as_srdf(body, "gripper", gname, same, &path);
            if !same {
                continue;
            }
        }
        if ok {
            frames.push((
                ExtraFrame {
                    name: gname.to_string(),
                    link: g.link.clone(),
                    placement: pose,
                },
                Origin::Yaml(path),
            ));
            out.push(GripperIr {
                name: format!("{}/{gname}", body.name),
                robot: body.name.clone(),
                link: format!("{}/{}", body.name, g.link),
                placement: pose,
                clearance: g.clearance,
                joints: joints
                    .iter()
                    .map(|j| format!("{}/{j}", body.name))
                    .collect(),
                possible_handles: None,
            });
        }
    }
    for s in srdf {
        if yaml.names().any(|n| n == s.name) {
            continue;
        }
        let mut ok = true;
        if body.urdf.as_ref().is_some_and(|u| !u.has_link(&s.link)) {
            let suggestions = closest_names(
                &s.link,
                body.urdf
                    .as_ref()
                    .map_or(vec![], |u| u.links.iter().map(String::as_str).collect()),
            );
            c.srdf_problem(
                body,
                Diagnostic::error(
                    Code::UnknownLink,
                    format!(
                        "gripper `{}` of the SRDF (line {}): body `{}` has no link `{}`",
                        s.name, s.line, body.name, s.link
                    ),
                )
                .with_label("in this SRDF")
                .with_suggestions(suggestions),
            );
            ok = false;
        }
        for j in &s.joints {
            if body.urdf.as_ref().is_some_and(|u| u.joint(j).is_none()) {
                c.srdf_problem(
                    body,
                    Diagnostic::error(
                        Code::UnknownJoint,
                        format!(
                            "gripper `{}` of the SRDF (line {}): body `{}` has no joint `{j}`",
                            s.name, s.line, body.name
                        ),
                    )
                    .with_label("in this SRDF"),
                );
                ok = false;
            }
        }
        ok &= c.srdf_clearance(body, "gripper", &s.name, s.line, s.clearance);
        match super::pose::normalise_quaternion(s.pose.quat_xyzw) {
            Ok((q, _)) if ok => {
                let pose = Pose {
                    xyz: s.pose.xyz,
                    quat_xyzw: q,
                };
                frames.push((
                    ExtraFrame {
                        name: s.name.clone(),
                        link: s.link.clone(),
                        placement: pose,
                    },
                    Origin::Srdf,
                ));
                out.push(GripperIr {
                    name: format!("{}/{}", body.name, s.name),
                    robot: body.name.clone(),
                    link: format!("{}/{}", body.name, s.link),
                    placement: pose,
                    clearance: s.clearance,
                    joints: s
                        .joints
                        .iter()
                        .map(|j| format!("{}/{j}", body.name))
                        .collect(),
                    possible_handles: None,
                });
            }
            Ok(_) => {}
            Err(_) => c.srdf_problem(
                body,
                Diagnostic::error(
                    Code::InvalidSrdf,
                    format!(
                        "gripper `{}` of the SRDF (line {}) has a zero quaternion",
                        s.name, s.line
                    ),
                )
                .with_label("in this SRDF"),
            ),
        }
    }
    out
}

fn collect_handles(
    c: &mut Checker<'_>,
    body: &Body<'_>,
    object: &ObjectSpec,
    frames: &mut Vec<(ExtraFrame, Origin)>,
) -> Vec<HandleIr> {
    let mut out = Vec::new();
    let empty = NamedMap::default();
    let yaml = object.handles.as_ref().unwrap_or(&empty);
    let srdf: &[super::models::SrdfHandle] = body.srdf.as_ref().map_or(&[], |s| &s.handles);
    for (hname, h) in yaml.iter() {
        let path = body.path.key("handles").key(hname);
        let mut ok = c.check_link(
            body,
            &h.link,
            &path.key("link"),
            &format!("handle `{hname}`"),
        );
        ok &= c.clearance(h.clearance, &path.key("clearance"));
        let mut mask = [true; 6];
        if let Some(m) = h.mask {
            match c.mask(&m, &path.key("mask")) {
                Some(m) => mask = m,
                None => ok = false,
            }
        }
        let Some(pose) = c.pose(h.pose.as_ref(), &path.key("pose")) else {
            continue;
        };
        if let Some(s) = srdf.iter().find(|s| s.name == hname) {
            let same = s.link == h.link
                && poses_equal(&s.pose, &pose)
                && (s.clearance - h.clearance).abs() < SAME_TOLERANCE
                && s.mask == mask;
            c.same_as_srdf(body, "handle", hname, same, &path);
            if !same {
                continue;
            }
        }
        if ok {
            frames.push((
                ExtraFrame {
                    name: hname.to_string(),
                    link: h.link.clone(),
                    placement: pose,
                },
                Origin::Yaml(path),
            ));
            out.push(HandleIr {
                name: format!("{}/{hname}", body.name),
                object: body.name.clone(),
                link: format!("{}/{}", body.name, h.link),
                placement: pose,
                clearance: h.clearance,
                mask,
            });
        }
    }
    for s in srdf {
        if yaml.names().any(|n| n == s.name) {
            continue;
        }
        if body.urdf.as_ref().is_some_and(|u| !u.has_link(&s.link)) {
            let suggestions = closest_names(
                &s.link,
                body.urdf
                    .as_ref()
                    .map_or(vec![], |u| u.links.iter().map(String::as_str).collect()),
            );
            c.srdf_problem(
                body,
                Diagnostic::error(
                    Code::UnknownLink,
                    format!(
                        "handle `{}` of the SRDF (line {}): body `{}` has no link `{}`",
                        s.name, s.line, body.name, s.link
                    ),
                )
                .with_label("in this SRDF")
                .with_suggestions(suggestions),
            );
            continue;
        }
        if !c.srdf_clearance(body, "handle", &s.name, s.line, s.clearance) {
            continue;
        }
        if !s.mask.iter().any(|&m| m) {
            c.srdf_problem(
                body,
                Diagnostic::error(
                    Code::InvalidSrdf,
                    format!(
                        "handle `{}` of the SRDF (line {}) has a mask of zeros: it constrains nothing",
                        s.name, s.line
                    ),
                )
                .with_label("in this SRDF")
                .with_help("a handle mask keeps at least one of x y z rx ry rz (1)"),
            );
            continue;
        }
        if let Some(d) = handle_extras_problem(s) {
            c.srdf_problem(body, d);
            continue;
        }
        let Ok((q, _)) = super::pose::normalise_quaternion(s.pose.quat_xyzw) else {
            c.srdf_problem(
                body,
                Diagnostic::error(
                    Code::InvalidSrdf,
                    format!(
                        "handle `{}` of the SRDF (line {}) has a zero quaternion",
                        s.name, s.line
                    ),
                )
                .with_label("in this SRDF"),
            );
            continue;
        };
        let pose = Pose {
            xyz: s.pose.xyz,
            quat_xyzw: q,
        };
        frames.push((
            ExtraFrame {
                name: s.name.clone(),
                link: s.link.clone(),
                placement: pose,
            },
            Origin::Srdf,
        ));
        out.push(HandleIr {
            name: format!("{}/{}", body.name, s.name),
            object: body.name.clone(),
            link: format!("{}/{}", body.name, s.link),
            placement: pose,
            clearance: s.clearance,
            mask: s.mask,
        });
    }
    out
}

/// The error for what HPP's `<handle>` may say and agimus does not express: an
/// `approaching_direction` other than x, a `<mask_complement>` other than the mask's
/// negation.
fn handle_extras_problem(s: &super::models::SrdfHandle) -> Option<Diagnostic> {
    if let Some(d) = s.approaching_direction {
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if !(n > 0.0 && (d[0] / n - 1.0).abs() < 1e-9) {
            return Some(
                Diagnostic::error(
                    Code::InvalidSrdf,
                    format!(
                        "handle `{}` of the SRDF (line {}) approaches along ({} {} {}); agimus approaches every handle along its x axis",
                        s.name, s.line, d[0], d[1], d[2]
                    ),
                )
                .with_label("in this SRDF")
                .with_help("rotate the handle frame so that its x axis is the approach direction, and drop `approaching_direction`"),
            );
        }
    }
    if let Some(mc) = s.mask_complement {
        if (0..6).any(|k| mc[k] == s.mask[k]) {
            return Some(
                Diagnostic::error(
                    Code::InvalidSrdf,
                    format!(
                        "handle `{}` of the SRDF (line {}) has a <mask_complement> that is not the negation of its <mask>; agimus's grasp complement is always the negation",
                        s.name, s.line
                    ),
                )
                .with_label("in this SRDF")
                .with_help("drop <mask_complement> (or write the negation of the mask)"),
            );
        }
    }
    None
}

fn collect_contacts(
    c: &mut Checker<'_>,
    body: &Body<'_>,
    yaml: Option<&NamedMap<ContactSpec>>,
    frames: &mut Vec<(ExtraFrame, Origin)>,
) -> Vec<ContactIr> {
    let mut out = Vec::new();
    let empty = NamedMap::default();
    let yaml = yaml.unwrap_or(&empty);
    let srdf: &[super::models::SrdfContact] = body.srdf.as_ref().map_or(&[], |s| &s.contacts);
    for (cname, spec) in yaml.iter() {
        let path = body.path.key("contacts").key(cname);
        let mut ok = c.check_link(
            body,
            &spec.link,
            &path.key("link"),
            &format!("contact `{cname}`"),
        );
        ok &= c.polygon(&spec.polygon, &path.key("polygon"));
        if let Some(s) = srdf.iter().find(|s| s.name == cname) {
            let same = s.link == spec.link
                && s.points.len() == spec.polygon.len()
                && s.points
                    .iter()
                    .zip(&spec.polygon)
                    .all(|(a, b)| a.iter().zip(b).all(|(x, y)| (x - y).abs() < SAME_TOLERANCE));
            c.same_as_srdf(body, "contact", cname, same, &path);
            if !same {
                continue;
            }
        }
        if ok {
            frames.push((
                ExtraFrame {
                    name: cname.to_string(),
                    link: spec.link.clone(),
                    placement: contact_frame(&spec.polygon),
                },
                Origin::Yaml(path),
            ));
            out.push(ContactIr {
                name: format!("{}/{cname}", body.name),
                owner: body.name.clone(),
                link: format!("{}/{}", body.name, spec.link),
                points: spec.polygon.clone(),
            });
        }
    }
    for s in srdf {
        if yaml.names().any(|n| n == s.name) {
            continue;
        }
        if body.urdf.as_ref().is_some_and(|u| !u.has_link(&s.link)) {
            c.srdf_problem(
                body,
                Diagnostic::error(
                    Code::UnknownLink,
                    format!(
                        "contact `{}` of the SRDF (line {}): body `{}` has no link `{}`",
                        s.name, s.line, body.name, s.link
                    ),
                )
                .with_label("in this SRDF"),
            );
            continue;
        }
        if let Some(problem) = check_polygon(&s.points) {
            let code = match problem {
                PolygonProblem::NotPlanar { .. } => Code::NonPlanarPolygon,
                PolygonProblem::NotConvex { .. } => Code::NonConvexPolygon,
                _ => Code::DegeneratePolygon,
            };
            c.srdf_problem(
                body,
                Diagnostic::error(code, format!("contact `{}` of the SRDF (line {}) is not a convex planar polygon of 3 or more points", s.name, s.line))
                    .with_label("in this SRDF"),
            );
            continue;
        }
        frames.push((
            ExtraFrame {
                name: s.name.clone(),
                link: s.link.clone(),
                placement: contact_frame(&s.points),
            },
            Origin::Srdf,
        ));
        out.push(ContactIr {
            name: format!("{}/{}", body.name, s.name),
            owner: body.name.clone(),
            link: format!("{}/{}", body.name, s.link),
            points: s.points.clone(),
        });
    }
    out
}

fn check_rules(
    c: &mut Checker<'_>,
    file: &TaskFile,
    grippers: &[String],
    handles: &[String],
) -> Option<(Vec<RuleIr>, Vec<usize>)> {
    let rules = valid(&file.rules)?;
    let mut out = Vec::new();
    let mut written_at = Vec::new();
    for (i, rule) in rules.iter().enumerate() {
        let Some(rule) = rule.valid() else {
            continue;
        };
        written_at.push(i);
        let path = DocPath::root().key("rules").index(i).key("grasps");
        let mut pairs = Vec::new();
        for (gp, hp) in rule.grasps.iter() {
            let kpath = path.key(gp);
            match full_match_regex(gp) {
                Err(e) => c.report_key(regex_error(gp, &e), &kpath),
                Ok(re) if matching(&re, grippers).is_empty() => {
                    if let Some(d) = patterns::no_match("gripper", gp, grippers) {
                        c.report_key(d, &kpath);
                    }
                }
                Ok(_) => {}
            }
            if !hp.is_empty() {
                match full_match_regex(hp) {
                    Err(e) => c.report(regex_error(hp, &e), &kpath),
                    Ok(re) if matching(&re, handles).is_empty() => {
                        if let Some(d) = patterns::no_match("handle", hp, handles) {
                            c.report(d, &kpath);
                        }
                    }
                    Ok(_) => {}
                }
            }
            pairs.push((gp.to_string(), hp.clone()));
        }
        out.push(RuleIr {
            grasps: pairs,
            allow: rule.allow,
        });
    }
    (!out.is_empty()).then_some((out, written_at))
}

/// The problem's initial state (its `initial.grasps`, `free` without them) and its goal
/// grasp state must be states of the graph: the first rule that applies to each must allow
/// it. The rules may refuse any other grasp vector, `free` included (as HPP's factory, the
/// graph then has no such state).
fn check_problem_states_allowed(
    c: &mut Checker<'_>,
    rules: &[RuleIr],
    written_at: &[usize],
    grippers: &[String],
    problem: &ProblemIr,
) {
    let matches =
        |pattern: &str, name: &str| full_match_regex(pattern).is_ok_and(|re| re.is_match(name));
    let ppath = DocPath::root().key("problem");
    let mut checks = vec![(
        "initial",
        problem.initial_grasps.as_deref().unwrap_or(&[]),
        problem
            .initial_grasps
            .as_ref()
            .map(|_| ppath.key("initial").key("grasps")),
    )];
    if let Some(goal) = &problem.goal_grasps {
        checks.push(("goal", goal, Some(ppath.key("goal").key("grasps"))));
    }
    for (which, grasps, written) in checks {
        let held = |g: &str| {
            grasps
                .iter()
                .find(|(x, _)| x == g)
                .map_or("", |(_, h)| h.as_str())
        };
        // A rule applies when every gripper a pair selects holds a handle its pattern
        // accepts (holding nothing = the empty name).
        let first = rules.iter().position(|r| {
            r.grasps.iter().all(|(gp, hp)| {
                grippers
                    .iter()
                    .filter(|g| matches(gp, g))
                    .all(|g| matches(hp, held(g)))
            })
        });
        let state = if grasps.is_empty() {
            "`free` (no gripper holds anything)".to_owned()
        } else {
            let names: Vec<String> = grippers
                .iter()
                .filter(|g| !held(g).is_empty())
                .map(|g| format!("{g} grasps {}", held(g)))
                .collect();
            format!("`{}`", names.join(" : "))
        };
        let (verb, place) = match which {
            "initial" => ("starts", "`problem.initial.grasps`"),
            _ => ("ends", "`problem.goal.grasps`"),
        };
        let hint = format!(
            "the problem {verb} there: put a rule allowing that grasp combination before, or change {place}"
        );
        let (message, label, path) = match first {
            Some(i) if !rules[i].allow => (
                format!("this rule refuses the {which} state {state}, where the problem {verb}"),
                format!("refuses the {which} state"),
                DocPath::root().key("rules").index(written_at[i]),
            ),
            Some(_) => continue,
            None => (
                format!(
                    "no rule applies to the {which} state {state}, so it is refused; the problem {verb} there"
                ),
                format!("no rule allows the {which} state"),
                written.unwrap_or_else(|| DocPath::root().key("rules")),
            ),
        };
        c.report(
            Diagnostic::error(Code::InvalidValue, message)
                .with_label(label)
                .with_help(hint),
            &path,
        );
    }
}

fn configuration(
    c: &mut Checker<'_>,
    bodies: &[Body<'_>],
    joints: Option<&NamedMap<f64>>,
    poses: Option<&NamedMap<PoseSpec>>,
    group_states: Option<&NamedMap<String>>,
    path: &DocPath,
) -> ConfigurationIr {
    let mut out = ConfigurationIr::default();
    let body_names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
    let unknown_body = |name: &str| {
        Diagnostic::error(Code::UnknownBody, format!("no body is named `{name}`"))
            .with_label("unknown body")
            .with_suggestions(closest_names(name, body_names.iter().copied()))
    };
    if let Some(gs) = group_states {
        for (robot, state) in gs.iter() {
            let gpath = path.key("group_states").key(robot);
            let Some(body) = bodies.iter().find(|b| b.name == robot) else {
                c.report_key(unknown_body(robot), &gpath);
                continue;
            };
            let states: &[super::models::SrdfGroupState] =
                body.srdf.as_ref().map_or(&[], |s| &s.group_states);
            let Some(st) = states.iter().find(|s| &s.name == state) else {
                let d = Diagnostic::error(
                    Code::UnknownGroupState,
                    format!("body `{robot}` has no SRDF group state `{state}`"),
                )
                .with_label("unknown group state");
                let d = if body.srdf.is_none() {
                    d.with_help(format!("body `{robot}` has no SRDF; group states come from its `<group_state>` elements"))
                } else {
                    d.with_suggestions(closest_names(state, states.iter().map(|s| s.name.as_str())))
                };
                c.report(d, &gpath);
                continue;
            };
            for (joint, values) in &st.joints {
                let scalar = body
                    .urdf
                    .as_ref()
                    .and_then(|u| u.joint(joint))
                    .filter(|j| j.kind.is_scalar());
                match (scalar, values.as_slice()) {
                    (Some(_), [v]) => out.joints.push((format!("{robot}/{joint}"), *v)),
                    (None, [x, y, z, qx, qy, qz, qw]) if body.root_joint == RootJoint::Freeflyer && body.urdf.as_ref().is_some_and(|u| u.joint(joint).is_none()) => {
                        if let Ok((q, _)) = super::pose::normalise_quaternion([*qx, *qy, *qz, *qw]) {
                            out.poses.push((robot.to_string(), Pose { xyz: [*x, *y, *z], quat_xyzw: q }));
                        }
                    }
                    _ => c.report(
                        Diagnostic::warning(
                            Code::UnknownJoint,
                            format!("group state `{state}` sets `{joint}`, which is not a 1-dof joint of `{robot}` nor its free-flyer root; ignored"),
                        )
                        .with_label("partly ignored"),
                        &gpath,
                    ),
                }
            }
        }
    }
    if let Some(joints) = joints {
        for (qname, value) in joints.iter() {
            let jpath = path.key("joints").key(qname);
            let Some((bname, jname)) = qname.split_once('/') else {
                let all: Vec<String> = bodies
                    .iter()
                    .flat_map(|b| {
                        b.urdf.iter().flat_map(|u| {
                            u.joints
                                .iter()
                                .filter(|j| j.kind.is_scalar())
                                .map(|j| format!("{}/{}", b.name, j.name))
                        })
                    })
                    .collect();
                c.report_key(
                    Diagnostic::error(
                        Code::UnknownJoint,
                        format!("joint `{qname}` must be written `<body>/<joint>`"),
                    )
                    .with_label("unqualified joint")
                    .with_suggestions(closest_names(qname, all.iter().map(String::as_str))),
                    &jpath,
                );
                continue;
            };
            let Some(body) = bodies.iter().find(|b| b.name == bname) else {
                c.report_key(unknown_body(bname), &jpath);
                continue;
            };
            let Some(urdf) = &body.urdf else {
                continue;
            };
            let Some(joint) = urdf.joint(jname) else {
                let names: Vec<&str> = urdf
                    .joints
                    .iter()
                    .filter(|j| j.kind.is_scalar())
                    .map(|j| j.name.as_str())
                    .collect();
                let s: Vec<String> = closest_names(jname, names)
                    .into_iter()
                    .map(|n| format!("{bname}/{n}"))
                    .collect();
                c.report_key(
                    Diagnostic::error(
                        Code::UnknownJoint,
                        format!("body `{bname}` has no joint `{jname}`"),
                    )
                    .with_label("unknown joint")
                    .with_suggestions(s),
                    &jpath,
                );
                continue;
            };
            if !joint.kind.is_scalar() {
                c.report_key(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!(
                            "joint `{qname}` is {:?}, not a 1-dof joint: it takes no value",
                            joint.kind
                        )
                        .to_lowercase(),
                    )
                    .with_label("not a 1-dof joint"),
                    &jpath,
                );
                continue;
            }
            if let Some((lo, hi)) = joint.limits {
                if value.is_nan() || *value < lo - 1e-9 || *value > hi + 1e-9 {
                    c.report(
                        Diagnostic::error(Code::OutOfLimits, format!("value {value} of joint `{qname}` is outside its limits [{lo}, {hi}]"))
                            .with_label("out of limits")
                            .with_help(format!("the URDF limits of `{jname}` are [{lo}, {hi}] (rad or m)")),
                        &jpath,
                    );
                    continue;
                }
            }
            out.joints.retain(|(n, _)| n != qname);
            out.joints.push((qname.to_string(), *value));
        }
    }
    if let Some(poses) = poses {
        for (bname, spec) in poses.iter() {
            let ppath = path.key("poses").key(bname);
            let Some(body) = bodies.iter().find(|b| b.name == bname) else {
                c.report_key(unknown_body(bname), &ppath);
                continue;
            };
            if body.root_joint == RootJoint::Fixed {
                c.report_key(
                    Diagnostic::error(Code::InvalidValue, format!("body `{bname}` has a fixed root joint: its pose is not part of the configuration"))
                        .with_label("fixed body")
                        .with_help("set its `base_pose`, or give it `root_joint: freeflyer`"),
                    &ppath,
                );
                continue;
            }
            if let Some(pose) = c.pose(Some(spec), &ppath) {
                out.poses.retain(|(n, _)| n != bname);
                out.poses.push((bname.to_string(), pose));
            }
        }
    }
    out
}

/// The grasps of the initial or goal state (`which`): known grippers and handles, each
/// handle held once, within the gripper's possible grasps.
fn grasp_state(
    c: &mut Checker<'_>,
    grasps: &NamedMap<String>,
    which: &str,
    grippers: &[GripperIr],
    gripper_names: &[String],
    handles: &[String],
    path: &DocPath,
) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for (g, h) in grasps.iter() {
        let gpath = path.key(g);
        let Some(gripper) = grippers.iter().find(|x| x.name == g) else {
            if gripper_names.iter().any(|x| x == g) {
                continue; // declared with an error, already reported
            }
            c.report_key(
                Diagnostic::error(Code::UnknownGripper, format!("no gripper is named `{g}`"))
                    .with_label("unknown gripper")
                    .with_help("grippers are named `<robot>/<gripper>`")
                    .with_suggestions(closest_names(g, gripper_names.iter().map(String::as_str))),
                &gpath,
            );
            continue;
        };
        if h.is_empty() {
            continue;
        }
        if !handles.iter().any(|x| x == h) {
            c.report(
                Diagnostic::error(Code::UnknownHandle, format!("no handle is named `{h}`"))
                    .with_label("unknown handle")
                    .with_help("handles are named `<object>/<handle>`")
                    .with_suggestions(closest_names(h, handles.iter().map(String::as_str))),
                &gpath,
            );
            continue;
        }
        if let Some((other, _)) = out.iter().find(|(_, x)| x == h) {
            c.report(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("handle `{h}` is already held by `{other}` in the {which} state"),
                )
                .with_label("held twice")
                .with_help("a handle is held by at most one gripper"),
                &gpath,
            );
            continue;
        }
        if let Some(allowed) = &gripper.possible_handles {
            if !allowed.iter().any(|x| x == h) {
                c.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("gripper `{g}` may not hold `{h}` (see its possible_grasps)"),
                    )
                    .with_label("not a possible grasp"),
                    &gpath,
                );
                continue;
            }
        }
        out.push((g.to_string(), h.clone()));
    }
    out
}
