//! The `problem`: where the task starts and what it must reach — configurations (joint
//! values, body poses, SRDF group states) and grasp states (which gripper holds which
//! handle) — and what `plan` and `run` need of it (a start pose of every object, poses
//! within the bodies' translation bounds). Joint values in rad or m, poses as placements
//! of the body's root in the world.

use agimus_runtime::math::Pose;
use agimus_runtime::model::RootJoint;

use super::bodies::{Body, BodyKind};
use super::checker::{valid, Checker};
use crate::ir::{ConfigurationIr, GripperIr, ProblemIr};
use crate::spec::diagnostic::{Code, Diagnostic};
use crate::spec::models::SrdfGroupState;
use crate::spec::path::DocPath;
use crate::spec::pose::normalise_quaternion;
use crate::spec::suggest::closest_names;
use crate::spec::task_file::{PoseSpec, ProblemSpec, TaskFile};
use crate::spec::tolerant::{NamedMap, Tolerant};

/// The problem of `file` (empty when it has none), checked against the bodies and the
/// declared grippers and handles.
pub(super) fn problem(
    c: &mut Checker<'_>,
    file: &TaskFile,
    bodies: &[Body<'_>],
    grippers: &[GripperIr],
    gripper_names: &[String],
    handle_names: &[String],
) -> ProblemIr {
    let top = DocPath::root();
    let mut problem = ProblemIr::default();
    if let Some(p) = valid(&file.problem) {
        let ppath = top.key("problem");
        if let Some(init) = valid(&p.initial) {
            if let Some(ig) = &init.grasps {
                problem.initial_grasps = Some(grasp_state(
                    c,
                    ig,
                    "initial",
                    grippers,
                    gripper_names,
                    handle_names,
                    &ppath.key("initial").key("grasps"),
                ));
            }
            problem.initial = configuration(
                c,
                bodies,
                init.joints.as_ref(),
                init.poses.as_ref(),
                init.group_states.as_ref(),
                &ppath.key("initial"),
            );
        }
        if let Some(goal) = valid(&p.goal) {
            let gpath = ppath.key("goal");
            problem.goal = configuration(
                c,
                bodies,
                goal.joints.as_ref(),
                goal.poses.as_ref(),
                goal.group_states.as_ref(),
                &gpath,
            );
            if let Some(gg) = &goal.grasps {
                problem.goal_grasps = Some(grasp_state(
                    c,
                    gg,
                    "goal",
                    grippers,
                    gripper_names,
                    handle_names,
                    &gpath.key("grasps"),
                ));
            }
        }
    }
    check_problem(c, bodies, file.problem.as_ref(), &problem);
    problem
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
            let states: &[SrdfGroupState] = body.srdf.as_ref().map_or(&[], |s| &s.group_states);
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
                        if let Ok((q, _)) = normalise_quaternion([*qx, *qy, *qz, *qw]) {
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
