//! Robot joints as an HPP script sets them up: `locked_joints` (HPP's `createLockedJoint`
//! added to the whole graph), `joint_bounds` (`setJointBounds`), the `<mimic>` choice, and
//! the check that the start and the goal lie within the bounds.
//!
//! A locked joint keeps its value in every state and transition: the compiler writes the
//! value into the initial and goal configurations, and the planner holds the joint there
//! (the artifact lists it). Bounds replace the URDF limits, for sampling and for every
//! configuration of the plan: unlike an HPP script that removes its joint-bound validation
//! (`clearConfigValidations`), a start outside its bounds is an error here, not a start the
//! planner may leave.

use super::bodies::BodyKind;
use super::{Body, Checker, Code, Diagnostic, DocPath};
use crate::ir::{ConfigurationIr, ProblemIr};
use agimus_runtime::model::RootJoint;

/// The locked joints and the bound overrides of every robot, qualified.
#[allow(clippy::type_complexity)]
pub(super) fn locks_and_bounds(
    c: &mut Checker<'_>,
    bodies: &[Body<'_>],
) -> (Vec<(String, f64)>, Vec<(String, f64, f64)>) {
    let mut locks = Vec::new();
    let mut bounds: Vec<(String, f64, f64)> = Vec::new();
    for body in bodies.iter().filter(|b| b.kind == BodyKind::Robot) {
        let Some(robot) = body.robot else { continue };
        for (joint, [lo, hi]) in robot.joint_bounds.iter().flat_map(|m| m.iter()) {
            let path = body.path.key("joint_bounds").key(joint);
            if !scalar_joint(c, body, joint, &path, "joint_bounds") {
                continue;
            }
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                c.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("bounds of `{joint}` must be finite, [lower, upper] with lower <= upper; found [{lo}, {hi}]"),
                    )
                    .with_label("empty interval"),
                    &path,
                );
                continue;
            }
            bounds.push((format!("{}/{joint}", body.name), *lo, *hi));
        }
        for (joint, value) in robot.locked_joints.iter().flat_map(|m| m.iter()) {
            let path = body.path.key("locked_joints").key(joint);
            if !scalar_joint(c, body, joint, &path, "locked_joints") {
                continue;
            }
            let qualified = format!("{}/{joint}", body.name);
            let limits = bounds
                .iter()
                .find(|(n, _, _)| *n == qualified)
                .map(|&(_, lo, hi)| (lo, hi))
                .or_else(|| {
                    body.urdf
                        .as_ref()
                        .and_then(|u| u.joint(joint))
                        .and_then(|j| j.limits)
                });
            if let Some((lo, hi)) = limits {
                if !value.is_finite() || *value < lo - 1e-9 || *value > hi + 1e-9 {
                    c.report(
                        Diagnostic::error(
                            Code::OutOfLimits,
                            format!("`{qualified}` is locked at {value}, outside its bounds [{lo}, {hi}]"),
                        )
                        .with_label("out of bounds"),
                        &path,
                    );
                    continue;
                }
            }
            locks.push((qualified, *value));
        }
    }
    (locks, bounds)
}

/// Whether `joint` is a 1-dof joint of `body` (reports it otherwise).
fn scalar_joint(
    c: &mut Checker<'_>,
    body: &Body<'_>,
    joint: &str,
    path: &DocPath,
    key: &str,
) -> bool {
    if !c.check_joint(body, joint, path, key) {
        return false;
    }
    let scalar = body
        .urdf
        .as_ref()
        .and_then(|u| u.joint(joint))
        .is_some_and(|j| j.kind.is_scalar());
    if !scalar {
        c.report_key(
            Diagnostic::error(
                Code::InvalidValue,
                format!("`{joint}` of `{}` is not a 1-dof joint", body.name),
            )
            .with_label("not a 1-dof joint")
            .with_help("a root joint is held by `root_joint: fixed` and `base_pose`"),
            path,
        );
        return false;
    }
    true
}

/// Writes every locked value into the initial and goal configurations; a different value
/// given there is replaced, with a warning.
pub(super) fn apply_locks(c: &mut Checker<'_>, problem: &mut ProblemIr, locks: &[(String, f64)]) {
    let problem_path = DocPath::root().key("problem");
    for (section, configuration) in [
        ("initial", &mut problem.initial),
        ("goal", &mut problem.goal),
    ] {
        for (joint, value) in locks {
            match configuration.joints.iter_mut().find(|(n, _)| n == joint) {
                Some((_, given)) if (*given - value).abs() > 1e-12 => {
                    c.report_key(
                        Diagnostic::warning(
                            Code::InvalidValue,
                            format!("`{joint}` is locked at {value}: its {section} value {given} is replaced"),
                        )
                        .with_label("locked joint"),
                        &problem_path.key(section).key("joints").key(joint),
                    );
                    *given = *value;
                }
                Some(_) => {}
                None => configuration.joints.push((joint.clone(), *value)),
            }
        }
    }
}

/// Reports start and goal values outside their bounds: object and robot root translations
/// outside `translation_bounds`, joints outside their `joint_bounds`.
pub(super) fn check_start_bounds(
    c: &mut Checker<'_>,
    bodies: &[Body<'_>],
    problem: &ProblemIr,
    bounds: &[(String, f64, f64)],
) {
    for (section, configuration) in [("initial", &problem.initial), ("goal", &problem.goal)] {
        check_configuration(c, bodies, section, configuration, bounds);
    }
}

fn check_configuration(
    c: &mut Checker<'_>,
    bodies: &[Body<'_>],
    section: &str,
    configuration: &ConfigurationIr,
    bounds: &[(String, f64, f64)],
) {
    let path = DocPath::root().key("problem").key(section);
    for (name, pose) in &configuration.poses {
        let Some(body) = bodies.iter().find(|b| &b.name == name) else {
            continue;
        };
        let Some(tb) = body.translation_bounds else {
            continue;
        };
        let axes = if body.root_joint == RootJoint::Planar {
            2
        } else {
            3
        };
        for k in 0..axes {
            let [lo, hi] = tb[k];
            let v = pose.xyz[k];
            if v < lo - 1e-9 || v > hi + 1e-9 {
                let axis = ["x", "y", "z"][k];
                c.report_key(
                    Diagnostic::error(
                        Code::OutOfLimits,
                        format!("the {section} {axis} = {v} of `{name}` is outside its translation bounds [{lo}, {hi}]"),
                    )
                    .with_label("outside its bounds")
                    .with_help(format!(
                        "bounds hold for every configuration here, so no plan can start or end outside them (an HPP script that removes its joint-bound validation only samples within them): widen `objects.{name}.translation_bounds` (or the body's) to include {v}"
                    )),
                    &path.key("poses").key(name),
                );
            }
        }
    }
    for (joint, value) in &configuration.joints {
        if let Some(&(_, lo, hi)) = bounds.iter().find(|(n, _, _)| n == joint) {
            if *value < lo - 1e-9 || *value > hi + 1e-9 {
                c.report_key(
                    Diagnostic::error(
                        Code::OutOfLimits,
                        format!("the {section} value {value} of `{joint}` is outside its joint_bounds [{lo}, {hi}]"),
                    )
                    .with_label("outside its bounds")
                    .with_help("widen the robot's `joint_bounds` or change the value"),
                    &path.key("joints").key(joint),
                );
            }
        }
    }
}

/// Drops the `<mimic>` elements of a body's URDF (`settings.mimic_joints: independent`):
/// every joint becomes a coordinate of its own, as in HPP and Pinocchio.
pub(super) fn drop_mimic_tags(body: &mut Body<'_>) {
    let text = match (&body.urdf_text, &body.urdf_path) {
        (Some(t), _) => t.clone(),
        (None, Some(p)) => match std::fs::read_to_string(p) {
            Ok(t) => t,
            Err(_) => return, // reported when it was read
        },
        (None, None) => return,
    };
    let Ok(doc) = roxmltree::Document::parse(&text) else {
        return; // reported by the URDF reader
    };
    let mut ranges: Vec<std::ops::Range<usize>> = doc
        .descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == "mimic")
        .filter(|n| n.parent_element().is_some_and(|p| p.has_tag_name("joint")))
        .map(|n| n.range())
        .collect();
    if ranges.is_empty() {
        return;
    }
    ranges.sort_by_key(|r| r.start);
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for r in ranges {
        out.push_str(&text[at..r.start]);
        at = r.end;
    }
    out.push_str(&text[at..]);
    body.urdf_text = Some(out);
}
