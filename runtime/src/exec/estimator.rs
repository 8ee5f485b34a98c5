//! [`Estimator`]: the initial-state estimation of the paper (§III).
//!
//! From one [`Measurements`] snapshot: the robot configuration from the encoders, the
//! objects' poses from their markers, the fixtures' (table's) from every sighting of their
//! markers since the start (they do not move; [`Estimator::observe_fixtures`]); the current state of the graph
//! from which grasps hold (grip force present and the handle within tolerance of the
//! gripper frame the model predicts); then the configuration is projected onto that state's
//! constraints (the box lies on the table, a held box sits in the hand) and the correction
//! the projection applied is reported per body. The estimator also computes the
//! calibration correction of a gripper from its end-effector marker.
//!
//! Conventions: poses `X_WF`; corrections as translation norm (m) and rotation angle (rad);
//! a gripper correction `C` is such that `X_WG_true ≈ X_WG_model · C`.

use nalgebra::DVector;
use serde::Serialize;

use super::pose_filter::PoseFilter;
use super::{
    free_flyer_pose, grasp_error, rest_on_support, set_free_flyer_pose, ExecError, KinematicsPort,
    Measurements, ProjectionOutcome, ProjectorPort, RestingTolerances, Scene,
};
use crate::geometry::ConvexPolygon;
use crate::graph::{ConstraintGraph, HandleId};
use crate::math::{log3, Se3};

/// Tolerances of the state recognition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorSettings {
    /// Grip force above which a gripper is considered holding something (N).
    pub holding_force_n: f64,
    /// Largest gripper-handle position error of a held grasp (m).
    pub held_position_tolerance_m: f64,
    /// Largest gripper-handle rotation error of a held grasp (rad).
    pub held_rotation_tolerance_rad: f64,
    /// How far from a support an object not held may be measured and still count as
    /// resting on it.
    pub resting: RestingTolerances,
}

impl Default for EstimatorSettings {
    fn default() -> Self {
        EstimatorSettings {
            holding_force_n: 0.5,
            held_position_tolerance_m: 0.04,
            held_rotation_tolerance_rad: 0.35,
            resting: RestingTolerances {
                max_drop_m: 0.03,
                max_penetration_m: 0.03,
                max_tilt_rad: 0.35,
            },
        }
    }
}

/// What the projection changed on one body.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodyCorrection {
    /// Body (object or fixture) name.
    pub body: String,
    /// Norm of the translation change (m).
    pub translation_m: f64,
    /// Angle of the rotation change (rad).
    pub rotation_rad: f64,
}

/// The estimated state of the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Simulated time of the measurements (s).
    pub t_s: f64,
    /// The estimated configuration, on the state's constraints.
    pub q: DVector<f64>,
    /// The state recognised.
    pub state: String,
    /// Its grasp vector.
    pub grasps: Vec<Option<usize>>,
    /// The configuration before projection (measurements as read).
    pub q_measured: DVector<f64>,
    /// Corrections applied by the projection, objects then fixtures.
    pub corrections: Vec<BodyCorrection>,
    /// The projection's outcome.
    pub projection: ProjectionOutcome,
}

/// The estimator.
pub struct Estimator {
    kin: Box<dyn KinematicsPort>,
    scene: Scene,
    graph: ConstraintGraph,
    settings: EstimatorSettings,
    supports: Vec<ConvexPolygon>,
    /// Every marker pose of each fixture seen so far, filtered (fixtures are static).
    fixture_filters: Vec<PoseFilter>,
}

impl Estimator {
    /// An estimator believing the model `kin` and the gripper frames of `scene`, recognising
    /// the states of `graph` (whose grippers and handles are the scene's,
    /// [`Scene::check_graph`]).
    pub fn new(
        kin: Box<dyn KinematicsPort>,
        scene: Scene,
        graph: ConstraintGraph,
        settings: EstimatorSettings,
    ) -> Result<Estimator, ExecError> {
        scene.check_graph(&graph)?;
        Ok(Estimator {
            kin,
            scene,
            graph,
            settings,
            supports: Vec::new(),
            fixture_filters: Vec::new(),
        })
    }

    /// The scene as believed (gripper frames include the calibration corrections).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The believed kinematics.
    pub fn kinematics(&mut self) -> &mut dyn KinematicsPort {
        self.kin.as_mut()
    }

    /// The constraint graph.
    pub fn graph(&self) -> &ConstraintGraph {
        &self.graph
    }

    /// The believed pose of gripper `gi` at configuration `q`.
    pub fn gripper_pose(&mut self, q: &[f64], gi: usize) -> Se3 {
        self.scene.grippers[gi]
            .frame
            .placement(self.kin.as_mut(), q)
    }

    /// Adds one sighting of every fixture (`poses[i]`: fixture `i`'s marker, as a camera
    /// frame or a measurement gives it). Fixtures do not move, so every sighting since the
    /// start refines their estimate.
    pub fn observe_fixtures(&mut self, poses: &[Se3]) {
        self.fixture_filters
            .resize(poses.len(), PoseFilter::default());
        for (f, x) in self.fixture_filters.iter_mut().zip(poses) {
            f.add(x);
        }
    }

    /// The configuration the measurements give, before any projection: encoders for the
    /// robots, markers for objects, every sighting of the fixtures so far (the markers of
    /// `m` when there is none).
    pub fn measured_configuration(&self, m: &Measurements) -> DVector<f64> {
        let mut q = m.encoders.clone();
        for (o, x) in self.scene.objects.iter().zip(&m.objects) {
            set_free_flyer_pose(q.as_mut_slice(), o.idx_q, &o.base, x);
        }
        for (i, (f, x)) in self.scene.fixtures.iter().zip(&m.fixtures).enumerate() {
            let x = self
                .fixture_filters
                .get(i)
                .and_then(|filter| filter.x)
                .unwrap_or(*x);
            set_free_flyer_pose(q.as_mut_slice(), f.idx_q, &f.base, &x);
        }
        q
    }

    /// The grasp vector the measurements show.
    pub fn recognize_grasps(&mut self, m: &Measurements, q: &[f64]) -> Vec<Option<usize>> {
        let mut grasps = vec![None; self.scene.grippers.len()];
        for (gi, grasp) in grasps.iter_mut().enumerate() {
            if m.forces[gi] < self.settings.holding_force_n {
                continue;
            }
            let x_wg = self.gripper_pose(q, gi);
            let mut best: Option<(usize, f64)> = None;
            for (hi, h) in self.scene.handles.iter().enumerate() {
                let x_wh = self.scene.objects[h.object].pose(q) * h.x_oh;
                let (p, r) = grasp_error(&x_wg, &x_wh, &h.mask);
                if p <= self.settings.held_position_tolerance_m
                    && r <= self.settings.held_rotation_tolerance_rad
                    && best.is_none_or(|(_, e)| p < e)
                {
                    best = Some((hi, p));
                }
            }
            *grasp = best.map(|b| b.0);
        }
        grasps
    }

    /// Estimates the state of the world from `m`, projecting with `projector`.
    pub fn estimate(
        &mut self,
        m: &Measurements,
        projector: &mut dyn ProjectorPort,
    ) -> Result<Estimate, ExecError> {
        self.observe_fixtures(&m.fixtures);
        let q_measured = self.measured_configuration(m);
        let grasps = self.recognize_grasps(m, q_measured.as_slice());
        // Every object not held must rest on a support.
        let mut supports = std::mem::take(&mut self.supports);
        self.scene
            .world_supports(self.kin.as_mut(), q_measured.as_slice(), &mut supports);
        let mut problem = None;
        for (oi, obj) in self.scene.objects.iter().enumerate() {
            let held = grasps
                .iter()
                .flatten()
                .any(|&h| self.scene.handles[h].object == oi);
            if held || obj.faces.is_empty() {
                continue;
            }
            let x_wo = obj.pose(q_measured.as_slice());
            if rest_on_support(&x_wo, &obj.faces, &supports, &self.settings.resting).is_none() {
                problem = Some(format!(
                    "object `{}` is neither held nor resting on a support (measured at x {:.3} y {:.3} z {:.3} m)",
                    obj.name, x_wo.translation.x, x_wo.translation.y, x_wo.translation.z
                ));
                break;
            }
        }
        self.supports = supports;
        if let Some(reason) = problem {
            return Err(ExecError::NoMatchingState { reason });
        }
        let held: Vec<Option<HandleId>> = grasps.iter().map(|h| h.map(HandleId::new)).collect();
        let state = self
            .graph
            .state_with_grasps(&held)
            .map(|s| self.graph.state(s))
            .ok_or_else(|| ExecError::NoMatchingState {
                reason: format!(
                    "the grasps held ({}) form no state of the graph",
                    describe_grasps(&self.scene, &grasps)
                ),
            })?
            .name
            .clone();
        let mut q = q_measured.clone();
        let projection = projector.project(q.as_mut_slice(), &state)?;
        let mut corrections = Vec::new();
        for o in &self.scene.objects {
            let before = free_flyer_pose(q_measured.as_slice(), o.idx_q, &o.base);
            let after = free_flyer_pose(q.as_slice(), o.idx_q, &o.base);
            corrections.push(correction(&o.name, &before, &after));
        }
        for f in &self.scene.fixtures {
            let before = free_flyer_pose(q_measured.as_slice(), f.idx_q, &f.base);
            let after = free_flyer_pose(q.as_slice(), f.idx_q, &f.base);
            corrections.push(correction(&f.name, &before, &after));
        }
        Ok(Estimate {
            t_s: m.t_s,
            q,
            state,
            grasps,
            q_measured,
            corrections,
            projection,
        })
    }

    /// The calibration correction of gripper `gi` the end-effector marker shows:
    /// `C = X_WG_believed(q_encoders)⁻¹ · X_WG_marker`.
    pub fn gripper_correction(&mut self, m: &Measurements, gi: usize) -> Se3 {
        let x_believed = self.gripper_pose(m.encoders.as_slice(), gi);
        x_believed.inverse_mul(&m.grippers[gi])
    }

    /// Applies a calibration correction to gripper `gripper` (`X_WG := X_WG · C`).
    pub fn apply_calibration(&mut self, gripper: &str, correction: &Se3) {
        if let Some(g) = self.scene.gripper_index(gripper) {
            let f = &mut self.scene.grippers[g].frame;
            f.offset = f.offset * correction;
        }
    }
}

fn correction(body: &str, before: &Se3, after: &Se3) -> BodyCorrection {
    BodyCorrection {
        body: body.to_string(),
        translation_m: (after.translation - before.translation).norm(),
        rotation_rad: log3(&(before.rotation.transpose() * after.rotation)).norm(),
    }
}

/// "g1 grasps h1, g2 grasps nothing".
pub fn describe_grasps(scene: &Scene, grasps: &[Option<usize>]) -> String {
    grasps
        .iter()
        .enumerate()
        .map(|(g, h)| match h {
            Some(h) => format!(
                "{} grasps {}",
                scene.grippers[g].name, scene.handles[*h].name
            ),
            None => format!("{} holds nothing", scene.grippers[g].name),
        })
        .collect::<Vec<_>>()
        .join(", ")
}
