//! Controllers instantiated from the artifact's controller definitions: the SoT_6 stack of
//! the paper written as a `ControllerDef`, its sizes, its end on the contact event, a lift
//! along a contact normal, and errors on unknown names.

#[path = "control_fixture.rs"]
mod fixture;

use agimus_runtime::artifact::{
    Artifact, ContactDef, ControllerDef, EndCondition, ProblemDef, Reference, RuleStatistics,
    StepKind, TaskDef, TaskKind, FORMAT_VERSION,
};
use agimus_runtime::control::{
    ControlError, Controller, ControllerSettings, ControllerStatus, References,
};
use agimus_runtime::model::{forward_kinematics, frame_placement, Data, SystemDescription};
use nalgebra::DVector;

/// The control period of the closed-loop runs (s).
const DT: f64 = 1e-3;

fn artifact(controllers: Vec<ControllerDef>) -> Artifact {
    Artifact {
        format_version: FORMAT_VERSION,
        name: "control-test".into(),
        system: SystemDescription { bodies: vec![] },
        model_hashes: vec![],
        meshes: vec![],
        convex_parts: Default::default(),
        locked_joints: vec![],
        joint_bounds: vec![],
        planner: Default::default(),
        grippers: vec![],
        handles: vec![],
        objects: vec![],
        contacts: vec![ContactDef {
            name: "talos/sole".into(),
            owner: "talos".into(),
            link: "talos/left_sole_link".into(),
            points: vec![[0.1, 0.05, 0.0], [-0.1, 0.05, 0.0], [-0.1, -0.05, 0.0]],
            normal: [0.0, 0.0, 1.0],
        }],
        constraints: vec![],
        states: vec![],
        transitions: vec![],
        controllers,
        problem: ProblemDef::default(),
        rule_statistics: RuleStatistics::default(),
        pruning: None,
    }
}

fn task(name: &str, task: TaskKind, gain: f64, end: EndCondition, reference: Reference) -> TaskDef {
    TaskDef {
        name: name.into(),
        task,
        gain,
        end,
        reference,
    }
}

fn sot6() -> ControllerDef {
    let path_end = EndCondition::PathEnd {
        error_threshold: 1e-2,
        timeout_s: 1.0,
    };
    ControllerDef {
        name: "talos/right_gripper > box/h4 | 0-0_12".into(),
        transition: "talos/right_gripper > box/h4 | 0-0_12".into(),
        step: StepKind::Approach,
        levels: vec![
            vec![
                task(
                    "balance/com",
                    TaskKind::CenterOfMass {
                        robot: "talos".into(),
                        feet: vec!["talos/left_sole_link".into(), "right_sole_link".into()],
                    },
                    10.0,
                    EndCondition::Persistent,
                    Reference::SegmentStart,
                ),
                task(
                    "balance/left foot",
                    TaskKind::FootPose {
                        robot: "talos".into(),
                        foot: "talos/left_sole_link".into(),
                    },
                    10.0,
                    EndCondition::Persistent,
                    Reference::SegmentStart,
                ),
                task(
                    "balance/right foot",
                    TaskKind::FootPose {
                        robot: "talos".into(),
                        foot: "talos/right_sole_link".into(),
                    },
                    10.0,
                    EndCondition::Persistent,
                    Reference::SegmentStart,
                ),
            ],
            vec![task(
                "talos/right_gripper holds",
                TaskKind::RelativePose {
                    frame: "talos/right_gripper".into(),
                    relative_to: "talos/left_gripper".into(),
                    mask: [true; 6],
                    gripper: "talos/right_gripper".into(),
                    handle: "box/h4".into(),
                },
                5.0,
                path_end.clone(),
                Reference::PlannedPath,
            )],
            vec![task(
                "talos/left_gripper closes",
                TaskKind::GripperClose {
                    gripper: "talos/left_gripper".into(),
                    handle: "box/h1".into(),
                    joints: vec!["talos/gripper_left_joint".into()],
                },
                10.0,
                EndCondition::Contact {
                    force_threshold_n: 5.0,
                    timeout_s: 2.0,
                },
                Reference::Force {
                    force_n: 5.0,
                    speed: 0.3,
                },
            )],
            vec![task(
                "posture",
                TaskKind::Posture {
                    robots: vec!["talos".into()],
                },
                2.0,
                path_end,
                Reference::PlannedPath,
            )],
        ],
    }
}

#[test]
fn sot6_from_its_definition_runs_until_the_contact_event() {
    let model = fixture::talos();
    let def = sot6();
    let art = artifact(vec![def.clone()]);
    let mut c =
        Controller::from_definition(&def, &art, &model, ControllerSettings::default()).unwrap();
    assert_eq!(c.name(), def.name);
    assert_eq!(c.grippers(), ["talos/left_gripper".to_string()]);
    let dims: Vec<usize> = c
        .levels()
        .iter()
        .map(|l| l.iter().map(|t| t.task.dim()).sum())
        .collect();
    // CoM (x, y) + two feet; hand; finger; every non-root joint of Talos.
    assert_eq!(dims, vec![14, 6, 1, 32]);
    let q0 = fixture::talos_half_sitting(&model);
    let nv = model.nv();
    let zeros = vec![0.0; nv];
    let mut data = Data::new(&model);
    let mut q = q0.clone();
    let mut qdot = DVector::zeros(nv);
    c.start(&model, &mut data, &q, 0.0, &zeros).unwrap();
    let finger = model
        .joint(model.joint_id("talos/gripper_left_joint").unwrap())
        .idx_q;
    for k in 0..300 {
        let force = if k < 250 { 0.0 } else { 6.0 };
        let refs = References {
            configuration: &q0,
            velocity: &zeros,
            path_finished: k > 100,
            contact_forces_n: &[force],
        };
        let report = c
            .step(&model, &mut data, &q, k as f64 * DT, &refs, DT, &mut qdot)
            .unwrap();
        if k < 250 {
            assert_eq!(report.status, ControllerStatus::Running, "tick {k}");
        } else {
            assert_eq!(report.status, ControllerStatus::Done, "tick {k}");
            break;
        }
        q = fixture::integrated(&model, &q, (&qdot * DT).as_slice());
    }
    // The finger waited for the path to end (tick 100), then closed toward its lower limit
    // at about 0.3 rad/s until the contact at tick 250.
    let closed = q0[finger] - q[finger];
    assert!(
        closed > 0.035 && closed < 0.055,
        "finger closed by {closed} rad"
    );
    // The feet did not move.
    let norms: Vec<f64> = c.error_norms().collect();
    assert!(norms[1] < 1e-6 && norms[2] < 1e-6, "{norms:?}");
}

#[test]
fn lift_along_the_contact_normal_from_its_definition() {
    let model = fixture::talos();
    let def = ControllerDef {
        name: "lift".into(),
        transition: "lift".into(),
        step: StepKind::Lift,
        levels: vec![vec![task(
            "lift",
            TaskKind::ContactNormal {
                object: "box".into(),
                gripper: "talos/right_gripper".into(),
                environment_contacts: vec!["talos/sole".into()],
                distance_m: 0.05,
                away: true,
            },
            8.0,
            EndCondition::Persistent,
            Reference::SegmentStart,
        )]],
    };
    let art = artifact(vec![def.clone()]);
    let mut c =
        Controller::from_definition(&def, &art, &model, ControllerSettings::default()).unwrap();
    let q0 = fixture::talos_half_sitting(&model);
    let nv = model.nv();
    let zeros = vec![0.0; nv];
    let mut data = Data::new(&model);
    let rh = model.frame_id("talos/right_gripper").unwrap();
    forward_kinematics(&model, &mut data, &q0);
    let z0 = frame_placement(&model, &mut data, rh).translation.z;
    let mut q = q0.clone();
    let mut qdot = DVector::zeros(nv);
    for k in 0..1500 {
        let refs = References {
            configuration: &q0,
            velocity: &zeros,
            path_finished: false,
            contact_forces_n: &[],
        };
        let _ = c
            .step(&model, &mut data, &q, k as f64 * DT, &refs, DT, &mut qdot)
            .unwrap();
        q = fixture::integrated(&model, &q, (&qdot * DT).as_slice());
    }
    forward_kinematics(&model, &mut data, &q);
    let z = frame_placement(&model, &mut data, rh).translation.z;
    // The sole's normal at the neutral configuration is the world's z.
    assert!((z - z0 - 0.05).abs() < 1e-4, "lifted by {}", z - z0);
}

#[test]
fn unknown_names_are_errors() {
    let model = fixture::talos();
    let mut def = sot6();
    def.levels[1][0].task = TaskKind::RelativePose {
        frame: "talos/third_hand".into(),
        relative_to: "talos/left_gripper".into(),
        mask: [true; 6],
        gripper: "talos/third_hand".into(),
        handle: "box/h4".into(),
    };
    let art = artifact(vec![]);
    let err =
        Controller::from_definition(&def, &art, &model, ControllerSettings::default()).unwrap_err();
    assert_eq!(
        err,
        ControlError::UnknownFrame {
            name: "talos/third_hand".into()
        }
    );
    let mut def = sot6();
    def.levels[3][0].task = TaskKind::Posture {
        robots: vec!["hrp2".into()],
    };
    assert!(matches!(
        Controller::from_definition(&def, &art, &model, ControllerSettings::default()),
        Err(ControlError::UnknownBody { .. })
    ));
    let mut def = sot6();
    def.levels[0][0].gain = -1.0;
    assert!(matches!(
        Controller::from_definition(&def, &art, &model, ControllerSettings::default()),
        Err(ControlError::InvalidGain { .. })
    ));
}
