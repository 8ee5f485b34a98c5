//! Loading artifacts: version check, embedded-model hash check, name resolution into the
//! runtime graph with constant-time lookups.

use agimus_runtime::artifact::{
    artifact_from_json, model_hashes, Artifact, ArtifactError, ConstraintDef, ConstraintKind,
    ControllerDef, EndCondition, ProblemDef, Reference, RuleStatistics, StateDef, StepKind,
    TaskDef, TaskKind, TransitionDef, TransitionKind, FORMAT_VERSION,
};
use agimus_runtime::graph::{ConstraintGraph, GraphError};
use agimus_runtime::model::{BodyDescription, RootJoint, SystemDescription, UrdfSource};

fn tiny() -> Artifact {
    let system = SystemDescription {
        bodies: vec![BodyDescription {
            name: "box".into(),
            urdf: UrdfSource::Text("<robot name=\"box\"><link name=\"base_link\"/></robot>".into()),
            srdf: Some("<robot name=\"box\"/>".into()),
            root_joint: RootJoint::Freeflyer,
            base_pose: Default::default(),
            extra_frames: vec![],
            translation_bounds: None,
            collision: Default::default(),
        }],
    };
    let model_hashes = model_hashes(&system);
    Artifact {
        format_version: FORMAT_VERSION,
        name: "tiny".into(),
        system,
        model_hashes,
        meshes: vec![],
        convex_parts: Default::default(),
        locked_joints: vec![],
        joint_bounds: vec![],
        planner: Default::default(),
        grippers: vec![],
        handles: vec![],
        objects: vec![],
        contacts: vec![],
        constraints: vec![ConstraintDef {
            name: "box/root_joint".into(),
            kind: ConstraintKind::LockedJoint {
                joint: "box/root_joint".into(),
            },
        }],
        states: vec![StateDef {
            name: "free".into(),
            grasps: vec![],
            constraints: vec![],
            is_waypoint: false,
            waypoint: None,
        }],
        transitions: vec![TransitionDef {
            name: "Loop | f".into(),
            kind: TransitionKind::Loop,
            from: "free".into(),
            to: "free".into(),
            weight: 0,
            containing_state: "free".into(),
            short: false,
            waypoints: vec![],
            path_constraints: vec!["box/root_joint".into()],
            level_set: None,
            gripper: None,
            handle: None,
            controller: Some("Loop | f".into()),
        }],
        controllers: vec![ControllerDef {
            name: "Loop | f".into(),
            transition: "Loop | f".into(),
            step: StepKind::Transit,
            levels: vec![vec![TaskDef {
                name: "posture".into(),
                task: TaskKind::Posture { robots: vec![] },
                gain: 1.0,
                end: EndCondition::PathEnd {
                    error_threshold: 1e-3,
                    timeout_s: 10.0,
                },
                reference: Reference::PlannedPath,
            }]],
        }],
        problem: ProblemDef::default(),
        rule_statistics: RuleStatistics::default(),
        pruning: None,
    }
}

#[test]
fn round_trip_and_lookup() {
    let a = tiny();
    let text = serde_json::to_string_pretty(&a).unwrap();
    let back = artifact_from_json(&text).unwrap();
    assert_eq!(back, a);
    let g = ConstraintGraph::from_artifact(&back).unwrap();
    let t = g.transition_by_name("Loop | f").unwrap();
    let free = g.state_by_name("free").unwrap();
    assert_eq!(g.transition(t).from, free);
    assert_eq!(g.state(free).outgoing, vec![t]);
    let c = g.controller_of_transition("Loop | f").unwrap();
    assert_eq!(c.levels[0][0].name, "posture");
    assert_eq!(
        g.constraint_name(g.transition(t).path_constraints[0]),
        "box/root_joint"
    );
    assert!(g.transition_by_name("nope").is_none());
}

#[test]
fn wrong_version_is_refused() {
    let mut a = tiny();
    a.format_version = FORMAT_VERSION + 1;
    let text = serde_json::to_string(&a).unwrap();
    assert!(matches!(
        artifact_from_json(&text),
        Err(ArtifactError::UnsupportedVersion { found, expected })
            if found == FORMAT_VERSION + 1 && expected == FORMAT_VERSION
    ));
}

#[test]
fn tampered_model_is_refused() {
    let mut a = tiny();
    a.system.bodies[0].urdf = UrdfSource::Text("<robot name=\"other\"/>".into());
    let text = serde_json::to_string(&a).unwrap();
    assert!(matches!(
        artifact_from_json(&text),
        Err(ArtifactError::HashMismatch { ref body, ref file, .. }) if body == "box" && file == "urdf"
    ));
}

#[test]
fn dangling_reference_is_reported() {
    let mut a = tiny();
    a.transitions[0].to = "nowhere".into();
    let err = ConstraintGraph::from_artifact(&a).unwrap_err();
    assert_eq!(
        err,
        GraphError::UnknownReference {
            referrer: "transition `Loop | f`".into(),
            what: "state",
            name: "nowhere".into()
        }
    );
}

#[test]
fn sha256_of_known_text() {
    // sha256("abc"), FIPS 180-2 test vector.
    assert_eq!(
        agimus_runtime::artifact::sha256_hex("abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}
