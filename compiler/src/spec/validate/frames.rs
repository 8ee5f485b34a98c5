//! The frames a body's grippers, handles and contacts place on its links. Each is defined
//! in the task file (YAML) or in the body's SRDF (HPP's `<gripper>`, `<handle>`,
//! `<contact>`); one generic merge ([`merge`]) serves the three kinds: the YAML items in
//! their order, checked, then the SRDF items no YAML item of the same name replaces. A
//! name defined in both places must say the same (a warning) or it is an error.
//!
//! Invariants of the result: every item's link exists in its body's URDF; its frame name
//! is unique in the body and distinct from every link name (a gripper, handle, contact and
//! link of one body share one namespace); a contact's frame has its origin at the
//! polygon's centroid, z along the outward normal and x along the first edge.

use agimus_runtime::geometry::newell_normal;
use agimus_runtime::math::Pose;
use agimus_runtime::model::ExtraFrame;

use super::bodies::{balance, Body, BodyKind};
use super::checker::Checker;
use crate::ir::{BalanceIr, ContactIr, GripperIr, HandleIr, ObjectIr};
use crate::spec::diagnostic::{Code, Diagnostic};
use crate::spec::models::{SrdfContact, SrdfGripper, SrdfHandle};
use crate::spec::path::DocPath;
use crate::spec::polygon::{check_polygon, PolygonProblem};
use crate::spec::pose::normalise_quaternion;
use crate::spec::suggest::closest_names;
use crate::spec::task_file::{ContactSpec, GripperSpec, HandleSpec};
use crate::spec::tolerant::NamedMap;

/// Numbers of YAML and SRDF definitions that differ by less than this are equal.
const SAME_TOLERANCE: f64 = 1e-9;

/// Where a gripper, handle or contact was defined.
#[derive(Clone, Debug, PartialEq)]
enum Origin {
    /// In the YAML, at this path (the item's key).
    Yaml(DocPath),
    /// In the SRDF of the body (diagnostics point at the body's `srdf` key).
    Srdf,
}

/// What the bodies' frames give the task, in body order.
#[derive(Default)]
pub(super) struct Frames {
    pub(super) grippers: Vec<GripperIr>,
    pub(super) handles: Vec<HandleIr>,
    pub(super) objects: Vec<ObjectIr>,
    pub(super) environment_contacts: Vec<ContactIr>,
    pub(super) balance: Vec<BalanceIr>,
}

/// A gripper, handle or contact as one definition gives it, with local names: the frame
/// it places on a link and what its kind adds (the clearance and finger joints of a
/// gripper, the clearance and mask of a handle, the polygon of a contact; the defaults
/// for the others).
#[derive(Clone, Debug)]
struct FrameDef {
    name: String,
    link: String,
    /// `X_LF` of a gripper or handle; a contact's frame follows from its points.
    placement: Pose,
    clearance: f64,
    joints: Vec<String>,
    mask: [bool; 6],
    points: Vec<[f64; 3]>,
}

impl FrameDef {
    fn new(name: &str, link: &str, placement: Pose) -> FrameDef {
        FrameDef {
            name: name.to_owned(),
            link: link.to_owned(),
            placement,
            clearance: 0.0,
            joints: Vec::new(),
            mask: [true; 6],
            points: Vec::new(),
        }
    }

    /// Whether two definitions of one name say the same, to [`SAME_TOLERANCE`].
    fn same(&self, other: &FrameDef) -> bool {
        let close = |a: f64, b: f64| (a - b).abs() < SAME_TOLERANCE;
        self.link == other.link
            && (!self.points.is_empty() || poses_equal(&self.placement, &other.placement))
            && close(self.clearance, other.clearance)
            && self.joints == other.joints
            && self.mask == other.mask
            && self.points.len() == other.points.len()
            && self
                .points
                .iter()
                .zip(&other.points)
                .all(|(a, b)| a.iter().zip(b).all(|(x, y)| close(*x, *y)))
    }

    /// The frame it places on its link (for a contact, the frame of its polygon: call
    /// once the polygon is checked).
    fn frame(&self) -> ExtraFrame {
        ExtraFrame {
            name: self.name.clone(),
            link: self.link.clone(),
            placement: if self.points.is_empty() {
                self.placement
            } else {
                contact_frame(&self.points)
            },
        }
    }
}

/// A YAML definition of a gripper, handle or contact.
trait YamlItem {
    fn link(&self) -> &str;
    /// Checks what its kind adds to the link (reported under `path`): the definition,
    /// `None` when its placement is invalid, and whether it is usable.
    fn check(
        &self,
        c: &mut Checker<'_>,
        body: &Body<'_>,
        name: &str,
        path: &DocPath,
    ) -> (Option<FrameDef>, bool);
}

/// The name and line of an SRDF element.
trait SrdfElement {
    fn name(&self) -> &str;
    fn line(&self) -> u32;
}

/// [`SrdfElement`] for the element types of [`crate::spec::models`], which all have `name`
/// and `line` fields.
macro_rules! srdf_element {
    ($t:ty) => {
        impl SrdfElement for $t {
            fn name(&self) -> &str {
                &self.name
            }

            fn line(&self) -> u32 {
                self.line
            }
        }
    };
}

/// An SRDF definition of a gripper, handle or contact.
trait SrdfItem: SrdfElement {
    /// The definition as written (its quaternion not yet normalised).
    fn written(&self) -> FrameDef;
    /// Checks what its kind adds to the link (reported at the body's `srdf` key);
    /// whether it is usable.
    fn check(&self, c: &mut Checker<'_>, body: &Body<'_>) -> bool;
}

/// The items of one kind (`word`, under the body's key `key`) of `body`: the YAML items
/// in order, then the SRDF items no YAML item replaces. Usable items also get their frame
/// in `frames`.
fn merge<Y: YamlItem, S: SrdfItem>(
    c: &mut Checker<'_>,
    body: &Body<'_>,
    word: &str,
    key: &str,
    yaml: Option<&NamedMap<Y>>,
    srdf: &[S],
    frames: &mut Vec<(ExtraFrame, Origin)>,
) -> Vec<FrameDef> {
    let mut out = Vec::new();
    let empty = NamedMap::default();
    let yaml = yaml.unwrap_or(&empty);
    for (name, item) in yaml.iter() {
        let path = body.path.key(key).key(name);
        let what = format!("{word} `{name}`");
        let link_ok = c.check_link(body, item.link(), &path.key("link"), &what);
        let (def, usable) = item.check(c, body, name, &path);
        let Some(def) = def else {
            continue;
        };
        if let Some(s) = srdf.iter().find(|s| s.name() == name) {
            let same = s.written().same(&def);
            c.same_as_srdf(body, word, name, same, &path);
            if !same {
                continue;
            }
        }
        if link_ok && usable {
            frames.push((def.frame(), Origin::Yaml(path)));
            out.push(def);
        }
    }
    for s in srdf {
        if yaml.names().any(|n| n == s.name()) {
            continue;
        }
        let mut def = s.written();
        let mut ok = srdf_link(c, body, word, s, &def.link);
        ok &= s.check(c, body);
        match normalise_quaternion(def.placement.quat_xyzw) {
            Ok((q, _)) => def.placement.quat_xyzw = q,
            Err(_) => {
                c.srdf_problem(
                    body,
                    Diagnostic::error(
                        Code::InvalidSrdf,
                        format!(
                            "{word} `{}` of the SRDF (line {}) has a zero quaternion",
                            s.name(),
                            s.line()
                        ),
                    )
                    .with_label("in this SRDF"),
                );
                ok = false;
            }
        }
        if ok {
            frames.push((def.frame(), Origin::Srdf));
            out.push(def);
        }
    }
    out
}

/// Whether the link of an SRDF item exists in the body's URDF (else an error naming the
/// closest links).
fn srdf_link(
    c: &mut Checker<'_>,
    body: &Body<'_>,
    word: &str,
    s: &impl SrdfItem,
    link: &str,
) -> bool {
    let Some(urdf) = &body.urdf else {
        return true;
    };
    if urdf.has_link(link) {
        return true;
    }
    let suggestions = closest_names(link, urdf.links.iter().map(String::as_str));
    c.srdf_problem(
        body,
        Diagnostic::error(
            Code::UnknownLink,
            format!(
                "{word} `{}` of the SRDF (line {}): body `{}` has no link `{link}`",
                s.name(),
                s.line(),
                body.name
            ),
        )
        .with_label("in this SRDF")
        .with_suggestions(suggestions),
    );
    false
}

impl YamlItem for GripperSpec {
    fn link(&self) -> &str {
        &self.link
    }

    fn check(
        &self,
        c: &mut Checker<'_>,
        body: &Body<'_>,
        name: &str,
        path: &DocPath,
    ) -> (Option<FrameDef>, bool) {
        let mut ok = c.clearance(self.clearance, &path.key("clearance"));
        let joints = self.joints.clone().unwrap_or_default();
        for (i, j) in joints.iter().enumerate() {
            ok &= c.check_joint(
                body,
                j,
                &path.key("joints").index(i),
                &format!("gripper `{name}`"),
            );
        }
        let def = c
            .pose(self.pose.as_ref(), &path.key("pose"))
            .map(|pose| FrameDef {
                clearance: self.clearance,
                joints,
                ..FrameDef::new(name, &self.link, pose)
            });
        (def, ok)
    }
}

srdf_element!(SrdfGripper);

impl SrdfItem for SrdfGripper {
    fn written(&self) -> FrameDef {
        FrameDef {
            clearance: self.clearance,
            joints: self.joints.clone(),
            ..FrameDef::new(&self.name, &self.link, self.pose)
        }
    }

    fn check(&self, c: &mut Checker<'_>, body: &Body<'_>) -> bool {
        let mut ok = true;
        for j in &self.joints {
            if body.urdf.as_ref().is_some_and(|u| u.joint(j).is_none()) {
                c.srdf_problem(
                    body,
                    Diagnostic::error(
                        Code::UnknownJoint,
                        format!(
                            "gripper `{}` of the SRDF (line {}): body `{}` has no joint `{j}`",
                            self.name, self.line, body.name
                        ),
                    )
                    .with_label("in this SRDF"),
                );
                ok = false;
            }
        }
        ok & c.srdf_clearance(body, "gripper", &self.name, self.line, self.clearance)
    }
}

impl YamlItem for HandleSpec {
    fn link(&self) -> &str {
        &self.link
    }

    fn check(
        &self,
        c: &mut Checker<'_>,
        _body: &Body<'_>,
        name: &str,
        path: &DocPath,
    ) -> (Option<FrameDef>, bool) {
        let mut ok = c.clearance(self.clearance, &path.key("clearance"));
        let mut mask = [true; 6];
        if let Some(m) = self.mask {
            match c.mask(&m, &path.key("mask")) {
                Some(m) => mask = m,
                None => ok = false,
            }
        }
        let def = c
            .pose(self.pose.as_ref(), &path.key("pose"))
            .map(|pose| FrameDef {
                clearance: self.clearance,
                mask,
                ..FrameDef::new(name, &self.link, pose)
            });
        (def, ok)
    }
}

srdf_element!(SrdfHandle);

impl SrdfItem for SrdfHandle {
    fn written(&self) -> FrameDef {
        FrameDef {
            clearance: self.clearance,
            mask: self.mask,
            ..FrameDef::new(&self.name, &self.link, self.pose)
        }
    }

    fn check(&self, c: &mut Checker<'_>, body: &Body<'_>) -> bool {
        if !c.srdf_clearance(body, "handle", &self.name, self.line, self.clearance) {
            return false;
        }
        if !self.mask.iter().any(|&m| m) {
            c.srdf_problem(
                body,
                Diagnostic::error(
                    Code::InvalidSrdf,
                    format!(
                        "handle `{}` of the SRDF (line {}) has a mask of zeros: it constrains nothing",
                        self.name, self.line
                    ),
                )
                .with_label("in this SRDF")
                .with_help("a handle mask keeps at least one of x y z rx ry rz (1)"),
            );
            return false;
        }
        if let Some(d) = handle_extras_problem(self) {
            c.srdf_problem(body, d);
            return false;
        }
        true
    }
}

impl YamlItem for ContactSpec {
    fn link(&self) -> &str {
        &self.link
    }

    fn check(
        &self,
        c: &mut Checker<'_>,
        _body: &Body<'_>,
        name: &str,
        path: &DocPath,
    ) -> (Option<FrameDef>, bool) {
        let ok = c.polygon(&self.polygon, &path.key("polygon"));
        let def = FrameDef {
            points: self.polygon.clone(),
            ..FrameDef::new(name, &self.link, Pose::IDENTITY)
        };
        (Some(def), ok)
    }
}

srdf_element!(SrdfContact);

impl SrdfItem for SrdfContact {
    fn written(&self) -> FrameDef {
        FrameDef {
            points: self.points.clone(),
            ..FrameDef::new(&self.name, &self.link, Pose::IDENTITY)
        }
    }

    fn check(&self, c: &mut Checker<'_>, body: &Body<'_>) -> bool {
        let Some(problem) = check_polygon(&self.points) else {
            return true;
        };
        let code = match problem {
            PolygonProblem::NotPlanar { .. } => Code::NonPlanarPolygon,
            PolygonProblem::NotConvex { .. } => Code::NonConvexPolygon,
            _ => Code::DegeneratePolygon,
        };
        c.srdf_problem(
            body,
            Diagnostic::error(
                code,
                format!(
                    "contact `{}` of the SRDF (line {}) is not a convex planar polygon of 3 or more points",
                    self.name, self.line
                ),
            )
            .with_label("in this SRDF"),
        );
        false
    }
}

/// The grippers, handles, contacts and balance of every body, their frames set as the
/// bodies' extra frames.
pub(super) fn collect(c: &mut Checker<'_>, bodies: &mut [Body<'_>]) -> Frames {
    let mut out = Frames::default();
    for body in bodies.iter_mut() {
        let mut frames: Vec<(ExtraFrame, Origin)> = Vec::new();
        let srdf = body.srdf.as_ref();
        let srdf_grippers: &[SrdfGripper] = srdf.map_or(&[], |s| &s.grippers);
        let yaml_grippers = body
            .robot
            .and_then(|r| r.grippers.as_ref())
            .or(body.object.and_then(|o| o.grippers.as_ref()));
        let mut grippers = Vec::new();
        if body.robot.is_some() || body.object.is_some() {
            grippers = merge(
                c,
                body,
                "gripper",
                "grippers",
                yaml_grippers,
                srdf_grippers,
                &mut frames,
            )
            .into_iter()
            .map(|d| gripper_ir(body, d))
            .collect();
        }
        if body.robot.is_some() {
            out.balance.extend(balance(c, body));
        }
        let mut handles = Vec::new();
        if let Some(o) = body.object {
            let srdf_handles: &[SrdfHandle] = srdf.map_or(&[], |s| &s.handles);
            handles = merge(
                c,
                body,
                "handle",
                "handles",
                o.handles.as_ref(),
                srdf_handles,
                &mut frames,
            )
            .into_iter()
            .map(|d| handle_ir(body, d))
            .collect();
            c.apply_handle_masks(body, o.handle_masks.as_ref(), &mut handles);
            let before: Vec<String> = handles.iter().map(|h| h.name.clone()).collect();
            handles = c.select(
                body,
                o.use_handles.as_deref(),
                "use_handles",
                "handle",
                handles,
                |h: &HandleIr| &h.name,
            );
            drop_unused_frames(body, &mut frames, &before, handles.iter().map(|h| &h.name));
        }
        let yaml_contacts = body
            .object
            .and_then(|o| o.contacts.as_ref())
            .or(body.environment.and_then(|e| e.contacts.as_ref()));
        let srdf_contacts: &[SrdfContact] = srdf.map_or(&[], |s| &s.contacts);
        let contacts: Vec<ContactIr> = merge(
            c,
            body,
            "contact",
            "contacts",
            yaml_contacts,
            srdf_contacts,
            &mut frames,
        )
        .into_iter()
        .map(|d| contact_ir(body, d))
        .collect();
        let use_contacts = body
            .object
            .and_then(|o| o.use_contacts.as_deref())
            .or(body.environment.and_then(|e| e.use_contacts.as_deref()))
            .map(|wanted| with_all_polygons(wanted, srdf_contacts, &body.name, &contacts));
        let before: Vec<String> = contacts.iter().map(|k| k.name.clone()).collect();
        let contacts = c.select(
            body,
            use_contacts.as_deref(),
            "use_contacts",
            "contact",
            contacts,
            |k: &ContactIr| &k.name,
        );
        drop_unused_frames(body, &mut frames, &before, contacts.iter().map(|k| &k.name));
        check_frame_names(c, body, &frames);
        body.extra_frames = frames.into_iter().map(|(f, _)| f).collect();
        out.grippers.extend(grippers);
        match body.kind {
            BodyKind::Object => {
                let first = out.handles.len();
                out.handles.extend(handles);
                let physics = body
                    .object
                    .and_then(|o| o.physics.as_ref())
                    .and_then(|p| c.physics(p, &body.path.key("physics")));
                out.objects.push(ObjectIr {
                    name: body.name.clone(),
                    handles: (first..out.handles.len()).collect(),
                    contacts,
                    physics,
                });
            }
            BodyKind::Environment => out.environment_contacts.extend(contacts),
            BodyKind::Robot => {}
        }
    }
    out
}

/// `wanted` (a `use_contacts:` list) with, after it, the other polygons of each SRDF
/// `<contact>` it names (`<name>_1`, `<name>_2`, ..., those not listed already): HPP's
/// contact of that name is all its polygons (a box's two opposite faces, either of which
/// may rest on the support). Appended at the end, so that diagnostics on the listed names
/// keep their indices. Only polygons among `contacts` (those that checked) are added.
fn with_all_polygons(
    wanted: &[String],
    srdf: &[SrdfContact],
    body: &str,
    contacts: &[ContactIr],
) -> Vec<String> {
    let mut out = wanted.to_vec();
    let defined = |local: &str| contacts.iter().any(|k| k.name == format!("{body}/{local}"));
    for w in wanted {
        for s in srdf.iter().filter(|s| s.polygon > 0 && &s.element == w) {
            if !out.contains(&s.name) && defined(&s.name) {
                out.push(s.name.clone());
            }
        }
    }
    out
}

/// Frame names are unique per body and distinct from its link names.
fn check_frame_names(c: &mut Checker<'_>, body: &Body<'_>, frames: &[(ExtraFrame, Origin)]) {
    for (i, (frame, origin)) in frames.iter().enumerate() {
        let clash_frame = frames[..i].iter().any(|(f, _)| f.name == frame.name);
        let clash_link = body.urdf.as_ref().is_some_and(|u| u.has_link(&frame.name));
        if !(clash_frame || clash_link) {
            continue;
        }
        let what = if clash_link {
            "a link of the URDF"
        } else {
            "another gripper, handle or contact"
        };
        let d = Diagnostic::error(
            Code::DuplicateName,
            format!(
                "frame name `{}/{}` is also the name of {what}",
                body.name, frame.name
            ),
        )
        .with_label("name used twice")
        .with_help(
            "grippers, handles, contacts and links of one body share one namespace; rename one",
        );
        match origin {
            Origin::Yaml(p) => c.report_key(d, p),
            Origin::Srdf => c.report(d, &body.path.key("srdf")),
        }
    }
}

fn gripper_ir(body: &Body<'_>, d: FrameDef) -> GripperIr {
    GripperIr {
        name: format!("{}/{}", body.name, d.name),
        robot: body.name.clone(),
        link: format!("{}/{}", body.name, d.link),
        placement: d.placement,
        clearance: d.clearance,
        joints: d
            .joints
            .iter()
            .map(|j| format!("{}/{j}", body.name))
            .collect(),
        possible_handles: None,
    }
}

fn handle_ir(body: &Body<'_>, d: FrameDef) -> HandleIr {
    HandleIr {
        name: format!("{}/{}", body.name, d.name),
        object: body.name.clone(),
        link: format!("{}/{}", body.name, d.link),
        placement: d.placement,
        clearance: d.clearance,
        mask: d.mask,
    }
}

fn contact_ir(body: &Body<'_>, d: FrameDef) -> ContactIr {
    ContactIr {
        name: format!("{}/{}", body.name, d.name),
        owner: body.name.clone(),
        link: format!("{}/{}", body.name, d.link),
        points: d.points,
    }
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

/// The error for what HPP's `<handle>` may say and agimus does not express: an
/// `approaching_direction` other than x, a `<mask_complement>` other than the mask's
/// negation.
fn handle_extras_problem(s: &SrdfHandle) -> Option<Diagnostic> {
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
    let normal = newell_normal(points);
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
