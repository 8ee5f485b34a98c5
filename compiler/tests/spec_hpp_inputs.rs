//! What HPP scripts set up, in the task file: locked joints, joint bounds, handle masks,
//! ordered subsets of handles and grippers, grippers on objects, the `<mimic>` choice,
//! planner settings; HPP's semantics of `possible_grasps` and of rule patterns; starts
//! outside their bounds refused with the reason.

use std::path::{Path, PathBuf};

use agimus_compiler::emit::to_artifact;
use agimus_compiler::spec::{load, Code, Diagnostic, LoadOptions};
use agimus_compiler::{compile, CompileOptions};
use agimus_runtime::artifact::build_model;
use agimus_runtime::model::{PackageResolver, UrdfSource};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/ur5-pick-place/models")
}

/// The UR5 example's task with `edit` applied, written in a directory of its own (under
/// cargo's temporary directory for tests, kept for reading after a failure).
fn ur5(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let src =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/ur5-pick-place/hpp-benchmark.yaml");
    let text = std::fs::read_to_string(src)
        .unwrap()
        .replace("models/", &format!("{}/", models().display()));
    let edited = edit(text.clone());
    assert_ne!(edited, text, "{name}: the edit changed nothing");
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("hpp-inputs-{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("task.yaml");
    std::fs::write(&path, edited).unwrap();
    path
}

fn options() -> LoadOptions {
    LoadOptions {
        package_paths: Vec::new(),
        use_environment: false,
        xacro: None,
    }
}

fn errors(path: &Path) -> Vec<Diagnostic> {
    match load(path, &options()) {
        Ok(_) => panic!("{} should not load", path.display()),
        Err(d) => d.into_iter().filter(Diagnostic::is_error).collect(),
    }
}

fn robot_key(key: &str) -> impl Fn(String) -> String + '_ {
    move |t: String| {
        t.replacen(
            "    root_joint: fixed\n",
            &format!("    root_joint: fixed\n{key}\n"),
            1,
        )
    }
}

#[test]
fn locked_joints_reach_the_problem_and_the_model() {
    let path = ur5(
        "locked",
        robot_key("    locked_joints: {wrist_3_joint: 0.3}"),
    );
    let (task, warnings) = load(&path, &options()).expect("loads");
    assert_eq!(task.locked_joints, [("ur5/wrist_3_joint".to_string(), 0.3)]);
    // The initial and goal values (0) are replaced, with a warning each.
    assert!(task
        .problem
        .initial
        .joints
        .contains(&("ur5/wrist_3_joint".to_string(), 0.3)));
    assert!(task
        .problem
        .goal
        .joints
        .contains(&("ur5/wrist_3_joint".to_string(), 0.3)));
    assert_eq!(
        warnings
            .iter()
            .filter(|w| w.message.contains("is locked"))
            .count(),
        2
    );
    let compiled = compile(&task, &CompileOptions::default()).unwrap();
    let artifact = to_artifact(&compiled).unwrap();
    let model = build_model(&artifact, &PackageResolver::new()).unwrap();
    let j = model.joint(model.joint_id("ur5/wrist_3_joint").unwrap());
    assert_eq!(model.lower_limits()[j.idx_q], 0.3);
    assert_eq!(model.upper_limits()[j.idx_q], 0.3);
    // Outside its bounds, and on a joint that is not 1-dof: errors.
    let path = ur5(
        "locked-out",
        robot_key("    locked_joints: {wrist_3_joint: 4.0, wrist_3_link-tool0_fixed_joint: 0}"),
    );
    let e = errors(&path);
    assert!(
        e.iter().any(|d| d.code == Code::OutOfLimits
            && d.path.as_deref() == Some("robots.ur5.locked_joints.wrist_3_joint")),
        "{e:?}"
    );
    assert!(
        e.iter().any(|d| d.message.contains("not a 1-dof joint")),
        "{e:?}"
    );
}

#[test]
fn joint_bounds_replace_the_urdf_limits_and_bound_the_start() {
    let path = ur5(
        "bounds",
        robot_key("    joint_bounds: {elbow_joint: [0, 2]}"),
    );
    let (task, _) = load(&path, &options()).expect("loads");
    assert_eq!(
        task.joint_bounds,
        [("ur5/elbow_joint".to_string(), 0.0, 2.0)]
    );
    let path = ur5(
        "bounds-out",
        robot_key("    joint_bounds: {elbow_joint: [-1, 0]}"),
    );
    let e = errors(&path);
    assert!(
        e.iter()
            .any(|d| d.code == Code::OutOfLimits && d.message.contains("ur5/elbow_joint")),
        "{e:?}"
    );
}

#[test]
fn a_start_outside_its_translation_bounds_is_an_error_that_names_hpp() {
    let path = ur5("translation", |t| {
        t.replace(
            "[[0.2, 0.9], [-0.6, 0.6], [-0.1, 1.0]]",
            "[[-1, 0.45], [-0.6, 0.6], [-0.1, 1.0]]",
        )
    });
    let e = errors(&path);
    let d = e
        .iter()
        .find(|d| d.code == Code::OutOfLimits)
        .unwrap_or_else(|| panic!("{e:?}"));
    assert_eq!(d.path.as_deref(), Some("problem.initial.poses.box"));
    assert!(d.help.as_deref().unwrap_or("").contains("HPP"), "{d:?}");
}

#[test]
fn handle_masks_subsets_and_object_grippers() {
    let path = ur5("objects", |t| {
        t.replace(
            "    contacts:\n      # bottom face",
            "    handle_masks: {handle: [true, true, true, false, true, true]}\n    grippers:\n      magnet: {link: base_link, clearance: 0.01}\n    contacts:\n      # bottom face",
        )
        .replacen("robots:", "grippers: [box/magnet, ur5/gripper]\nrobots:", 1)
    });
    let (task, _) = load(&path, &options()).expect("loads");
    assert_eq!(task.handles[0].mask, [true, true, true, false, true, true]);
    let names: Vec<&str> = task.grippers.iter().map(|g| g.name.as_str()).collect();
    assert_eq!(names, ["box/magnet", "ur5/gripper"]);
    assert_eq!(task.grippers[0].robot, "box");
    let compiled = compile(&task, &CompileOptions::default()).unwrap();
    // The partial mask gives a grasp complement and level-set transitions.
    assert!(compiled.graph.transitions.iter().any(|t| compiled
        .graph
        .names
        .get(t.name)
        .ends_with("_ls")));
    // A handle list naming an unknown handle: an error with the closest name.
    let path = ur5("use-handles", |t| {
        t.replace(
            "    contacts:\n      # bottom face",
            "    use_handles: [handel]\n    contacts:\n      # bottom face",
        )
    });
    let e = errors(&path);
    let d = e
        .iter()
        .find(|d| d.code == Code::UnknownHandle)
        .unwrap_or_else(|| panic!("{e:?}"));
    assert_eq!(d.suggestions, ["handle"]);
}

#[test]
fn planner_settings_reach_the_artifact() {
    let path = ur5("planner", |t| {
        t.replacen(
            "robots:",
            "planner: {error_threshold: 1.0e-3, max_projection_iterations: 20}\nrobots:",
            1,
        )
    });
    let (task, _) = load(&path, &options()).expect("loads");
    let compiled = compile(&task, &CompileOptions::default()).unwrap();
    let artifact = to_artifact(&compiled).unwrap();
    assert_eq!(artifact.planner.error_threshold, Some(1e-3));
    assert_eq!(artifact.planner.max_projection_iterations, Some(20));
    assert_eq!(artifact.planner.max_iterations, None);
    let path = ur5("planner-bad", |t| {
        t.replacen(
            "robots:",
            "planner: {error_threshold: -1, max_iterations: 0}\nrobots:",
            1,
        )
    });
    assert_eq!(errors(&path).len(), 2);
}

#[test]
fn mimic_joints_follow_or_are_independent() {
    let dir = std::env::temp_dir().join(format!("agimus-mimic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("hand.urdf"),
        r#"<robot name="hand"><link name="base"/><link name="a"/><link name="b"/>
<joint name="ja" type="prismatic"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
<joint name="jb" type="prismatic"><parent link="base"/><child link="b"/><axis xyz="-1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/><mimic joint="ja" multiplier="1"/></joint>
</robot>"#,
    )
    .unwrap();
    let write = |settings: &str| {
        let p = dir.join("task.yaml");
        std::fs::write(
            &p,
            format!("version: 1\nrobots:\n  hand: {{urdf: hand.urdf}}\n{settings}"),
        )
        .unwrap();
        p
    };
    let (follow, _) = load(&write(""), &options()).unwrap();
    assert!(matches!(follow.system.bodies[0].urdf, UrdfSource::File(_)));
    let (independent, _) = load(
        &write("settings: {mimic_joints: independent}\n"),
        &options(),
    )
    .unwrap();
    match &independent.system.bodies[0].urdf {
        UrdfSource::Text(t) => {
            assert!(!t.contains("<mimic"), "{t}");
            assert!(t.contains("name=\"jb\""));
        }
        other => panic!("{other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn possible_grasps_as_hpp_a_gripper_listed_nowhere_holds_nothing() {
    let path = ur5("possible", |t| {
        t.replace(
            "    contacts:\n      # bottom face",
            "    grippers:\n      magnet: {link: base_link, clearance: 0.01}\n    contacts:\n      # bottom face",
        )
        .replacen(
            "    root_joint: fixed\n",
            "    root_joint: fixed\n    possible_grasps: {gripper: [\"box/handle\"]}\n",
            1,
        )
    });
    let (task, _) = load(&path, &options()).expect("loads");
    let magnet = task
        .grippers
        .iter()
        .find(|g| g.name == "box/magnet")
        .unwrap();
    assert_eq!(magnet.possible_handles.as_deref(), Some(&[][..]));
    let gripper = task
        .grippers
        .iter()
        .find(|g| g.name == "ur5/gripper")
        .unwrap();
    assert_eq!(
        gripper.possible_handles.as_deref(),
        Some(&["box/handle".to_string()][..])
    );
}

#[test]
fn rule_patterns_hpp_prefixes_warn_and_the_empty_hand_is_quiet() {
    let path = ur5("rules", |t| {
        t.replacen(
            "problem:",
            "rules:\n  - {grasps: {ur5/grip: box/hand}, allow: true}\n  - {grasps: {ur5/gripper: \"^$\"}, allow: true}\nproblem:",
            1,
        )
    });
    let (_, warnings) = load(&path, &options()).expect("loads");
    let hpp: Vec<&Diagnostic> = warnings
        .iter()
        .filter(|w| w.code == Code::PatternMatchesNothing)
        .collect();
    assert_eq!(hpp.len(), 2, "{warnings:?}");
    assert!(hpp.iter().all(|w| w.message.contains("HPP")), "{hpp:?}");
    assert!(hpp.iter().any(|w| w.message.contains("`ur5/gripper`")));
    assert!(hpp.iter().any(|w| w.message.contains("`box/handle`")));
}

#[test]
fn talos_with_only_the_left_gripper_listed_has_hpps_graph() {
    // The Talos example without its rules, `possible_grasps` naming the left gripper and two
    // handles: HPP's factory gives 9 states and 23 transitions (the right gripper holds
    // nothing); when an unlisted gripper could hold anything, it was 43 and 145.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/talos-box-flip");
    let text = std::fs::read_to_string(dir.join("task.yaml")).unwrap();
    let rules = text.find("\nrules:").expect("the example has rules");
    let after = text[rules + 1..]
        .find("\n\n")
        .map_or(text.len(), |k| rules + 1 + k);
    let edited = format!("{}{}", &text[..rules], &text[after..])
        .replace("models/", &format!("{}/models/", dir.display()))
        .replacen(
            "    balance:",
            "    possible_grasps: {left_gripper: [\"box/h[12]\"]}\n    balance:",
            1,
        );
    let out = std::env::temp_dir().join(format!("agimus-talos-pg-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let path = out.join("task.yaml");
    std::fs::write(&path, edited).unwrap();
    let (task, _) = load(&path, &options()).expect("loads");
    let compiled = compile(&task, &CompileOptions::default()).unwrap();
    assert_eq!(compiled.graph.states.len(), 9);
    assert_eq!(compiled.graph.transitions.len(), 23);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_misspelt_link_of_a_disabled_pair_is_a_warning_with_the_srdf_line() {
    let srdf = std::fs::read_to_string(models().join("ur5.srdf"))
        .unwrap()
        .replace(
            "link2=\"wrist_2_link\" reason=\"Never\"",
            "link2=\"wrist_2_linkk\" reason=\"Never\"",
        );
    let line = srdf
        .lines()
        .position(|l| l.contains("wrist_2_linkk"))
        .unwrap()
        + 1;
    let dir = std::env::temp_dir().join(format!("agimus-srdf-pair-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let srdf_path = dir.join("ur5.srdf");
    std::fs::write(&srdf_path, srdf).unwrap();
    let path = ur5("srdf-pair", |t| {
        t.replacen(
            &format!("{}/ur5.srdf", models().display()),
            &srdf_path.display().to_string(),
            1,
        )
    });
    let (_, warnings) = load(&path, &options()).expect("a warning, not an error");
    let pair: Vec<&Diagnostic> = warnings
        .iter()
        .filter(|w| w.code == Code::UnknownLink)
        .collect();
    assert_eq!(pair.len(), 1, "{warnings:?}");
    let w = pair[0];
    assert!(w.message.contains(&format!("line {line}")), "{w:?}");
    assert!(w.message.contains("`wrist_2_linkk`"), "{w:?}");
    assert!(w.suggestions.iter().any(|s| s == "wrist_2_link"), "{w:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
