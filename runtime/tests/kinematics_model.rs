//! Model building from URDF/SRDF: SRDF parsing of the reference and golden SRDFs (HPP
//! gripper/handle/contact elements, both `<position>` forms), SRDF data in the model
//! (disabled pairs, groups), `package://` resolution, mesh policies, xacro detection and
//! the errors of malformed inputs.

use std::path::{Path, PathBuf};

use agimus_runtime::math::{Pose, Se3};
use agimus_runtime::model::{
    parse_srdf, BodyDescription, BuildOptions, ExtraFrame, GeometryShape, MeshPolicy, Model,
    ModelError, PackageResolver, RootJoint, SystemDescription, UrdfSource,
};
use nalgebra::{Matrix3, Vector3};

fn shared() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn body(name: &str, urdf: UrdfSource) -> BodyDescription {
    BodyDescription {
        name: name.to_owned(),
        urdf,
        srdf: None,
        root_joint: RootJoint::Fixed,
        base_pose: Pose::IDENTITY,
        extra_frames: Vec::new(),
        translation_bounds: None,
        collision: Default::default(),
    }
}

fn system(bodies: Vec<BodyDescription>) -> SystemDescription {
    SystemDescription { bodies }
}

const DESCRIBE: BuildOptions = BuildOptions {
    mesh_policy: MeshPolicy::Describe,
};

/// A fresh, empty scratch directory for this test process.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("agimus-model-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn talos_srdf_grippers_groups_and_states() {
    let srdf = parse_srdf(&read(&shared().join("reference-models/talos.srdf"))).unwrap();
    assert_eq!(srdf.robot_name.as_deref(), Some("talos"));
    assert_eq!(srdf.disabled_collisions.len(), 459);
    let left = srdf
        .grippers
        .iter()
        .find(|g| g.name == "left_gripper")
        .unwrap();
    assert_eq!(left.link, "gripper_left_base_link");
    assert_eq!(left.clearance, 0.03);
    assert_eq!(left.joints, vec!["gripper_left_joint".to_owned()]);
    // Text `0 0 -0.13 0.707106 0 0.707106 0` is x y z qw qx qy qz: a quarter turn about y.
    let expected = Se3::new(
        Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0),
        Vector3::new(0.0, 0.0, -0.13),
    );
    assert!(left.placement.approx_eq(&expected, 1e-6));
    let right = srdf
        .grippers
        .iter()
        .find(|g| g.name == "right_gripper")
        .unwrap();
    // `0 -0.707106 0 0.707106` (qw qx qy qz): a half turn about (-1, 0, 1)/√2.
    assert!(
        (right.placement.rotation * Vector3::new(-1.0, 0.0, 1.0) - Vector3::new(-1.0, 0.0, 1.0))
            .norm()
            < 1e-5
    );
    assert!((right.placement.rotation * Vector3::y() + Vector3::y()).norm() < 1e-5);
    let all = srdf.groups.iter().find(|g| g.name == "all").unwrap();
    assert_eq!(all.subgroups.len(), 6);
    let l_arm = srdf.groups.iter().find(|g| g.name == "l_arm").unwrap();
    assert_eq!(l_arm.chains[0].tip_link, "wrist_left_ft_tool_link");
    let hs = srdf
        .group_states
        .iter()
        .find(|s| s.name == "half_sitting")
        .unwrap();
    assert_eq!(hs.group, "all");
    assert_eq!(hs.joints[0].joint, "root_joint");
    assert_eq!(
        hs.joints[0].values,
        vec![0.0, 0.0, 1.01927, 0.0, 0.0, 0.0, 1.0]
    );
    assert!(hs.position.line > 1);
    // Positions point at the element.
    let text = read(&shared().join("reference-models/talos.srdf"));
    assert!(text[left.position.offset..].starts_with("<gripper name=\"left_gripper\""));
    let line = text.lines().nth(left.position.line as usize - 1).unwrap();
    assert!(line.contains("left_gripper"));
}

#[test]
fn ur5_gripper_srdf() {
    let srdf = parse_srdf(&read(&shared().join("reference-models/ur5_gripper.srdf"))).unwrap();
    assert_eq!(srdf.disabled_collisions.len(), 17);
    let g = &srdf.grippers[0];
    assert_eq!(
        (g.name.as_str(), g.link.as_str(), g.clearance),
        ("gripper", "tool0", 0.03)
    );
    // qw = 0.5, (qx, qy, qz) = (-0.5, -0.5, -0.5).
    let expected =
        Se3::from_quaternion_xyzw([-0.5, -0.5, -0.5, 0.5], Vector3::new(0.0, 0.0, 0.055));
    assert!(g.placement.approx_eq(&expected, 1e-15));
    // Maps x to z, hand-computed: R = [[0,1,0],[0,0,1],[1,0,0]].
    assert!(
        (g.placement.rotation - Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0)).amax()
            < 1e-15
    );
}

#[test]
fn golden_srdfs_handles_and_contacts() {
    let dir = shared().join("hpp-golden/models");
    let b = parse_srdf(&read(&dir.join("box.srdf"))).unwrap();
    let h = &b.handles[0];
    assert_eq!(
        (h.name.as_str(), h.link.as_str(), h.clearance),
        ("handle", "base_link", 0.05)
    );
    assert_eq!(h.mask, [true; 6]);
    // xyzw = (0, 1/√2, 0, 1/√2): a quarter turn about y, x axis pointing down (-z).
    assert!((h.placement.rotation * Vector3::x() + Vector3::z()).norm() < 1e-15);
    let c = &b.contacts[0];
    assert_eq!(c.name, "bottom");
    assert_eq!(c.points.len(), 4);
    assert_eq!(c.points[1], Vector3::new(-0.02, 0.02, -0.02));
    assert_eq!(c.shapes, vec![vec![0, 1, 2, 3]]);
    // Outward normal (p1 - p0) x (p2 - p1) is -z.
    let n = (c.points[1] - c.points[0]).cross(&(c.points[2] - c.points[1]));
    assert!(n.z < 0.0 && n.x.abs() < 1e-15 && n.y.abs() < 1e-15);

    let tb = parse_srdf(&read(&dir.join("talos_box.srdf"))).unwrap();
    let names: Vec<&str> = tb.handles.iter().map(|h| h.name.as_str()).collect();
    assert_eq!(names, ["handle1", "handle3", "handle2", "handle4"]);
    assert_eq!(tb.contacts.len(), 2);
    let table = parse_srdf(&read(&dir.join("table.srdf"))).unwrap();
    let top = &table.contacts[0];
    let n = (top.points[1] - top.points[0]).cross(&(top.points[2] - top.points[1]));
    assert!(n.z > 0.0);
    for f in ["talos_table.srdf", "talos_box.srdf"] {
        parse_srdf(&read(&dir.join(f))).unwrap();
    }
}

#[test]
fn position_forms_agree() {
    // The same placement written scalar-first as text and as xyz/xyzw attributes.
    let (w, x, y, z) = (0.9238795325112867, 0.0, 0.3826834323650898, 0.0);
    let text = format!(
        r#"<robot name="r">
  <gripper name="a" clearance="0.01"><position> 0.1 0.2 0.3 {w} {x} {y} {z} </position><link name="l"/></gripper>
  <gripper name="b"><position xyz="0.1 0.2 0.3" xyzw="{x} {y} {z} {w}"/><link name="l"/></gripper>
  <handle name="h"><position xyz="0.1 0.2 0.3" rpy="0 0.7853981633974483 0"/><link name="l"/><mask>1 1 1 0 0 1</mask></handle>
</robot>"#
    );
    let s = parse_srdf(&text).unwrap();
    assert!(s.grippers[0]
        .placement
        .approx_eq(&s.grippers[1].placement, 1e-15));
    assert!(s.grippers[0]
        .placement
        .approx_eq(&s.handles[0].placement, 1e-15));
    assert_eq!(s.grippers[1].clearance, 0.0);
    assert_eq!(s.handles[0].mask, [true, true, true, false, false, true]);
}

#[test]
fn srdf_errors_have_positions() {
    let missing = parse_srdf("<robot>\n  <disable_collisions link1=\"a\"/>\n</robot>").unwrap_err();
    match missing {
        ModelError::SrdfMissingAttribute {
            attribute,
            line,
            column,
            ..
        } => {
            assert_eq!((attribute, line, column), ("link2", 2, 3));
        }
        e => panic!("unexpected {e}"),
    }
    let count = parse_srdf("<robot>\n<gripper name=\"g\"><position>0 0 0 1</position><link name=\"l\"/></gripper></robot>").unwrap_err();
    assert!(
        matches!(
            count,
            ModelError::SrdfValueCount {
                found: 4,
                line: 2,
                ..
            }
        ),
        "{count}"
    );
    assert!(count.to_string().contains("scalar first"));
    let nan = parse_srdf(
        "<robot><handle name=\"h\"><position xyz=\"0 0 x\"/><link name=\"l\"/></handle></robot>",
    )
    .unwrap_err();
    assert!(matches!(nan, ModelError::SrdfInvalidNumber { .. }), "{nan}");
    let index = parse_srdf("<robot><contact name=\"c\"><link name=\"l\"/><point>0 0 0 1 0 0 0 1 0</point><shape>3 0 1 5</shape></contact></robot>").unwrap_err();
    assert!(
        matches!(
            index,
            ModelError::SrdfContactIndex {
                index: 5,
                points: 3,
                ..
            }
        ),
        "{index}"
    );
    let no_link = parse_srdf("<robot><gripper name=\"g\"/></robot>").unwrap_err();
    assert!(matches!(
        no_link,
        ModelError::SrdfMissingChild { child: "link", .. }
    ));
    assert!(matches!(
        parse_srdf("<robot>").unwrap_err(),
        ModelError::SrdfXml { .. }
    ));
}

#[test]
fn talos_model_with_srdf() {
    let mut b = body(
        "talos",
        UrdfSource::File(shared().join("reference-models/talos_reduced.urdf")),
    );
    b.root_joint = RootJoint::Freeflyer;
    b.srdf = Some(read(&shared().join("reference-models/talos.srdf")));
    let m =
        Model::build_with_options(&system(vec![b]), &PackageResolver::new(), &DESCRIBE).unwrap();
    assert_eq!((m.nq(), m.nv()), (39, 38));
    let a = m.frame_id("talos/arm_left_1_link").unwrap();
    let c = m.frame_id("talos/arm_left_2_link").unwrap();
    assert!(m.is_collision_disabled(a, c) && m.is_collision_disabled(c, a));
    assert!(!m.disabled_collision_pairs().is_empty());
    let group = |n: &str| m.groups().iter().find(|g| g.name == n).unwrap();
    let l_arm = &group("talos/l_arm").joints;
    assert_eq!(l_arm.len(), 7);
    assert!(l_arm
        .iter()
        .all(|j| m.joint(*j).name.starts_with("talos/arm_left_")));
    // all = arms 7 + 7, legs 6 + 6, head 2, torso 2.
    assert_eq!(group("talos/all").joints.len(), 30);
    assert!(m.bodies()[0].srdf.as_ref().unwrap().grippers.len() == 2);
    for w in m.warnings() {
        assert!(w.to_string().contains("talos"));
    }
    // Every link has a frame; the sole frames are merged onto the ankle joints.
    let sole = m.frame(m.frame_id("talos/left_sole_link").unwrap());
    assert_eq!(sole.parent_joint, m.joint_id("talos/leg_left_6_joint"));
}

#[test]
fn package_resolution() {
    let dir = scratch("packages");
    std::fs::create_dir_all(dir.join("src/my_pkg/meshes")).unwrap();
    std::fs::create_dir_all(dir.join("install/share/other_pkg")).unwrap();
    let by_path = PackageResolver::new().with_package_path(dir.join("src"));
    assert_eq!(
        by_path.resolve("package://my_pkg/meshes/a.stl").unwrap(),
        dir.join("src/my_pkg/meshes/a.stl")
    );
    // A ROS_PACKAGE_PATH entry may be the package directory itself.
    let ros = PackageResolver::new().with_ros_package_path(&format!(
        "/nonexistent:{}",
        dir.join("src/my_pkg").display()
    ));
    assert_eq!(
        ros.resolve("package://my_pkg/x.dae").unwrap(),
        dir.join("src/my_pkg/x.dae")
    );
    let ament =
        PackageResolver::new().with_ament_prefix_path(&dir.join("install").display().to_string());
    assert_eq!(
        ament.resolve("package://other_pkg/m.obj").unwrap(),
        dir.join("install/share/other_pkg/m.obj")
    );
    let err = by_path.resolve("package://missing_pkg/a.stl").unwrap_err();
    assert!(
        matches!(&err, ModelError::UnresolvedPackage { package, .. } if package == "missing_pkg")
    );
    assert!(
        err.to_string().contains("missing_pkg") && err.to_string().contains("ROS_PACKAGE_PATH")
    );
    assert_eq!(
        by_path.resolve("file:///abs/m.stl").unwrap(),
        PathBuf::from("/abs/m.stl")
    );
    assert_eq!(
        by_path
            .resolve_relative_to("meshes/m.stl", Some(Path::new("/base")))
            .unwrap(),
        PathBuf::from("/base/meshes/m.stl")
    );
    assert!(matches!(
        by_path.resolve("http://x/y").unwrap_err(),
        ModelError::UnsupportedUri { .. }
    ));
    let _ = std::fs::remove_dir_all(&dir);
}

const MESH_URDF: &str = r#"<robot name="m">
  <link name="base"><collision><geometry><mesh filename="package://my_pkg/meshes/a.stl" scale="2 2 2"/></geometry></collision></link>
</robot>"#;

#[test]
fn mesh_policies() {
    let dir = scratch("meshes");
    std::fs::create_dir_all(dir.join("my_pkg/meshes")).unwrap();
    let resolver = PackageResolver::new().with_package_path(&dir);
    let sys = system(vec![body("m", UrdfSource::Text(MESH_URDF.to_owned()))]);
    // Resolved but absent: refused under Require, described under Describe.
    let err = Model::build(&sys, &resolver).unwrap_err();
    assert!(matches!(err, ModelError::MissingMesh { .. }), "{err}");
    std::fs::write(dir.join("my_pkg/meshes/a.stl"), b"solid a\nendsolid a\n").unwrap();
    let m = Model::build(&sys, &resolver).unwrap();
    match &m.collision_geometries()[0].shape {
        GeometryShape::Mesh { path, scale } => {
            assert_eq!(path, &dir.join("my_pkg/meshes/a.stl"));
            assert_eq!(scale, &[2.0, 2.0, 2.0]);
        }
        s => panic!("unexpected {s:?}"),
    }
    // Unresolvable package.
    let err = Model::build(&sys, &PackageResolver::new()).unwrap_err();
    assert!(matches!(err, ModelError::UnresolvedPackage { .. }), "{err}");
    let m = Model::build_with_options(&sys, &PackageResolver::new(), &DESCRIBE).unwrap();
    match &m.collision_geometries()[0].shape {
        GeometryShape::Mesh { path, .. } => {
            assert_eq!(path, &PathBuf::from("package://my_pkg/meshes/a.stl"))
        }
        s => panic!("unexpected {s:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn xacro_is_refused_with_a_clear_error() {
    let err = Model::build(
        &system(vec![body(
            "r",
            UrdfSource::File(PathBuf::from("robot.urdf.xacro")),
        )]),
        &PackageResolver::new(),
    )
    .unwrap_err();
    assert!(matches!(err, ModelError::Xacro { .. }));
    assert!(err.to_string().contains("run xacro first"), "{err}");
    let text = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="m"><link name="a"/></xacro:macro><link name="base"/></robot>"#;
    let err = Model::build(
        &system(vec![body("r", UrdfSource::Text(text.to_owned()))]),
        &PackageResolver::new(),
    )
    .unwrap_err();
    assert!(matches!(err, ModelError::Xacro { .. }), "{err}");
    // The namespace declaration alone (expanded URDF) is fine.
    let plain = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="base"/></robot>"#;
    Model::build(
        &system(vec![body("r", UrdfSource::Text(plain.to_owned()))]),
        &PackageResolver::new(),
    )
    .unwrap();
}

#[test]
fn malformed_inputs_are_errors() {
    let build = |urdf: &str| {
        Model::build(
            &system(vec![body("r", UrdfSource::Text(urdf.to_owned()))]),
            &PackageResolver::new(),
        )
    };
    let two_roots = r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#;
    assert!(
        matches!(build(two_roots).unwrap_err(), ModelError::RootLinks { roots, .. } if roots.len() == 2)
    );
    let unknown = r#"<robot name="r"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint></robot>"#;
    assert!(
        matches!(build(unknown).unwrap_err(), ModelError::UnknownLink { link, .. } if link == "zz")
    );
    let spherical = r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="spherical"><parent link="a"/><child link="b"/></joint></robot>"#;
    assert!(matches!(
        build(spherical).unwrap_err(),
        ModelError::UnsupportedJoint { .. }
    ));
    let limits = r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>"#;
    assert!(matches!(
        build(limits).unwrap_err(),
        ModelError::InvalidLimits { .. }
    ));
    let mimic = r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="nope"/></joint></robot>"#;
    assert!(matches!(
        build(mimic).unwrap_err(),
        ModelError::UnknownMimickedJoint { .. }
    ));
    assert!(matches!(
        build("<robot name=").unwrap_err(),
        ModelError::Urdf { .. }
    ));
    let ok = r#"<robot name="r"><link name="a"/></robot>"#;
    let dup = Model::build(
        &system(vec![
            body("r", UrdfSource::Text(ok.to_owned())),
            body("r", UrdfSource::Text(ok.to_owned())),
        ]),
        &PackageResolver::new(),
    )
    .unwrap_err();
    assert!(matches!(dup, ModelError::DuplicateName { .. }));
    let mut b = body("r", UrdfSource::Text(ok.to_owned()));
    b.extra_frames.push(ExtraFrame {
        name: "g".to_owned(),
        link: "nope".to_owned(),
        placement: Pose::IDENTITY,
    });
    let err = Model::build(&system(vec![b]), &PackageResolver::new()).unwrap_err();
    assert!(
        matches!(err, ModelError::UnknownLink { .. })
            && err.to_string().contains("extra frame `g`")
    );
    let mut b = body("r", UrdfSource::Text(ok.to_owned()));
    b.base_pose = Pose {
        xyz: [0.0; 3],
        quat_xyzw: [0.0; 4],
    };
    assert!(matches!(
        Model::build(&system(vec![b]), &PackageResolver::new()).unwrap_err(),
        ModelError::InvalidPlacement { .. }
    ));
    let missing = Model::build(
        &system(vec![body(
            "r",
            UrdfSource::File(PathBuf::from("/nonexistent/r.urdf")),
        )]),
        &PackageResolver::new(),
    )
    .unwrap_err();
    assert!(
        matches!(&missing, ModelError::Read(e) if e.is_not_found()),
        "{missing}"
    );
}

#[test]
fn fixed_body_frames_are_placed_at_the_base_pose() {
    let urdf = r#"<robot name="t"><link name="base_link"/><link name="top"/>
      <joint name="j" type="fixed"><parent link="base_link"/><child link="top"/><origin xyz="0 0 0.7" rpy="0 0 0"/></joint></robot>"#;
    let mut b = body("table", UrdfSource::Text(urdf.to_owned()));
    b.base_pose = Pose {
        xyz: [1.0, 0.0, 0.0],
        quat_xyzw: [0.0, 0.0, 0.0, 1.0],
    };
    let m = Model::build(&system(vec![b]), &PackageResolver::new()).unwrap();
    assert_eq!((m.nq(), m.nv()), (0, 0));
    let top = m.frame(m.frame_id("table/top").unwrap());
    assert!(top.parent_joint.is_none());
    assert!((top.placement.translation - Vector3::new(1.0, 0.0, 0.7)).norm() < 1e-15);
    let data = agimus_runtime::model::Data::new(&m);
    assert!(
        data.frame_placements[m.frame_id("table/top").unwrap().index()]
            .approx_eq(&top.placement, 0.0)
    );
}

#[test]
fn example_models_build_with_their_srdfs() {
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let entries = std::fs::read_dir(&examples)
        .unwrap_or_else(|e| panic!("the examples folder {}: {e}", examples.display()));
    let mut built = 0;
    for entry in entries.flatten() {
        let models = entry.path().join("models");
        let Ok(files) = std::fs::read_dir(&models) else {
            continue;
        };
        for f in files.flatten() {
            let path = f.path();
            if path.extension().is_none_or(|e| e != "urdf") {
                continue;
            }
            let mut b = body("b", UrdfSource::File(path.clone()));
            b.root_joint = RootJoint::Freeflyer;
            let srdf = path.with_extension("srdf");
            if srdf.exists() {
                b.srdf = Some(read(&srdf));
            }
            let m = Model::build(&system(vec![b]), &PackageResolver::new())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(m.nq() >= 7);
            // Every joint's child link, the free-flyer root's included, moves with it.
            for (k, j) in m.joints().iter().enumerate() {
                let parent = m.frame(j.child_link).parent_joint;
                assert_eq!(
                    parent.map(|p| p.index()),
                    Some(k),
                    "{}: child link of `{}`",
                    path.display(),
                    j.name
                );
            }
            built += 1;
        }
    }
    assert!(built > 0);
}
