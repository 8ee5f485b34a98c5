//! [`StackExecutor`]: the executor of `agimus run` — every plan segment executed by the stack
//! of tasks compiled for its transition ([`crate::control::Controller`], paper §V), at the
//! control rate.
//!
//! Per tick: the segment's reference `q_ref(τ), v_ref(τ)` is sampled (τ held at 0 while a
//! release opens its gripper, then running); the believed configuration is built — robots
//! from the encoders, resting objects where they were last believed, held objects carried by
//! their gripper (`X_WO = X_WG(q) X_GO`, an [`Attachment`] of the controller), environment
//! bodies as planned; the stack is solved; the velocity and the gripper commands are sent.
//!
//! **What the camera corrects** (at its rate, every pose filtered — [`PoseFilter`]): every
//! gripper's offset from its model frame, `O_G = X_WG,model(q)⁻¹ X_WG,marker` (a calibration
//! error of the arm), applied to the current value of the relative-pose tasks (the stack
//! regulates the true relative poses the plan asks for: gripper on handle, hand to hand);
//! every resting object's pose, `X_WO,marker`; every carried object's pose in its gripper's
//! model frame, `X_FO = X_WF(q)⁻¹ X_WO,marker`. A task with a `Measured` reference is a
//! position-based visual servo on that corrected belief: the approach of a gripper onto a
//! handle (the camera bias cancels in the relative pose), the carried object put on its
//! support where the plan puts it.
//!
//! Coordinates the stack does not actuate are fixed: objects, environment bodies and the
//! finger joints, which the gripper drives from its command (closing at the compiled finger
//! speed over the finger's range, or `closure_rate_per_s` for a gripper without joints).
//!
//! Conventions: SI units; poses `X_WF`; `X_GO` relative to the gripper's model frame; tick
//! times include the belief and the reference sampling.

use std::ops::Range;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::DVector;

use super::pose_filter::PoseFilter;
use super::run_monitor::RunMonitor;
use super::system::corrected_model;
use super::{
    sample_segment, segment_duration, set_free_flyer_pose, ConfigLayout, ControlInput,
    ControlOutput, ControlStatus, ControllerPort, ExecError, ExecutorStatistics, GripperCommand,
    Scene,
};
use crate::artifact::{Artifact, ControllerDef, Reference, StepKind, TaskKind};
use crate::control::{
    Attachment, Controller, ControllerSettings, ControllerStatus, FingerPhase, References,
};
use crate::graph::{ConstraintGraph, HandleId};
use crate::math::Se3;
use crate::model::{forward_kinematics, frame_placement, Data, FrameId, Model};
use crate::planner::PlanSegment;

/// Parameters of the executor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExecutorSettings {
    /// Settings of every controller (solver, limits, blending, feet).
    pub controller: ControllerSettings,
    /// Closure rate of a gripper without finger joints (1/s).
    pub closure_rate_per_s: f64,
    /// Control period (s).
    pub dt_s: f64,
}

impl Default for ExecutorSettings {
    fn default() -> Self {
        ExecutorSettings {
            controller: ControllerSettings::default(),
            closure_rate_per_s: 2.0,
            dt_s: 1e-3,
        }
    }
}

/// Where the executor believes an object is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Belief {
    /// At rest at `X_WO`.
    Resting(Se3),
    /// Held by scene gripper `gripper` at `X_FO` in its model frame.
    Carried { gripper: usize, x_fo: Se3 },
}

/// Weight (in samples) of an estimate a filter starts from at the start of a plan (the
/// estimator averages that many frames).
const PRIOR_SAMPLES: usize = 10;

/// The controllers of an artifact, executing plan segments (see the module documentation).
pub struct StackExecutor {
    model: Arc<Model>,
    data: Data,
    artifact: Artifact,
    graph: ConstraintGraph,
    scene: Scene,
    layout: ConfigLayout,
    settings: ExecutorSettings,
    controllers: Vec<Option<Controller>>,
    robot_q: Vec<Range<usize>>,
    gripper_frames: Vec<FrameId>,
    closure_rates: Vec<f64>,
    object_v: Vec<usize>,
    fixed: Vec<bool>,
    // The current segment.
    active: Option<usize>,
    segment: Option<PlanSegment>,
    step: StepKind,
    holders: Vec<Option<HandleId>>,
    releasing: Option<usize>,
    closing: Option<(usize, usize)>,
    controller_grippers: Vec<Option<usize>>,
    task_names: Vec<String>,
    path_origin_s: f64,
    // Beliefs and buffers.
    beliefs: Vec<Option<Belief>>,
    object_filters: Vec<PoseFilter>,
    gripper_offsets: Vec<PoseFilter>,
    attachments: Vec<Attachment>,
    /// Per object, whether `write_beliefs` has placed it yet.
    written: Vec<bool>,
    /// A camera frame's configuration, its forward kinematics and gripper frames.
    frame_q: DVector<f64>,
    frame_data: Data,
    frame_grippers: Vec<Se3>,
    q: DVector<f64>,
    q_ref: DVector<f64>,
    v_ref: DVector<f64>,
    zeros: DVector<f64>,
    qdot: DVector<f64>,
    qdot_prev: DVector<f64>,
    forces: Vec<f64>,
    monitor: RunMonitor,
}

impl StackExecutor {
    /// An executor of `artifact`'s controllers over `model`, believing the gripper frames of
    /// `scene` (resolved against the same model).
    pub fn new(
        artifact: &Artifact,
        model: Arc<Model>,
        scene: Scene,
        settings: ExecutorSettings,
    ) -> Result<StackExecutor, ExecError> {
        let graph = ConstraintGraph::from_artifact(artifact)
            .map_err(|source| ExecError::Graph { source })?;
        let nv = model.nv();
        let mut fixed = vec![false; nv];
        let mut object_v = Vec::with_capacity(scene.objects.len());
        for root in scene.objects.iter().map(|o| o.idx_q) {
            let v = v_of_q(&model, root).ok_or_else(|| ExecError::NotFreeFlyer {
                body: format!("coordinate {root}"),
                role: "an object",
            })?;
            object_v.push(v);
            fixed[v..v + 6].fill(true);
        }
        for f in &scene.fixtures {
            if let Some(v) = v_of_q(&model, f.idx_q) {
                fixed[v..v + 6].fill(true);
            }
        }
        for finger in scene.grippers.iter().flat_map(|g| &g.fingers) {
            fixed[finger.idx_v] = true;
        }
        let gripper_frames = scene
            .grippers
            .iter()
            .map(|g| FrameId::new(g.frame.frame))
            .collect();
        let closure_rates = scene
            .grippers
            .iter()
            .map(|g| closure_rate(artifact, g, settings.closure_rate_per_s))
            .collect();
        let monitor = RunMonitor::new(artifact, &model, settings.controller.foot_half_extents_m);
        // The robots' coordinates: all but the objects' and the fixtures'.
        let mut passive: Vec<usize> = scene
            .objects
            .iter()
            .map(|o| o.idx_q)
            .chain(scene.fixtures.iter().map(|f| f.idx_q))
            .collect();
        passive.sort_unstable();
        let mut robot_q = Vec::new();
        let mut start = 0;
        for a in passive {
            if a > start {
                robot_q.push(start..a);
            }
            start = a + 7;
        }
        if model.nq() > start {
            robot_q.push(start..model.nq());
        }
        let layout = ConfigLayout::of_model(&model);
        Ok(StackExecutor {
            data: Data::new(&model),
            controllers: vec![None; artifact.controllers.len()],
            artifact: artifact.clone(),
            graph,
            layout,
            settings,
            robot_q,
            gripper_frames,
            closure_rates,
            object_v,
            fixed,
            active: None,
            segment: None,
            step: StepKind::Transit,
            holders: vec![None; scene.grippers.len()],
            releasing: None,
            closing: None,
            controller_grippers: Vec::new(),
            task_names: Vec::new(),
            path_origin_s: 0.0,
            beliefs: vec![None; scene.objects.len()],
            object_filters: vec![PoseFilter::default(); scene.objects.len()],
            gripper_offsets: vec![PoseFilter::default(); scene.grippers.len()],
            attachments: Vec::with_capacity(scene.objects.len()),
            written: vec![false; scene.objects.len()],
            frame_q: DVector::zeros(model.nq()),
            frame_data: Data::new(&model),
            frame_grippers: vec![Se3::identity(); scene.grippers.len()],
            q: DVector::zeros(model.nq()),
            q_ref: DVector::zeros(model.nq()),
            v_ref: DVector::zeros(nv),
            zeros: DVector::zeros(nv),
            qdot: DVector::zeros(nv),
            qdot_prev: DVector::zeros(nv),
            forces: Vec::new(),
            monitor,
            scene,
            model,
        })
    }

    /// `X_WF` of scene gripper `g`'s model frame, from the last forward kinematics.
    fn gripper_frame(&mut self, g: usize) -> Se3 {
        frame_placement(&self.model, &mut self.data, self.gripper_frames[g])
    }

    /// Re-decides which objects are carried, by whom, for the segment starting at the belief
    /// `self.q` (forward kinematics already run there); a belief that changes kind keeps its
    /// filter's weight.
    fn settle_beliefs(&mut self) {
        for oi in 0..self.scene.objects.len() {
            let holder = self.holders.iter().enumerate().find_map(|(g, h)| {
                let h = (*h)?;
                (self.scene.handles[h.index()].object == oi && Some(g) != self.releasing)
                    .then_some(g)
            });
            let (now, weight) = match self.beliefs[oi] {
                Some(Belief::Carried { gripper, x_fo }) => {
                    if holder == Some(gripper) {
                        continue;
                    }
                    (
                        self.gripper_frame(gripper) * x_fo,
                        self.object_filters[oi].n,
                    )
                }
                Some(Belief::Resting(x)) => {
                    if holder.is_none() {
                        continue;
                    }
                    (x, self.object_filters[oi].n)
                }
                None => (
                    self.scene.objects[oi].pose(self.q_ref.as_slice()),
                    PRIOR_SAMPLES,
                ),
            };
            self.set_belief(oi, holder, now, weight);
        }
    }

    /// Object `oi` is at `x_wo`, carried by `holder` or resting, known as well as `weight`
    /// camera samples.
    fn set_belief(&mut self, oi: usize, holder: Option<usize>, x_wo: Se3, weight: usize) {
        let belief = match holder {
            Some(g) => Belief::Carried {
                gripper: g,
                x_fo: self.gripper_frame(g).inverse_mul(&x_wo),
            },
            None => Belief::Resting(x_wo),
        };
        let x = match belief {
            Belief::Carried { x_fo, .. } => x_fo,
            Belief::Resting(x) => x,
        };
        self.beliefs[oi] = Some(belief);
        self.object_filters[oi] = PoseFilter::with_prior(x, weight);
    }

    /// Writes the believed object poses into `self.q`; carried objects need the forward
    /// kinematics of `self.q`'s robot coordinates in `self.data`. An object carried by a
    /// gripper on another object (a sphere on a cylinder's magnet) is placed after its
    /// carrier, from the forward kinematics of the carrier's believed pose; the attachments
    /// are listed carriers first.
    fn write_beliefs(&mut self) {
        self.attachments.clear();
        self.written.fill(false);
        for pass in 0..=self.beliefs.len() {
            if pass > 0 {
                forward_kinematics(&self.model, &mut self.data, self.q.as_slice());
            }
            let mut waiting = false;
            for oi in 0..self.beliefs.len() {
                if self.written[oi] {
                    continue;
                }
                let x_wo = match self.beliefs[oi] {
                    Some(Belief::Resting(x)) => x,
                    Some(Belief::Carried { gripper, x_fo }) => {
                        let carrier = self.scene.grippers[gripper].object;
                        if carrier.is_some_and(|c| !self.written[c]) {
                            waiting = true;
                            continue;
                        }
                        self.attachments.push(Attachment {
                            object_v: self.object_v[oi],
                            carrier: self.gripper_frames[gripper],
                            x_go: x_fo,
                        });
                        self.gripper_frame(gripper) * x_fo
                    }
                    None => {
                        self.written[oi] = true;
                        continue;
                    }
                };
                let o = &self.scene.objects[oi];
                set_free_flyer_pose(self.q.as_mut_slice(), o.idx_q, &o.base, &x_wo);
                self.written[oi] = true;
            }
            if !waiting {
                break;
            }
        }
    }

    /// Folds one camera frame into the grippers' offsets and the objects' beliefs: the
    /// markers against the model's gripper frames where the robots were when the frame was
    /// taken (`q_at_frame`), else where the belief has them now (forward kinematics of its
    /// robot coordinates already in `self.data`).
    fn camera_sample(&mut self, frame: &super::CameraFrame) {
        let at_frame = frame.q_at_frame.len() == self.q.len();
        if at_frame {
            self.frame_q.copy_from_slice(self.q.as_slice());
            copy_ranges(
                &self.robot_q,
                &frame.q_at_frame,
                self.frame_q.as_mut_slice(),
            );
            forward_kinematics(&self.model, &mut self.frame_data, self.frame_q.as_slice());
        }
        for g in 0..self.gripper_frames.len() {
            let data = if at_frame {
                &mut self.frame_data
            } else {
                &mut self.data
            };
            self.frame_grippers[g] = frame_placement(&self.model, data, self.gripper_frames[g]);
        }
        for g in 0..self.gripper_frames.len() {
            // The marker sees the gripper frame, `offset` after the model frame.
            let marker = frame.grippers[g] * self.scene.grippers[g].frame.offset.inverse();
            let sample = self.frame_grippers[g].inverse_mul(&marker);
            let _ = self.gripper_offsets[g].add(&sample);
        }
        for oi in 0..self.beliefs.len() {
            let x_wo = frame.objects[oi];
            self.beliefs[oi] = match self.beliefs[oi] {
                Some(Belief::Resting(_)) => {
                    Some(Belief::Resting(self.object_filters[oi].add(&x_wo)))
                }
                Some(Belief::Carried { gripper, .. }) => {
                    let sample = self.frame_grippers[gripper].inverse_mul(&x_wo);
                    Some(Belief::Carried {
                        gripper,
                        x_fo: self.object_filters[oi].add(&sample),
                    })
                }
                None => None,
            };
        }
    }

    /// The grippers' measured offsets, to the active controller's relative-pose tasks.
    fn push_offsets(&mut self, ci: usize) {
        let Some(c) = self.controllers[ci].as_mut() else {
            return;
        };
        for (g, f) in self.gripper_offsets.iter().enumerate() {
            if let Some(x) = f.x {
                c.set_frame_offset(self.gripper_frames[g], x);
            }
        }
    }

    fn gripper_commands(&self, controller: &Controller, out: &mut ControlOutput) {
        for (g, cmd) in out.grippers.iter_mut().enumerate() {
            let speed = self.closure_rates[g];
            let phase = self
                .controller_grippers
                .iter()
                .position(|&s| s == Some(g))
                .and_then(|ci| controller.finger_phase(ci));
            let close = match phase {
                Some(FingerPhase::Closing | FingerPhase::Contact) => true,
                Some(_) => false,
                None => self.holders[g].is_some() && self.releasing != Some(g),
            };
            *cmd = if close {
                GripperCommand::Close { speed }
            } else {
                GripperCommand::Open { speed }
            };
        }
    }
}

impl ControllerPort for StackExecutor {
    fn name(&self) -> &str {
        "stack of tasks"
    }

    fn begin_plan(&mut self) {
        self.beliefs.fill(None);
        self.qdot_prev.fill(0.0);
    }

    fn begin(&mut self, index: usize, segment: &PlanSegment, q: &[f64]) -> Result<(), ExecError> {
        let name = segment
            .controller
            .as_deref()
            .unwrap_or(segment.transition.as_str());
        let unknown = || ExecError::UnknownController {
            controller: name.to_string(),
            segment: index,
        };
        let id = self.graph.controller_by_name(name).ok_or_else(unknown)?;
        let transition = self
            .graph
            .transition_by_name(&segment.transition)
            .map(|t| self.graph.transition(t))
            .ok_or_else(unknown)?;
        self.holders
            .clone_from(&self.graph.state(transition.containing_state).grasps);
        let def: &ControllerDef = self.graph.controller(id);
        self.step = def.step;
        let grasp = transition.grasp.and_then(|(g, h)| {
            Some((
                self.scene
                    .gripper_index(&self.graph.grippers()[g.index()])?,
                self.scene.handle_index(&self.graph.handles()[h.index()])?,
            ))
        });
        self.releasing = grasp
            .filter(|_| def.step == StepKind::Release)
            .map(|(g, _)| g);
        self.closing = grasp.filter(|_| def.step == StepKind::Approach);
        let ci = id.index();
        if self.controllers[ci].is_none() {
            let mut c = Controller::from_definition(
                def,
                &self.artifact,
                &self.model,
                self.settings.controller,
            )
            .map_err(|source| ExecError::Control {
                controller: name.to_string(),
                source,
            })?;
            c.set_fixed_coordinates(&self.fixed)
                .map_err(|source| ExecError::Control {
                    controller: name.to_string(),
                    source,
                })?;
            self.controllers[ci] = Some(c);
        }
        self.active = Some(ci);
        self.segment = Some(segment.clone());
        self.path_origin_s = 0.0;
        // The belief at the segment start.
        sample_segment(
            &self.layout,
            segment,
            0.0,
            self.q_ref.as_mut_slice(),
            self.v_ref.as_mut_slice(),
        );
        self.q.copy_from_slice(self.q_ref.as_slice());
        self.copy_robots(q);
        forward_kinematics(&self.model, &mut self.data, self.q.as_slice());
        self.settle_beliefs();
        self.write_beliefs();
        self.push_offsets(ci);
        let grippers: Vec<Option<usize>> = {
            let c = self.controllers[ci].as_ref().expect("built above");
            c.grippers()
                .iter()
                .map(|g| self.scene.gripper_index(g))
                .collect()
        };
        self.controller_grippers = grippers;
        self.forces = vec![0.0; self.controller_grippers.len()];
        let (model, data) = (self.model.clone(), &mut self.data);
        let (qv, prev, attachments) = (&self.q, &self.qdot_prev, &self.attachments);
        let c = self.controllers[ci].as_mut().expect("built above");
        c.set_attachments(attachments);
        c.start(&model, data, qv.as_slice(), 0.0, prev.as_slice())
            .map_err(|source| ExecError::Control {
                controller: name.to_string(),
                source,
            })?;
        self.task_names = c.tasks().map(|t| t.name.clone()).collect();
        Ok(())
    }

    fn task_names(&self) -> &[String] {
        &self.task_names
    }

    fn step(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) -> ControlStatus {
        let started = Instant::now();
        let Some(segment) = self.segment.take() else {
            return ControlStatus::Failed {
                reason: "no segment started".to_string(),
            };
        };
        let status = self.tick(&segment, input, out);
        self.segment = Some(segment);
        self.monitor.ticks.record(started.elapsed());
        status
    }

    /// The planner plans with the corrected gripper frame from now on, and the planned
    /// relative poses the servo follows are evaluated in this executor's model: it takes the
    /// same correction (the camera's measured offset of that gripper is re-expressed from
    /// the corrected frame, so the correction is not counted twice).
    fn apply_calibration(&mut self, gripper: &str, correction: &Se3) -> Result<(), ExecError> {
        let model = corrected_model(&mut self.artifact, gripper, correction)?;
        self.model = Arc::new(model);
        self.data = Data::new(&self.model);
        if let Some(g) = self.scene.gripper_index(gripper) {
            let filter = &mut self.gripper_offsets[g];
            filter.x = filter.x.map(|x| correction.inverse() * x);
        }
        Ok(())
    }

    fn statistics(&self) -> ExecutorStatistics {
        self.monitor.statistics()
    }
}

impl StackExecutor {
    fn tick(
        &mut self,
        segment: &PlanSegment,
        input: &ControlInput<'_>,
        out: &mut ControlOutput,
    ) -> ControlStatus {
        let Some(ci) = self.active else {
            return ControlStatus::Failed {
                reason: "no controller".to_string(),
            };
        };
        let t = input.t_s;
        let holds = self.controllers[ci]
            .as_ref()
            .is_some_and(Controller::holds_path);
        if holds {
            self.path_origin_s = t;
        }
        let duration = segment_duration(segment);
        let tau = (t - self.path_origin_s).max(0.0);
        let finished = tau >= duration;
        sample_segment(
            &self.layout,
            segment,
            tau,
            self.q_ref.as_mut_slice(),
            self.v_ref.as_mut_slice(),
        );
        // The belief: planned environment, encoders for the robots, believed objects.
        self.q.copy_from_slice(self.q_ref.as_slice());
        self.copy_robots(input.q);
        forward_kinematics(&self.model, &mut self.data, self.q.as_slice());
        if let Some(frame) = input.camera {
            if self.scene.grippers.iter().any(|g| g.object.is_some()) {
                // A gripper on an object is seen where the belief has that object.
                self.write_beliefs();
                forward_kinematics(&self.model, &mut self.data, self.q.as_slice());
            }
            self.camera_sample(frame);
            self.push_offsets(ci);
        }
        self.write_beliefs();
        for (f, g) in self.forces.iter_mut().zip(&self.controller_grippers) {
            *f = g.and_then(|g| input.forces.get(g).copied()).unwrap_or(0.0);
        }
        let velocity = if holds || finished {
            self.zeros.as_slice()
        } else {
            self.v_ref.as_slice()
        };
        let references = References {
            configuration: self.q_ref.as_slice(),
            velocity,
            path_finished: finished,
            contact_forces_n: &self.forces,
        };
        let model = self.model.clone();
        let controller = self.controllers[ci]
            .as_mut()
            .expect("active controller is built");
        controller.set_attachments(&self.attachments);
        let report = controller.step(
            &model,
            &mut self.data,
            self.q.as_slice(),
            t,
            &references,
            self.settings.dt_s,
            &mut self.qdot,
        );
        let report = match report {
            Ok(r) => r,
            Err(e) => {
                return ControlStatus::Failed {
                    reason: format!("controller `{}`: {e}", controller.name()),
                }
            }
        };
        out.v.copy_from(&self.qdot);
        self.qdot_prev.copy_from(&self.qdot);
        out.task_errors.clear();
        out.task_errors.extend(controller.error_norms());
        out.task_errors_by_unit.clear();
        out.task_errors_by_unit
            .extend(controller.error_norms_by_unit());
        out.path_time_s = tau.min(duration);
        let controller = self.controllers[ci]
            .take()
            .expect("active controller is built");
        self.gripper_commands(&controller, out);
        // The grasp closed on contact: the object is carried from now on.
        if let Some((g, h)) = self.closing {
            let ci_g = self.controller_grippers.iter().position(|&s| s == Some(g));
            if ci_g.and_then(|c| controller.finger_phase(c)) == Some(FingerPhase::Contact) {
                let oi = self.scene.handles[h].object;
                if let Some(Belief::Resting(x)) = self.beliefs[oi] {
                    let n = self.object_filters[oi].n;
                    self.set_belief(oi, Some(g), x, n);
                }
            }
        }
        let status = match report.status {
            ControllerStatus::Done => ControlStatus::Done,
            ControllerStatus::TimedOut { task } => ControlStatus::Failed {
                reason: format!(
                    "controller `{}`: task `{}` timed out",
                    controller.name(),
                    controller.tasks().nth(task).map_or("", |t| t.name.as_str())
                ),
            },
            _ => ControlStatus::Running,
        };
        self.controllers[ci] = Some(controller);
        self.monitor.watch(&model, &mut self.data, input.q);
        status
    }

    /// Copies the robots' coordinates of the encoders `q` into the belief.
    fn copy_robots(&mut self, q: &[f64]) {
        copy_ranges(&self.robot_q, q, self.q.as_mut_slice());
    }
}

/// Copies the coordinates `ranges` of `from` into `to`.
fn copy_ranges(ranges: &[Range<usize>], from: &[f64], to: &mut [f64]) {
    for r in ranges {
        to[r.clone()].copy_from_slice(&from[r.clone()]);
    }
}

/// The first velocity coordinate of the free-flyer whose configuration starts at `idx_q`.
fn v_of_q(model: &Model, idx_q: usize) -> Option<usize> {
    model
        .joints()
        .iter()
        .find(|j| j.idx_q == idx_q && j.nv == 6)
        .map(|j| j.idx_v)
}

/// The closure rate of gripper `g` (1/s): the compiled finger speed over the finger's range,
/// or `default` for a gripper without finger joints.
fn closure_rate(artifact: &Artifact, g: &super::SceneGripper, default: f64) -> f64 {
    let Some(finger) = g.fingers.first() else {
        return default;
    };
    let range = (finger.upper - finger.lower).abs();
    let speed = artifact
        .controllers
        .iter()
        .flat_map(|c| c.levels.iter().flatten())
        .find_map(|t| match (&t.task, &t.reference) {
            (TaskKind::GripperClose { gripper, .. }, Reference::Force { speed, .. })
                if *gripper == g.name =>
            {
                Some(*speed)
            }
            _ => None,
        });
    match speed {
        Some(s) if range > 0.0 && s > 0.0 => s / range,
        _ => default,
    }
}
