//! A small hand-written mechanism for the execution tests: a free-flying gripper with one
//! finger joint, a 4 cm box (free-flyer) and a fixed table whose top is the plane z = 0 over
//! x in [0, 1], y in [-0.5, 0.5].
//!
//! q = (robot free-flyer 7, finger 1, box free-flyer 7), v = (6, 1, 6).

#![allow(dead_code)]

use agimus_runtime::exec::{
    BodyRoot, ConfigLayout, FrameRef, KinematicsPort, ScalarJoint, Scene, SceneGripper,
    SceneHandle, SceneObject, SceneSupport,
};
use agimus_runtime::geometry::ConvexPolygon;
use agimus_runtime::math::{JointSpace, Se3};
use nalgebra::Vector3;

/// Half height of the box (m).
pub const HALF: f64 = 0.02;

/// The mechanism's kinematics.
#[derive(Clone)]
pub struct Gantry {
    layout: ConfigLayout,
}

impl Gantry {
    pub fn new() -> Gantry {
        Gantry {
            layout: ConfigLayout::new(&[
                JointSpace::FreeFlyer,
                JointSpace::Scalar,
                JointSpace::FreeFlyer,
            ]),
        }
    }
}

fn ff(q: &[f64], i: usize) -> Se3 {
    Se3::from_quaternion_xyzw(
        [q[i + 3], q[i + 4], q[i + 5], q[i + 6]],
        Vector3::new(q[i], q[i + 1], q[i + 2]),
    )
}

impl KinematicsPort for Gantry {
    fn layout(&self) -> &ConfigLayout {
        &self.layout
    }
    fn frame_index(&self, name: &str) -> Option<usize> {
        ["robot/tool", "box/base_link", "table/base_link"]
            .iter()
            .position(|n| *n == name)
    }
    fn frame_placement(&mut self, q: &[f64], frame: usize) -> Se3 {
        match frame {
            0 => ff(q, 0),
            1 => ff(q, 8),
            _ => Se3::identity(),
        }
    }
    fn body_root(&self, body: &str) -> Option<BodyRoot> {
        match body {
            "robot" => Some(BodyRoot {
                free_flyer_q: Some(0),
                base_pose: Se3::identity(),
            }),
            "box" => Some(BodyRoot {
                free_flyer_q: Some(8),
                base_pose: Se3::identity(),
            }),
            "table" => Some(BodyRoot {
                free_flyer_q: None,
                base_pose: Se3::identity(),
            }),
            _ => None,
        }
    }
    fn scalar_joint(&self, name: &str) -> Option<ScalarJoint> {
        (name == "robot/finger").then_some(ScalarJoint {
            idx_q: 7,
            idx_v: 6,
            lower: 0.0,
            upper: 0.04,
        })
    }
}

/// The handle frame in the box: x axis = -z of the box (grasped from above).
pub fn x_oh() -> Se3 {
    Se3::from_rpy(0.0, std::f64::consts::FRAC_PI_2, 0.0, Vector3::zeros())
}

/// A square face at height `z`, outward normal +z (`up`) or -z (vertices counter-clockwise
/// seen from outside).
fn square(z: f64, half: f64, up: bool) -> ConvexPolygon {
    let mut points = [
        [-half, -half, z],
        [half, -half, z],
        [half, half, z],
        [-half, half, z],
    ];
    if !up {
        points.reverse();
    }
    ConvexPolygon::new(&points).unwrap()
}

/// The scene of the mechanism.
pub fn scene() -> Scene {
    let table = ConvexPolygon::new(&[
        [0.0, -0.5, 0.0],
        [1.0, -0.5, 0.0],
        [1.0, 0.5, 0.0],
        [0.0, 0.5, 0.0],
    ])
    .unwrap();
    Scene {
        grippers: vec![SceneGripper {
            name: "robot/gripper".into(),
            frame: FrameRef {
                frame: 0,
                offset: Se3::identity(),
            },
            fingers: vec![ScalarJoint {
                idx_q: 7,
                idx_v: 6,
                lower: 0.0,
                upper: 0.04,
            }],
            object: None,
        }],
        handles: vec![SceneHandle {
            name: "box/handle".into(),
            object: 0,
            x_oh: x_oh(),
            mask: [true; 6],
        }],
        objects: vec![SceneObject {
            name: "box".into(),
            idx_q: 8,
            base: Se3::identity(),
            faces: vec![square(-HALF, HALF, false), square(HALF, HALF, true)],
            face_names: vec!["box/bottom".into(), "box/top".into()],
        }],
        supports: vec![SceneSupport {
            name: "table/top".into(),
            owner: "table".into(),
            frame: FrameRef {
                frame: 2,
                offset: Se3::identity(),
            },
            polygon: table,
        }],
        fixtures: vec![],
    }
}

/// A configuration: gripper frame at `x_wg`, finger `finger`, box at `x_wo`.
pub fn config(x_wg: &Se3, finger: f64, x_wo: &Se3) -> Vec<f64> {
    let mut q = vec![0.0; 15];
    let g = x_wg.to_pose();
    let o = x_wo.to_pose();
    q[..3].copy_from_slice(&g.xyz);
    q[3..7].copy_from_slice(&g.quat_xyzw);
    q[7] = finger;
    q[8..11].copy_from_slice(&o.xyz);
    q[11..15].copy_from_slice(&o.quat_xyzw);
    q
}

/// The box resting on the table at (x, y) with yaw.
pub fn box_on_table(x: f64, y: f64, yaw: f64) -> Se3 {
    Se3::from_rpy(0.0, 0.0, yaw, Vector3::new(x, y, HALF))
}

/// The gripper frame grasping the box at `x_wo`, backed off by `clearance` along the
/// handle's x axis (0 = grasp).
pub fn gripper_at_handle(x_wo: &Se3, clearance: f64) -> Se3 {
    x_wo * x_oh() * Se3::from_translation(Vector3::new(-clearance, 0.0, 0.0))
}

pub mod graph;
pub mod tracking;

use agimus_runtime::exec::{
    ClosedFormProjector, Estimator, EstimatorSettings, ExecObserver, FaultSet, GoalPoses,
    MarkerSensor, NoObserver, RunReport, SensorSettings, SimRobot, SimWorld, Supervisor,
    SupervisorSettings, WorldSettings,
};
use tracking::{TrackingController, TrackingSettings};

/// Runs the gantry pick-and-place from `start` to `goal` with `faults`, seeded.
pub fn run_gantry(
    start: &Se3,
    goal: &Se3,
    faults: &[&str],
    seed: u64,
    settings: SupervisorSettings,
    observer: &mut dyn ExecObserver,
) -> (RunReport, SimWorld) {
    let faults = FaultSet::parse(faults).unwrap();
    let x_wg0 = Se3::from_rpy(
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
        Vector3::new(0.3, 0.0, 0.3),
    );
    let q0 = config(&x_wg0, 0.0, start);
    let world = SimWorld::new(
        Box::new(Gantry::new()),
        scene(),
        &q0,
        WorldSettings::default(),
        faults.clone(),
        seed,
    )
    .unwrap();
    let sensor = MarkerSensor::new(SensorSettings::with_faults(&faults), seed);
    let mut robot = SimRobot { world, sensor };
    let mut estimator = Estimator::new(
        Box::new(Gantry::new()),
        scene(),
        graph::graph(),
        EstimatorSettings::default(),
    )
    .unwrap();
    let mut projector =
        ClosedFormProjector::new(Box::new(Gantry::new()), scene(), graph::graph()).unwrap();
    let mut planner = graph::LinePlanner::new(*goal);
    let mut controller = TrackingController::new(
        graph::controllers(),
        Box::new(Gantry::new()),
        scene(),
        graph::graph(),
        TrackingSettings::default(),
    );
    let report = Supervisor {
        robot: &mut robot,
        estimator: &mut estimator,
        projector: &mut projector,
        planner: &mut planner,
        controller: &mut controller,
        observer,
        settings,
        goal: GoalPoses {
            objects: vec![(0, *goal)],
        },
        stop: agimus_runtime::stop::StopFlag::default(),
    }
    .run();
    (report, robot.world)
}

/// Runs without observer.
pub fn run_gantry_quiet(
    start: &Se3,
    goal: &Se3,
    faults: &[&str],
    seed: u64,
) -> (RunReport, SimWorld) {
    run_gantry(
        start,
        goal,
        faults,
        seed,
        SupervisorSettings::default(),
        &mut NoObserver,
    )
}
