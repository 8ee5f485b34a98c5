//! Good task files load, and the IR holds what they say (values checked by hand).

use std::path::Path;

use agimus_compiler::spec::{load, LoadOptions, Severity};
use agimus_runtime::model::{RootJoint, UrdfSource};

fn options() -> LoadOptions {
    LoadOptions {
        package_paths: Vec::new(),
        use_environment: false,
        xacro: None,
    }
}

#[test]
fn good_task_builds_the_expected_ir() {
    let (ir, warnings) = match load(Path::new("tests/in/good.yaml"), &options()) {
        Ok(x) => x,
        Err(d) => panic!("{}", agimus_compiler::spec::render_plain(&d)),
    };
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(ir.name, "good-task");

    // Bodies in order robots, objects, environment, with their root joints.
    let bodies: Vec<(&str, RootJoint)> = ir
        .system
        .bodies
        .iter()
        .map(|b| (b.name.as_str(), b.root_joint))
        .collect();
    assert_eq!(
        bodies,
        vec![
            ("arm", RootJoint::Fixed),
            ("box", RootJoint::Freeflyer),
            ("table", RootJoint::Fixed)
        ]
    );
    match &ir.system.bodies[0].urdf {
        UrdfSource::File(p) => assert!(p.ends_with("tests/in/models/arm.urdf"), "{p:?}"),
        other => panic!("{other:?}"),
    }
    assert!(ir.system.bodies[0]
        .srdf
        .as_deref()
        .unwrap()
        .contains("<gripper name=\"hand\""));
    assert_eq!(
        ir.system.bodies[1].translation_bounds,
        Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.0]])
    );

    // YAML grippers first, then the SRDF's; names qualified.
    let g: Vec<&str> = ir.grippers.iter().map(|g| g.name.as_str()).collect();
    assert_eq!(g, vec!["arm/pinch", "arm/hand"]);
    let hand = &ir.grippers[1];
    assert_eq!(hand.link, "arm/tool0");
    assert_eq!(hand.clearance, 0.02);
    assert_eq!(hand.joints, vec!["arm/finger_joint"]);
    // SRDF text form is x y z qw qx qy qz: "0 0 0.05 1 0 0 0" is the identity rotation.
    assert_eq!(hand.placement.xyz, [0.0, 0.0, 0.05]);
    assert_eq!(hand.placement.quat_xyzw, [0.0, 0.0, 0.0, 1.0]);
    assert_eq!(
        ir.grippers[0].possible_handles.as_deref(),
        Some(&["box/side".to_string(), "box/top".to_string()][..])
    );
    assert_eq!(
        hand.possible_handles.as_deref(),
        Some(&["box/side".to_string(), "box/top".to_string()][..])
    );

    let h: Vec<&str> = ir.handles.iter().map(|h| h.name.as_str()).collect();
    assert_eq!(h, vec!["box/side", "box/top"]);
    assert_eq!(ir.handles[0].mask, [true, true, true, true, true, false]);
    // yaw = pi: quaternion (0, 0, 1, 0).
    let q = ir.handles[0].placement.quat_xyzw;
    assert!((q[2] - 1.0).abs() < 1e-12 && q[3].abs() < 1e-12, "{q:?}");
    assert_eq!(ir.objects[0].handles, vec![0, 1]);
    assert_eq!(ir.objects[0].contacts[0].name, "box/bottom");
    assert_eq!(ir.objects[0].contacts[0].points.len(), 4);
    assert_eq!(ir.environment_contacts[0].name, "table/top");
    assert_eq!(ir.environment_contacts[0].link, "table/base_link");

    // Extra frames: grippers on the arm, handles and the contact on the box.
    let frames: Vec<&str> = ir.system.bodies[1]
        .extra_frames
        .iter()
        .map(|f| f.name.as_str())
        .collect();
    assert_eq!(frames, vec!["side", "top", "bottom"]);
    // The contact frame sits at the polygon centroid with z along the outward normal
    // (the bottom face, clockwise seen from above: normal -z).
    let bottom = &ir.system.bodies[1].extra_frames[2].placement;
    assert!(
        bottom
            .xyz
            .iter()
            .zip([0.0, 0.0, -0.05])
            .all(|(a, b)| (a - b).abs() < 1e-12),
        "{bottom:?}"
    );
    let [x, y, _, w] = bottom.quat_xyzw;
    let zz = 1.0 - 2.0 * (x * x + y * y); // R[2][2]
    assert!((zz + 1.0).abs() < 1e-9, "{:?} {w}", bottom.quat_xyzw);

    let rules = ir.rules.as_ref().unwrap();
    assert_eq!(rules.len(), 2);
    assert_eq!(
        rules[0].grasps,
        vec![
            ("arm/hand".to_string(), "box/top".to_string()),
            ("arm/pinch".to_string(), "box/side".to_string())
        ]
    );
    assert!(!rules[0].allow && rules[1].allow);
    assert_eq!(ir.settings.preplacement_distance, 0.08);
    assert_eq!(ir.settings.placement_margin, 1e-4);

    // group state home (shoulder 0.5, elbow -1.0) then the explicit wrist value.
    assert_eq!(
        ir.problem.initial.joints,
        vec![
            ("arm/shoulder_joint".to_string(), 0.5),
            ("arm/elbow_joint".to_string(), -1.0),
            ("arm/wrist_joint".to_string(), 0.25)
        ]
    );
    assert_eq!(ir.problem.initial.poses[0].0, "box");
    assert_eq!(ir.problem.initial.poses[0].1.xyz, [0.5, 0.0, 0.0501]);
    assert_eq!(
        ir.problem.goal.joints,
        vec![("arm/shoulder_joint".to_string(), 1.0)]
    );
    assert_eq!(
        ir.problem.goal_grasps,
        Some(vec![("arm/hand".to_string(), "box/top".to_string())])
    );
}

#[test]
fn examples_load_without_errors() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let entries = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("the examples folder {}: {e}", dir.display()));
    let mut loaded = 0;
    for entry in entries.flatten() {
        let task = entry.path().join("task.yaml");
        if !task.exists() {
            continue;
        }
        match load(&task, &options()) {
            Ok((ir, warnings)) => {
                assert!(warnings.iter().all(|w| w.severity == Severity::Warning));
                assert!(!ir.system.bodies.is_empty());
                loaded += 1;
            }
            Err(d) => panic!(
                "{}:\n{}",
                task.display(),
                agimus_compiler::spec::render_plain(&d)
            ),
        }
    }
    assert!(loaded > 0, "no example found in {}", dir.display());
}
