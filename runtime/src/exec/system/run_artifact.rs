//! [`run_artifact`]: one supervised run of a compiled artifact's problem in the simulated
//! world — what `agimus run ARTIFACT -o DIR --seed N --inject ...` executes.
//!
//! Wiring: the true world runs on the model (plus the calibration fault); the estimator,
//! projector, planner and controller believe the model (and the corrections the supervisor
//! applies). Projection of the estimate is closed-form ([`ClosedFormProjector`]: full grasps
//! and placements); planning is `crate::planner` over the artifact; every segment is executed
//! by its transition's compiled stack of tasks ([`StackExecutor`]). The world is physical by
//! default ([`PhysicsScene`] over the planner's collision geometry, the objects' materials
//! from the artifact), kinematic on request ([`WorldKind`]). The start can be perturbed: every object resting on a
//! support is moved by a seeded random offset in the support plane (up to
//! `start_offset_m`) and yaw (up to `start_yaw_rad`), then settled.
//!
//! Conventions: SI units; `seed` seeds every random process of the run (sensors, faults,
//! start perturbation, planner seed).

use std::sync::Arc;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::super::output::{short_state_label, BodyRole, RecorderOptions};
use super::super::{
    rest_on_support, set_free_flyer_pose, ClosedFormProjector, Estimator, EstimatorSettings,
    ExecError, ExecObserver, ExecutorSettings, FaultSet, GoalPoses, MarkerSensor, RobotPort,
    RunReport, Scene, SensorSettings, SimRobot, SimWorld, StackExecutor, Supervisor,
    SupervisorSettings, WorldSettings,
};
use super::super::{BodyMaterial, PhysicsScene, PhysicsSettings};
use super::{ModelKinematics, SystemPlanner};
use crate::artifact::Artifact;
use crate::geometry::GeometryModel;
use crate::graph::layout::artifact_layout;
use crate::graph::ConstraintGraph;
use crate::math::{JointSpace, Se3};
use crate::model::{JointKind, Model};
use crate::planner::{initial_configuration, settle_start, PlannerSettings, SystemContext};
use crate::stop::StopFlag;

/// Which simulated world a run executes in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WorldKind {
    /// Rigid-body dynamics of the objects (rapier): grasps are joints that can break,
    /// released objects fall and settle, robot links push objects.
    #[default]
    Physical,
    /// Objects attached rigidly to the hand and snapped onto the support below on release
    /// (faster; no pushing, tipping or falling off).
    Kinematic,
}

/// Options of a run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Seed of every random process.
    pub seed: u64,
    /// Injected faults.
    pub faults: FaultSet,
    /// Planner settings.
    pub planner: PlannerSettings,
    /// Supervisor tolerances and budget.
    pub supervisor: SupervisorSettings,
    /// Simulation settings.
    pub world: WorldSettings,
    /// Physical or kinematic world.
    pub world_kind: WorldKind,
    /// Parameters of the dynamics (physical world).
    pub physics: PhysicsSettings,
    /// Sensor noise (defaults overridden by the `noise:`/`bias:` faults when `None`).
    pub sensors: Option<SensorSettings>,
    /// Executor settings (controllers, gripper closure, control period).
    pub executor: ExecutorSettings,
    /// Largest start offset of resting objects in their support plane (m).
    pub start_offset_m: f64,
    /// Largest start yaw of resting objects about the support normal (rad).
    pub start_yaw_rad: f64,
    /// A stop request (SIGINT / SIGTERM): the planner and the supervisor honour it, the
    /// report says where the run stopped.
    pub stop: StopFlag,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            seed: 0,
            faults: FaultSet::default(),
            planner: PlannerSettings::default(),
            supervisor: SupervisorSettings::default(),
            world: WorldSettings::default(),
            world_kind: WorldKind::default(),
            physics: PhysicsSettings::default(),
            sensors: None,
            executor: ExecutorSettings::default(),
            start_offset_m: 0.0,
            stop: StopFlag::default(),
            start_yaw_rad: 0.0,
        }
    }
}

/// Runs the artifact's problem on `model` (built from `artifact.system`) in the simulated
/// world ([`simulated_robot`]).
pub fn run_artifact(
    artifact: &Artifact,
    model: Arc<Model>,
    options: &RunOptions,
    observer: &mut dyn ExecObserver,
) -> Result<RunReport, ExecError> {
    let mut robot = simulated_robot(artifact, &model, options)?;
    run_on_robot(artifact, model, &mut robot, options, observer)
}

/// The simulated robot of a run of `artifact`: the world at the start configuration
/// (perturbed as `options` asks), physical unless asked otherwise, and its sensors.
pub fn simulated_robot(
    artifact: &Artifact,
    model: &Arc<Model>,
    options: &RunOptions,
) -> Result<SimRobot, ExecError> {
    let graph =
        ConstraintGraph::from_artifact(artifact).map_err(|source| ExecError::Graph { source })?;
    let mut q0 = start_configuration(model, artifact, &graph, &options.planner)?;
    let mut kin = ModelKinematics::new(model.clone());
    let scene = Scene::from_artifact(artifact, &mut kin, &q0)?;
    perturb_start(&scene, &mut kin, &mut q0, options);
    let world = sim_world(artifact, model, &kin, &scene, &q0, options)?;
    let sensors = options
        .sensors
        .unwrap_or_else(|| SensorSettings::with_faults(&options.faults));
    let sensor = MarkerSensor::new(sensors, options.seed);
    Ok(SimRobot { world, sensor })
}

/// Runs the artifact's problem on `robot` (whose scene was built from the same artifact and
/// model): the estimator, projector, planner and controllers believe `model`; the
/// supervisor executes every segment with its compiled controller.
pub fn run_on_robot(
    artifact: &Artifact,
    model: Arc<Model>,
    robot: &mut dyn RobotPort,
    options: &RunOptions,
    observer: &mut dyn ExecObserver,
) -> Result<RunReport, ExecError> {
    let graph =
        ConstraintGraph::from_artifact(artifact).map_err(|source| ExecError::Graph { source })?;
    let kin = ModelKinematics::new(model.clone());
    let scene = robot.scene().clone();
    let mut estimator = Estimator::new(
        Box::new(kin.clone()),
        scene.clone(),
        graph.clone(),
        EstimatorSettings::default(),
    )?;
    let mut projector =
        ClosedFormProjector::new(Box::new(kin.clone()), scene.clone(), graph.clone())?;
    let planner_settings = PlannerSettings {
        stop: options.stop.clone(),
        ..options.planner.clone()
    };
    let mut planner = SystemPlanner::new(
        model.clone(),
        artifact.clone(),
        graph,
        planner_settings,
        options.seed,
    );
    let executor = ExecutorSettings {
        dt_s: options.world.dt_s,
        ..options.executor
    };
    let goal = GoalPoses::from_artifact(artifact, &estimator)?;
    let goal_names: Vec<(String, Se3)> = goal
        .objects
        .iter()
        .map(|&(oi, x)| (scene.objects[oi].name.clone(), x))
        .collect();
    observer.on_goal(&goal_names);
    let mut controller = StackExecutor::new(artifact, model.clone(), scene, executor)?;
    let report = Supervisor {
        robot,
        estimator: &mut estimator,
        projector: &mut projector,
        planner: &mut planner,
        controller: &mut controller,
        observer,
        settings: options.supervisor,
        goal,
        stop: options.stop.clone(),
    }
    .run();
    Ok(report)
}

/// The configuration a run of `artifact` starts at: the problem's initial configuration,
/// projected onto its initial state when the artifact names one the configuration does not
/// satisfy (the objects held put in their grippers: [`settle_start`]).
pub fn start_configuration(
    model: &Model,
    artifact: &Artifact,
    graph: &ConstraintGraph,
    settings: &PlannerSettings,
) -> Result<Vec<f64>, ExecError> {
    let problem = |source| ExecError::Problem {
        source: Box::new(source),
    };
    let q0 = initial_configuration(model, artifact).map_err(problem)?;
    if artifact.problem.initial_state.is_none() {
        return Ok(q0);
    }
    let mut ctx = SystemContext::new(model, artifact, graph, &q0, settings).map_err(problem)?;
    Ok(
        match settle_start(&mut ctx, graph, artifact, &q0).map_err(problem)? {
            (_, Some(settled)) => settled.q,
            (_, None) => q0,
        },
    )
}

/// The simulated world of a run of `artifact` at `q0`: physical unless `options` asks for
/// the kinematic one. The grippers of the problem's initial state start closed on their
/// handles (`q0` on that state: [`settle_start`]).
pub fn sim_world(
    artifact: &Artifact,
    model: &Arc<Model>,
    kin: &ModelKinematics,
    scene: &Scene,
    q0: &[f64],
    options: &RunOptions,
) -> Result<SimWorld, ExecError> {
    let world = SimWorld::new_holding(
        Box::new(kin.clone()),
        scene.clone(),
        q0,
        options.world,
        options.faults.clone(),
        options.seed,
        &initial_grasps(artifact, scene),
    )?;
    if options.world_kind == WorldKind::Kinematic {
        return Ok(world);
    }
    let geometry = GeometryModel::build_with_parts(model, &artifact.convex_parts)
        .map_err(|source| ExecError::Geometry { source })?;
    let materials = object_materials(artifact, scene);
    let mut physics = PhysicsScene::build(
        model.clone(),
        &geometry,
        scene,
        world.q().as_slice(),
        &materials,
        options.physics,
    )?;
    let (grippers, handles) = clearances(artifact, scene);
    physics.set_clearances(&grippers, &handles);
    Ok(world.with_physics(physics))
}

/// The grasps of the problem's initial state, as (scene gripper, scene handle) indices:
/// none when the artifact names no initial state.
pub fn initial_grasps(artifact: &Artifact, scene: &Scene) -> Vec<(usize, usize)> {
    let Some(state) = artifact
        .problem
        .initial_state
        .as_ref()
        .and_then(|name| artifact.states.iter().find(|s| &s.name == name))
    else {
        return Vec::new();
    };
    artifact
        .grippers
        .iter()
        .zip(&state.grasps)
        .filter_map(|(g, h)| {
            Some((
                scene.gripper_index(&g.name)?,
                scene.handle_index(h.as_ref()?)?,
            ))
        })
        .collect()
}

/// The materials of the scene's objects: the task's, or the defaults.
fn object_materials(artifact: &Artifact, scene: &Scene) -> Vec<BodyMaterial> {
    scene
        .objects
        .iter()
        .map(|o| {
            artifact
                .objects
                .iter()
                .find(|d| d.name == o.name)
                .and_then(|d| d.physics.as_ref())
                .map_or_else(BodyMaterial::default, |p| {
                    let default = BodyMaterial::default();
                    BodyMaterial {
                        friction: p.friction.unwrap_or(default.friction),
                        restitution: p.restitution.unwrap_or(default.restitution),
                        grasp_break_force_n: p.grasp_break_force_n,
                    }
                })
        })
        .collect()
}

/// The pregrasp clearances of the scene's grippers and handles (m; 0 for a name the
/// artifact does not define).
fn clearances(artifact: &Artifact, scene: &Scene) -> (Vec<f64>, Vec<f64>) {
    let grippers = scene
        .grippers
        .iter()
        .map(|g| clearance_of(&artifact.grippers, &g.name, |d| (&d.name, d.clearance_m)))
        .collect();
    let handles = scene
        .handles
        .iter()
        .map(|h| clearance_of(&artifact.handles, &h.name, |d| (&d.name, d.clearance_m)))
        .collect();
    (grippers, handles)
}

/// The clearance of the definition named `name` among `defs`.
fn clearance_of<T>(defs: &[T], name: &str, of: impl Fn(&T) -> (&String, f64)) -> f64 {
    defs.iter()
        .map(of)
        .find(|(n, _)| n.as_str() == name)
        .map_or(0.0, |(_, c)| c)
}

/// Moves every resting object by a seeded offset in its support plane and a yaw.
fn perturb_start(scene: &Scene, kin: &mut ModelKinematics, q: &mut [f64], options: &RunOptions) {
    if options.start_offset_m <= 0.0 && options.start_yaw_rad <= 0.0 {
        return;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed ^ 0x57a7_7000);
    let mut supports = Vec::new();
    scene.world_supports(kin, q, &mut supports);
    for obj in &scene.objects {
        let x_wo = obj.pose(q);
        let Some(s) = rest_on_support(&x_wo, &obj.faces, &supports, &Default::default()) else {
            continue;
        };
        let n = supports[s.support].normal();
        let helper = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u = n.cross(&helper).normalize();
        let w = n.cross(&u);
        let r = options.start_offset_m * rng.random::<f64>().sqrt();
        let a = rng.random_range(0.0..std::f64::consts::TAU);
        let yaw = options.start_yaw_rad * rng.random_range(-1.0..1.0);
        let shift = (u * a.cos() + w * a.sin()) * r;
        let rot = crate::math::exp3(&(n * yaw));
        let moved = Se3::new(
            rot * x_wo.rotation,
            rot * (x_wo.translation - s.pose.translation) + s.pose.translation + shift,
        );
        set_free_flyer_pose(q, obj.idx_q, &obj.base, &moved);
    }
}

/// The recorder's options for a run of `artifact` on `model`: the coordinate names
/// (`<joint>` for scalar joints, `<joint>/x`..`/qw` for free-flyers, `<joint>/x`, `/y`,
/// `/cos`, `/sin` for planar ones), the joint plots (one per kinematic chain of a robot and
/// unit: a chain runs from a joint whose parent branches, or the root, down to the next
/// branching), the grippers, the graph's states and layered layout with short state labels,
/// the controllers' task names (trajectory.csv's columns), and the model (for the MCAP log's
/// transforms and scene, and the 3-D replay).
pub fn recorder_options(artifact: &Artifact, model: &Arc<Model>) -> RecorderOptions {
    let robots: Vec<&str> = artifact.grippers.iter().map(|g| g.robot.as_str()).collect();
    let names = model.coordinate_names();
    let (plot, groups) = joint_groups(model, &robots);
    let states = artifact
        .states
        .iter()
        .map(|s| (s.name.clone(), s.is_waypoint))
        .collect();
    let mut options = RecorderOptions::new(&artifact.name, names, plot, states);
    options.model = Some(model.clone());
    options.task_names = (artifact.controllers.iter())
        .flat_map(|c| c.levels.iter().flatten())
        .map(|t| t.name.clone())
        .collect();
    options.joint_groups = groups;
    options.gripper_names = artifact.grippers.iter().map(|g| g.name.clone()).collect();
    let index = std::cell::Cell::new(0);
    let layout = artifact_layout(artifact, |s| {
        let i = index.get();
        index.set(i + 1);
        short_state_label(i, s)
    });
    options.graph = Some((
        layout,
        artifact.states.iter().map(|s| s.name.clone()).collect(),
    ));
    let roles = model
        .bodies()
        .iter()
        .map(|b| {
            if robots.contains(&b.name.as_str()) {
                BodyRole::Robot
            } else if artifact.objects.iter().any(|o| o.name == b.name) {
                BodyRole::Object
            } else {
                BodyRole::Environment
            }
        })
        .collect();
    options.body_roles = Some(roles);
    options
}

/// The robots' scalar coordinates, and the joint plots: (title with unit, coordinates).
fn joint_groups(model: &Model, robots: &[&str]) -> (Vec<usize>, Vec<(String, Vec<usize>)>) {
    let joints = model.joints();
    let mut children = vec![0usize; joints.len()];
    for j in joints {
        if let Some(p) = j.parent {
            children[p.index()] += 1;
        }
    }
    let mut plot = Vec::new();
    let mut groups: Vec<(usize, &'static str, Vec<usize>)> = Vec::new();
    for (k, j) in joints.iter().enumerate() {
        let robot = robots.contains(&model.body(j.body).name.as_str());
        if !robot || j.mimic.is_some() || j.kind.space() != JointSpace::Scalar {
            continue;
        }
        plot.push(j.idx_q);
        let mut root = k;
        while let Some(p) = joints[root].parent {
            let parent = &joints[p.index()];
            if children[p.index()] != 1
                || parent.body != j.body
                || parent.kind.space() != JointSpace::Scalar
            {
                break;
            }
            root = p.index();
        }
        let unit = match j.kind {
            JointKind::Prismatic { .. } => "m",
            _ => "rad",
        };
        match groups.iter_mut().find(|g| g.0 == root && g.1 == unit) {
            Some(g) => g.2.push(j.idx_q),
            None => groups.push((root, unit, vec![j.idx_q])),
        }
    }
    let groups = groups
        .into_iter()
        .map(|(root, unit, coords)| {
            let title = if coords.len() == 1 {
                format!("{} ({unit})", joints[root].name)
            } else {
                format!("chain from {} ({unit})", joints[root].name)
            };
            (title, coords)
        })
        .collect();
    (plot, groups)
}
