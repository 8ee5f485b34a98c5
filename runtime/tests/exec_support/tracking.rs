//! [`TrackingController`]: a controller executing the artifact's controller definitions
//! with joint-space posture tracking as its motion law.
//!
//! Motion: `v = v_ref(τ) + gain · (q_ref(τ) ⊖ q)` on the robots' coordinates (objects,
//! fixtures and finger joints are not tracked: their velocity entries are zero; fingers
//! follow the gripper commands). The end conditions, gripper
//! actions and task errors follow the segment's [`ControllerDef`]: on an approach step the
//! gripper closes once the path is finished and the segment ends on contact (grip force
//! over the task's threshold) or fails at the time-out; on a release step the gripper
//! opens first, the reference is held at the start until the contact breaks, then the path
//! is tracked; a path-end task ends the segment when the path is finished and the posture
//! error is under its threshold, and fails after its time-out. Relative-pose (grasp) task
//! errors are computed from the believed kinematics; balance and contact-normal tasks,
//! which posture tracking does not regulate separately, report `NaN`.
//!
//! A test double of the executor for the supervisor tests on the hand-written gantry (which
//! has no `Model` for the compiled stacks to run on); `agimus run` executes with
//! `StackExecutor`. Conventions as in [`ControllerPort`].

use nalgebra::DVector;

use agimus_runtime::artifact::{ControllerDef, EndCondition, StepKind, TaskKind};
use agimus_runtime::exec::{
    grasp_error, sample_segment, segment_duration, state_grasps, ConfigLayout, ControlInput,
    ControlOutput, ControlStatus, ControllerPort, ExecError, ExecutorStatistics, GripperCommand,
    KinematicsPort, Scene,
};
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::math::Se3;
use agimus_runtime::planner::PlanSegment;

/// Parameters of the tracking controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingSettings {
    /// Posture gain (1/s).
    pub gain: f64,
    /// Closure rate of the grippers (1/s).
    pub closure_speed: f64,
    /// Posture error threshold when a segment has no path-end task.
    pub error_threshold: f64,
    /// Time-out after the path end when a segment has no path-end task (s).
    pub timeout_s: f64,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        TrackingSettings {
            gain: 20.0,
            closure_speed: 2.0,
            error_threshold: 1e-3,
            timeout_s: 2.0,
        }
    }
}

/// Executes controller definitions by posture tracking.
pub struct TrackingController {
    kin: Box<dyn KinematicsPort>,
    scene: Scene,
    graph: ConstraintGraph,
    controllers: Vec<ControllerDef>,
    settings: TrackingSettings,
    active: usize,
    segment: Option<PlanSegment>,
    task_names: Vec<String>,
    passive_v: Vec<bool>,
    layout: ConfigLayout,
    opening: Vec<(usize, f64, f64)>,
    from_grasps: Vec<Option<usize>>,
    break_time: Option<f64>,
    q_ref: DVector<f64>,
    v_ref: DVector<f64>,
    dq: DVector<f64>,
}

impl TrackingController {
    /// A controller over the controller definitions `controllers` (an artifact's), believing
    /// `kin` and the gripper frames of `scene`.
    pub fn new(
        controllers: Vec<ControllerDef>,
        kin: Box<dyn KinematicsPort>,
        scene: Scene,
        graph: ConstraintGraph,
        settings: TrackingSettings,
    ) -> TrackingController {
        let layout = kin.layout().clone();
        let mut passive_v = vec![false; layout.nv()];
        for idx_q in scene
            .objects
            .iter()
            .map(|o| o.idx_q)
            .chain(scene.fixtures.iter().map(|f| f.idx_q))
        {
            if let Some(s) = layout.slot_at_q(idx_q) {
                passive_v[s.idx_v..s.idx_v + s.space.nv()].fill(true);
            }
        }
        // Finger joints follow the gripper commands, not the posture task.
        for f in scene.grippers.iter().flat_map(|g| &g.fingers) {
            passive_v[f.idx_v] = true;
        }
        TrackingController {
            q_ref: DVector::zeros(layout.nq()),
            v_ref: DVector::zeros(layout.nv()),
            dq: DVector::zeros(layout.nv()),
            kin,
            scene,
            graph,
            controllers,
            settings,
            active: 0,
            segment: None,
            task_names: Vec::new(),
            passive_v,
            layout,
            opening: Vec::new(),
            from_grasps: Vec::new(),
            break_time: None,
        }
    }

    fn def(&self) -> &ControllerDef {
        &self.controllers[self.active]
    }

    fn posture_error(&self) -> f64 {
        self.dq
            .iter()
            .zip(&self.passive_v)
            .filter(|(_, p)| !**p)
            .map(|(d, _)| d * d)
            .sum::<f64>()
            .sqrt()
    }
}

impl ControllerPort for TrackingController {
    fn name(&self) -> &str {
        "posture tracking (test double)"
    }

    fn begin_plan(&mut self) {}

    fn statistics(&self) -> ExecutorStatistics {
        ExecutorStatistics::default()
    }

    fn begin(&mut self, index: usize, segment: &PlanSegment, _q: &[f64]) -> Result<(), ExecError> {
        let name = segment
            .controller
            .as_deref()
            .unwrap_or(segment.transition.as_str());
        self.active = self
            .controllers
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| ExecError::UnknownController {
                controller: name.to_string(),
                segment: index,
            })?;
        self.task_names = self
            .def()
            .levels
            .iter()
            .flatten()
            .map(|t| t.name.clone())
            .collect();
        self.from_grasps = state_grasps(&self.graph, &segment.from_state)
            .unwrap_or_else(|| vec![None; self.scene.grippers.len()]);
        // The grippers this controller opens, with their contact-break thresholds.
        self.opening = self.controllers[self.active]
            .levels
            .iter()
            .flatten()
            .filter_map(|task| match (&task.task, &task.end) {
                (
                    TaskKind::GripperOpen { gripper, .. },
                    EndCondition::ContactBreak {
                        force_threshold_n,
                        timeout_s,
                    },
                ) => self
                    .scene
                    .gripper_index(gripper)
                    .map(|g| (g, *force_threshold_n, *timeout_s)),
                _ => None,
            })
            .collect();
        self.segment = Some(segment.clone());
        self.break_time = None;
        Ok(())
    }

    fn task_names(&self) -> &[String] {
        &self.task_names
    }

    fn step(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) -> ControlStatus {
        let Some(segment) = self.segment.as_ref() else {
            return ControlStatus::Failed {
                reason: "no segment started".to_string(),
            };
        };
        let duration = segment_duration(segment);
        let step = self.controllers[self.active].step;
        let t = input.t_s;
        if self.break_time.is_none()
            && self
                .opening
                .iter()
                .all(|&(g, thr, _)| input.forces.get(g).is_none_or(|f| *f < thr))
        {
            self.break_time = Some(t);
        }
        let tau = if step == StepKind::Release && !self.opening.is_empty() {
            self.break_time.map_or(0.0, |tb| t - tb)
        } else {
            t
        };
        out.path_time_s = tau.min(duration);
        let layout = &self.layout;
        sample_segment(
            layout,
            segment,
            tau,
            self.q_ref.as_mut_slice(),
            self.v_ref.as_mut_slice(),
        );
        let moving = tau < duration;
        layout.difference(input.q, self.q_ref.as_slice(), self.dq.as_mut_slice());
        for i in 0..out.v.len() {
            out.v[i] = if self.passive_v[i] {
                0.0
            } else {
                (if moving { self.v_ref[i] } else { 0.0 }) + self.settings.gain * self.dq[i]
            };
        }
        // Gripper commands: keep holding what the from-state holds, open the others.
        let speed = self.settings.closure_speed;
        for (g, cmd) in out.grippers.iter_mut().enumerate() {
            *cmd = if self.from_grasps.get(g).is_some_and(|h| h.is_some()) {
                GripperCommand::Close { speed }
            } else {
                GripperCommand::Open { speed }
            };
        }
        let posture_error = self.posture_error();
        out.task_errors.clear();
        let mut done = true;
        let mut failure: Option<String> = None;
        let mut has_path_end = false;
        let def = &self.controllers[self.active];
        for task in def.levels.iter().flatten() {
            let error = match &task.task {
                TaskKind::Posture { .. } => posture_error,
                TaskKind::RelativePose {
                    gripper, handle, ..
                } => match (
                    self.scene.gripper_index(gripper),
                    self.scene.handle_index(handle),
                ) {
                    (Some(g), Some(h)) => {
                        let x_wg = self.scene.grippers[g]
                            .frame
                            .placement(self.kin.as_mut(), input.q);
                        let hd = &self.scene.handles[h];
                        let x_wh = self.scene.objects[hd.object].pose(input.q) * hd.x_oh;
                        let (p, r) = grasp_error(&x_wg, &x_wh, &hd.mask);
                        (p * p + r * r).sqrt()
                    }
                    _ => f64::NAN,
                },
                TaskKind::GripperClose { gripper, .. } => {
                    let g = self.scene.gripper_index(gripper);
                    if let Some(g) = g {
                        out.grippers[g] = if tau >= duration {
                            GripperCommand::Close { speed }
                        } else {
                            GripperCommand::Open { speed }
                        };
                    }
                    let force = g.and_then(|g| input.forces.get(g)).copied().unwrap_or(0.0);
                    match task.end {
                        EndCondition::Contact {
                            force_threshold_n, ..
                        } => (force_threshold_n - force).max(0.0),
                        _ => f64::NAN,
                    }
                }
                TaskKind::GripperOpen { gripper, .. } => {
                    let g = self.scene.gripper_index(gripper);
                    if let Some(g) = g {
                        out.grippers[g] = GripperCommand::Open { speed };
                    }
                    g.and_then(|g| input.forces.get(g)).copied().unwrap_or(0.0)
                }
                _ => f64::NAN,
            };
            out.task_errors.push(error);
            match task.end {
                EndCondition::Persistent => {}
                EndCondition::PathEnd {
                    error_threshold,
                    timeout_s,
                } => {
                    has_path_end = true;
                    let e = if error.is_nan() { posture_error } else { error };
                    if tau < duration || e > error_threshold {
                        done = false;
                        if tau > duration + timeout_s {
                            failure.get_or_insert(format!(
                                "task `{}` did not converge: error {e:.2e} > {error_threshold:.1e} {timeout_s} s after the path end",
                                task.name
                            ));
                        }
                    }
                }
                EndCondition::Contact {
                    force_threshold_n,
                    timeout_s,
                } => {
                    let g = match &task.task {
                        TaskKind::GripperClose { gripper, .. } => self.scene.gripper_index(gripper),
                        _ => None,
                    };
                    let force = g.and_then(|g| input.forces.get(g)).copied().unwrap_or(0.0);
                    if force < force_threshold_n {
                        done = false;
                        if tau > duration + timeout_s {
                            failure.get_or_insert(format!(
                                "task `{}`: no contact (grip force {force:.1} N < {force_threshold_n} N) {timeout_s} s after the path end",
                                task.name
                            ));
                        }
                    }
                }
                EndCondition::ContactBreak {
                    force_threshold_n,
                    timeout_s,
                } => {
                    if self.break_time.is_none() {
                        done = false;
                        if t > timeout_s {
                            failure.get_or_insert(format!(
                                "task `{}`: the contact did not break (force over {force_threshold_n} N) within {timeout_s} s",
                                task.name
                            ));
                        }
                    }
                }
            }
        }
        if !has_path_end && (tau < duration || posture_error > self.settings.error_threshold) {
            done = false;
            if tau > duration + self.settings.timeout_s {
                failure.get_or_insert(format!(
                    "posture error {posture_error:.2e} still over {:.1e} {} s after the path end",
                    self.settings.error_threshold, self.settings.timeout_s
                ));
            }
        }
        match (failure, done) {
            (Some(reason), _) => ControlStatus::Failed { reason },
            (None, true) => ControlStatus::Done,
            (None, false) => ControlStatus::Running,
        }
    }

    fn apply_calibration(&mut self, gripper: &str, correction: &Se3) -> Result<(), ExecError> {
        if let Some(g) = self.scene.gripper_index(gripper) {
            let f = &mut self.scene.grippers[g].frame;
            f.offset = f.offset * correction;
        }
        Ok(())
    }
}
