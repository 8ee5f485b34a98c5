//! [`Checker`]: what every check of the task file shares — the source and its YAML tree
//! (to place a diagnostic at a document path), the resolution of model files, and the
//! diagnostics found so far — and the checks of single values that several constructs
//! use (links and joints of a body, clearances, poses, polygons, SRDF conflicts).

use std::path::PathBuf;

use agimus_runtime::math::Pose;
use agimus_runtime::model::PackageResolver;

use super::Body;
use crate::spec::diagnostic::{Code, Diagnostic};
use crate::spec::path::DocPath;
use crate::spec::polygon::{check_polygon, PolygonProblem};
use crate::spec::pose::{pose_from_spec, PoseProblem};
use crate::spec::source::SourceFile;
use crate::spec::suggest::closest_names;
use crate::spec::task_file::PoseSpec;
use crate::spec::tolerant::Tolerant;
use crate::spec::yaml::Node;

/// The state of one validation.
pub(super) struct Checker<'a> {
    pub(super) source: &'a SourceFile,
    pub(super) root: &'a Node,
    pub(super) dir: PathBuf,
    pub(super) resolver: PackageResolver,
    /// The xacro program, if any.
    pub(super) xacro: Option<PathBuf>,
    pub(super) diagnostics: Vec<Diagnostic>,
}

impl<'a> Checker<'a> {
    pub(super) fn report(&mut self, d: Diagnostic, path: &DocPath) {
        let (span, _) = self.root.locate(path, false);
        self.diagnostics.push(
            d.with_path(path.to_string())
                .located(self.source, Some(span)),
        );
    }

    pub(super) fn report_key(&mut self, d: Diagnostic, path: &DocPath) {
        let (span, _) = self.root.locate(path, true);
        self.diagnostics.push(
            d.with_path(path.to_string())
                .located(self.source, Some(span)),
        );
    }

    pub(super) fn pose(&mut self, spec: Option<&PoseSpec>, path: &DocPath) -> Option<Pose> {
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

    pub(super) fn check_link(
        &mut self,
        body: &Body<'_>,
        link: &str,
        path: &DocPath,
        what: &str,
    ) -> bool {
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

    pub(super) fn check_joint(
        &mut self,
        body: &Body<'_>,
        joint: &str,
        path: &DocPath,
        what: &str,
    ) -> bool {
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

    pub(super) fn clearance(&mut self, value: f64, path: &DocPath) -> bool {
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
    pub(super) fn same_as_srdf(
        &mut self,
        body: &Body<'_>,
        kind: &str,
        name: &str,
        same: bool,
        path: &DocPath,
    ) {
        let srdf = body.srdf_file.unwrap_or("the SRDF");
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

    /// Whether an SRDF gripper's or handle's clearance is a distance >= 0 (else an error).
    pub(super) fn srdf_clearance(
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

    /// Reports a problem of an SRDF-defined item at the body's `srdf` key.
    pub(super) fn srdf_problem(&mut self, body: &Body<'_>, d: Diagnostic) {
        let path = body.path.key("srdf");
        self.report(d, &path);
    }

    pub(super) fn polygon(&mut self, points: &[[f64; 3]], path: &DocPath) -> bool {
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

/// The value of a task-file field that was given and is valid.
pub(super) fn valid<T>(field: &Option<Tolerant<T>>) -> Option<&T> {
    field.as_ref().and_then(Tolerant::valid)
}

pub(super) use agimus_runtime::error_chain;

/// The error for an invalid pattern of a rule or a possible grasp.
pub(super) fn regex_error(pattern: &str, error: &str) -> Diagnostic {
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
