//! Which gripper may hold which handle: the names the task declares (items with errors
//! included, so that a bad gripper or handle does not make every rule naming it look
//! wrong too), each robot's `possible_grasps` (patterns over handle names, HPP's
//! `grasps` dictionary), and the `rules` (ordered patterns over gripper and handle names,
//! HPP's `setRules`: the first that applies allows or refuses a grasp combination).
//!
//! Patterns are regular expressions matched against whole qualified names; one that
//! matches nothing is a warning naming the closest names (HPP's prefix matching is told
//! apart in `patterns.rs`). The problem's initial and goal states must be allowed.

use super::bodies::{Body, BodyKind};
use super::checker::{regex_error, valid, Checker};
use super::patterns;
use crate::ir::{GripperIr, ProblemIr, RuleIr};
use crate::spec::diagnostic::{Code, Diagnostic};
use crate::spec::path::DocPath;
use crate::spec::rules::{full_match_regex, matching};
use crate::spec::suggest::closest_names;
use crate::spec::task_file::TaskFile;

/// The qualified gripper and handle names the bodies declare, in declaration order (a
/// handle list is the object's `use_handles` when it has one).
pub(super) fn declared_names(bodies: &[Body<'_>]) -> (Vec<String>, Vec<String>) {
    let mut gripper_names: Vec<String> = Vec::new();
    let mut handle_names: Vec<String> = Vec::new();
    for body in bodies {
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
    (gripper_names, handle_names)
}

/// Sets each gripper's possible handles from its robot's `possible_grasps`.
pub(super) fn possible_grasps(
    c: &mut Checker<'_>,
    bodies: &[Body<'_>],
    grippers: &mut [GripperIr],
    handle_names: &[String],
) {
    for body in bodies {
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
                        let m = matching(&re, handle_names);
                        if m.is_empty() {
                            if let Some(d) = patterns::no_match("handle", p, handle_names) {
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
        for g in grippers.iter_mut() {
            if g.possible_handles.is_none() {
                g.possible_handles = Some(Vec::new());
            }
        }
    }
}

/// The rules, checked, and the index in the file of each (an invalid rule is skipped).
pub(super) fn check_rules(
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
pub(super) fn check_problem_states_allowed(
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
