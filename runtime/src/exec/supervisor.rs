//! [`Supervisor`]: estimate → plan → execute each segment with its transition's controller
//! → check the world after every mode change → on a mismatch re-estimate and re-plan, up to
//! a budget → report. (Longer than most files: the run loop, its checks after each mode
//! change and the recovery decisions share the run's state and one report.)
//!
//! After each segment that changes the mode (its start and end states differ) the
//! supervisor measures the world and compares every object with the plan's end of segment
//! (object in hand, object on the table); at a pregrasp waypoint it also compares the
//! measured gripper-handle relative pose (end-effector and object markers) with the planned
//! one, and on a deviation applies a calibration correction of the gripper to the
//! estimator, projector, planner and controller before re-planning (the paper's §VI.E
//! remedy). A controller time-out (no contact: the grasp missed) also triggers a re-plan.
//! The paper's system did not track failures; every failure seen here is recorded in the
//! [`RunReport`].
//!
//! Conventions: simulated time in seconds; tolerances in m and rad; the believed
//! configuration given to controllers is the encoders for the robots and the plan's
//! reference for objects and fixtures.

use std::time::Instant;

use nalgebra::DVector;

use super::{
    free_flyer_pose, segment_duration, segment_end, state_grasps, transition_grasp,
    CalibrationRecord, CameraFrame, ControlInput, ControlOutput, ControlStatus, ControllerPort,
    EstimateSummary, Estimator, ExecError, ExecObserver, FailureKind, FailureRecord, GraspRecord,
    GripperCommand, Measurements, ObjectPoseError, PlanRequest, PlannerPort, ProjectorPort,
    RobotPort, RunReport, SegmentSummary, Stage, TaskErrorMax, TickRecord, WorldEventKind,
};
use crate::artifact::{Artifact, WaypointKind};
use crate::error_chain;
use crate::math::{log3, Se3};
use crate::planner::{Plan, PlanSegment};
use crate::stop::StopFlag;

/// Tolerances and budgets of the supervisor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupervisorSettings {
    /// Largest number of re-plans.
    pub max_replans: usize,
    /// Largest object position deviation from the plan after a mode change (m).
    pub check_position_m: f64,
    /// Largest object rotation deviation from the plan after a mode change (rad).
    pub check_rotation_rad: f64,
    /// Largest gripper-handle deviation at pregrasp the approach servo absorbs (m); beyond
    /// it the calibration is corrected and the task re-planned.
    pub pregrasp_capture_m: f64,
    /// Goal position tolerance (m).
    pub goal_position_m: f64,
    /// Goal rotation tolerance (rad).
    pub goal_rotation_rad: f64,
    /// Longest a segment may run past its planned duration (s).
    pub max_overrun_s: f64,
    /// How long the camera looks at the scene before the first estimate (s): the fixtures'
    /// estimate averages those frames (a table tilted by marker noise can leave the goal on
    /// no state).
    pub initial_look_s: f64,
    /// Longest wait, after a physical failure (a slip, a fall), for the objects to come to
    /// rest before the world is estimated again (s).
    pub settle_wait_s: f64,
}

impl Default for SupervisorSettings {
    fn default() -> Self {
        SupervisorSettings {
            max_replans: 4,
            check_position_m: 0.015,
            check_rotation_rad: 0.1,
            pregrasp_capture_m: 0.04,
            goal_position_m: 0.01,
            goal_rotation_rad: 2f64.to_radians(),
            max_overrun_s: 30.0,
            initial_look_s: 2.0,
            settle_wait_s: 3.0,
        }
    }
}

/// The goal poses of objects.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GoalPoses {
    /// (object scene index, goal pose `X_WO`).
    pub objects: Vec<(usize, Se3)>,
}

impl GoalPoses {
    /// The object poses of the artifact's goal, resolved against the estimator's scene.
    pub fn from_artifact(
        artifact: &Artifact,
        estimator: &Estimator,
    ) -> Result<GoalPoses, ExecError> {
        let scene = estimator.scene();
        let mut objects = Vec::new();
        for (name, pose) in &artifact.problem.goal.poses {
            if let Some(oi) = scene.object_index(name) {
                objects.push((oi, pose.to_se3()));
            } else if scene.fixtures.iter().all(|f| &f.name != name)
                && artifact.system.bodies.iter().all(|b| &b.name != name)
            {
                // a robot's root pose (from a named posture) is the planner's business
                return Err(ExecError::UnknownFrame {
                    frame: name.clone(),
                    needed_by: "the goal poses".to_string(),
                });
            }
        }
        Ok(GoalPoses { objects })
    }
}

/// The parts a supervised run works with.
pub struct Supervisor<'a> {
    /// The robot and its sensors (the simulated world, or a robot over a middleware).
    pub robot: &'a mut dyn RobotPort,
    /// The estimator.
    pub estimator: &'a mut Estimator,
    /// The projector used by the estimator.
    pub projector: &'a mut dyn ProjectorPort,
    /// The planner.
    pub planner: &'a mut dyn PlannerPort,
    /// The controllers.
    pub controller: &'a mut dyn ControllerPort,
    /// Who is told what happens.
    pub observer: &'a mut dyn ExecObserver,
    /// Tolerances and budgets.
    pub settings: SupervisorSettings,
    /// The goal.
    pub goal: GoalPoses,
    /// A stop request, checked once per control tick and once per stage.
    pub stop: StopFlag,
}

enum Outcome {
    Completed,
    Replan,
    Stop,
}

struct Loop {
    out: ControlOutput,
    forces: Vec<f64>,
    objects: Vec<Se3>,
    object_names: Vec<String>,
    camera: CameraFrame,
    next_camera_s: f64,
    task_max: Vec<f64>,
    events_seen: usize,
    segment: usize,
    /// The first failure the world reported during the current segment.
    world_failure: Option<(FailureKind, String)>,
}

impl Supervisor<'_> {
    /// Runs the task to the end; never panics on a failed task: the report says what
    /// happened.
    pub fn run(&mut self) -> RunReport {
        let started = Instant::now();
        let mut report = RunReport::default();
        let nv = self.estimator.kinematics().layout().nv();
        let scene = self.robot.scene();
        let mut lp = Loop {
            out: ControlOutput::new(nv, scene.grippers.len()),
            forces: vec![0.0; scene.grippers.len()],
            objects: vec![Se3::identity(); scene.objects.len()],
            object_names: scene.objects.iter().map(|o| o.name.clone()).collect(),
            camera: CameraFrame::default(),
            next_camera_s: 0.0,
            task_max: Vec::new(),
            events_seen: 0,
            segment: 0,
            world_failure: None,
        };
        report.execution.executor = self.controller.name().to_string();
        let mut attempt = 0;
        loop {
            self.robot.hold();
            if self.stopped(&mut report, Stage::Estimation, None, "before") {
                break;
            }
            // Estimation.
            self.observer.on_stage(Stage::Estimation, attempt);
            let t0 = Instant::now();
            if attempt == 0 {
                self.look_at_the_scene();
            }
            let m = self.robot.measure();
            let estimate = self.estimator.estimate(&m, self.projector);
            report.timings.estimation_s += t0.elapsed().as_secs_f64();
            let estimate = match estimate {
                Ok(e) => e,
                Err(e) => {
                    let kind = match e {
                        ExecError::NoMatchingState { .. } => FailureKind::NoMatchingState,
                        _ => FailureKind::NoMatchingState,
                    };
                    let stopped = format!("estimation failed: {e}");
                    self.stop_run(&mut report, Stage::Estimation, kind, e.to_string(), stopped);
                    break;
                }
            };
            self.observer.on_estimate(&estimate);
            report.estimates.push(EstimateSummary {
                t_s: estimate.t_s,
                state: estimate.state.clone(),
                corrections: estimate.corrections.clone(),
            });
            push_state(&mut report, &estimate.state);
            if self.stopped(&mut report, Stage::Planning, None, "before") {
                break;
            }
            // Planning.
            self.observer.on_stage(Stage::Planning, attempt);
            let t0 = Instant::now();
            let plan = self.planner.plan(&PlanRequest {
                q_start: estimate.q.as_slice(),
                start_state: &estimate.state,
                attempt,
            });
            report.timings.planning_s += t0.elapsed().as_secs_f64();
            attempt += 1;
            let plan = match plan {
                Ok(_) | Err(_) if self.stopped(&mut report, Stage::Planning, None, "during") => {
                    break
                }
                Ok(p) => p,
                Err(f) => {
                    let reason = format!(
                        "no plan from state `{}`: {}",
                        estimate.state,
                        error_chain(&f)
                    );
                    let kind = FailureKind::PlanningFailed;
                    self.stop_run(&mut report, Stage::Planning, kind, reason.clone(), reason);
                    break;
                }
            };
            self.observer.on_plan(&plan, attempt - 1);
            // Execution.
            self.observer.on_stage(Stage::Execution, attempt - 1);
            let t0 = Instant::now();
            let outcome = self.execute(&plan, &mut lp, &mut report);
            report.timings.execution_s += t0.elapsed().as_secs_f64();
            match outcome {
                Outcome::Stop => break,
                Outcome::Completed => {
                    self.observer.on_stage(Stage::GoalCheck, attempt - 1);
                    let m = self.robot.measure();
                    match self.goal_deviation(&m) {
                        None => {
                            report.success = true;
                            break;
                        }
                        Some(reason) => {
                            let recoverable = report.replans < self.settings.max_replans;
                            self.fail(
                                &mut report,
                                Stage::GoalCheck,
                                None,
                                None,
                                FailureKind::GoalNotReached,
                                reason.clone(),
                                recoverable,
                            );
                            if !recoverable {
                                report.stopped = Some(format!("goal not reached: {reason}"));
                                break;
                            }
                        }
                    }
                }
                Outcome::Replan => {}
            }
            if report.replans >= self.settings.max_replans {
                let reason = format!("re-plan budget of {} used up", self.settings.max_replans);
                let kind = FailureKind::ReplanBudgetExhausted;
                self.stop_run(&mut report, Stage::Execution, kind, reason.clone(), reason);
                break;
            }
            report.replans += 1;
        }
        report.execution.statistics = self.controller.statistics();
        self.robot.hold();
        report.execution.world = self.robot.kind().to_string();
        report.execution.physics_step_us = self.robot.physics_step_times();
        report.simulated_time_s = self.robot.time();
        report.final_errors = self.final_errors();
        report.faults_without_effect = self.robot.faults_without_effect();
        report.timings.total_s = started.elapsed().as_secs_f64();
        self.observer.on_finish(&report);
        report
    }

    /// Whether a stop was asked; if so, records it (a failure of kind
    /// [`FailureKind::Stopped`] and the report's `stopped`: "stopped by signal at t = …", or
    /// the reason the flag was raised with).
    fn stopped(
        &mut self,
        report: &mut RunReport,
        stage: Stage,
        segment: Option<(usize, &str)>,
        when: &str,
    ) -> bool {
        if !self.stop.is_raised() {
            return false;
        }
        let t = self.robot.time();
        let during = match segment {
            Some((index, transition)) => format!("{when} segment {index} (`{transition}`)"),
            None => format!("{when} {}", format!("{stage:?}").to_lowercase()),
        };
        let reason = format!("{} at t = {t:.3} s, {during}", self.stop.reason());
        self.fail(
            report,
            stage,
            segment.map(|(i, _)| i),
            segment.map(|(_, t)| t),
            FailureKind::Stopped,
            reason.clone(),
            false,
        );
        report.stopped = Some(reason);
        true
    }

    #[allow(clippy::too_many_arguments)]
    fn fail(
        &mut self,
        report: &mut RunReport,
        stage: Stage,
        segment: Option<usize>,
        transition: Option<&str>,
        kind: FailureKind,
        reason: String,
        recovered: bool,
    ) {
        let record = FailureRecord {
            t_s: self.robot.time(),
            stage,
            segment,
            transition: transition.map(str::to_string),
            kind,
            reason,
            recovered,
        };
        self.observer.on_failure(&record);
        report.failures.push(record);
    }

    fn execute(&mut self, plan: &Plan, lp: &mut Loop, report: &mut RunReport) -> Outcome {
        self.controller.begin_plan();
        let camera_period = 1.0 / self.robot.camera_rate_hz().max(1e-3);
        for seg in &plan.segments {
            let index = lp.segment;
            lp.segment += 1;
            let duration = segment_duration(seg);
            self.robot.begin_segment(index, duration);
            if let Err(e) = self.controller.begin(index, seg, self.robot.q().as_slice()) {
                let kind = FailureKind::ControllerFailed;
                return self.stop_in_segment(report, index, seg, kind, e.to_string());
            }
            let names: Vec<String> = self.controller.task_names().to_vec();
            lp.task_max.clear();
            lp.task_max.resize(names.len(), 0.0);
            self.observer.on_segment_start(index, seg, &names);
            let controller_name = seg
                .controller
                .clone()
                .unwrap_or_else(|| seg.transition.clone());
            let t_start = self.robot.time();
            lp.world_failure = None;
            let status = loop {
                let t = self.robot.time() - t_start;
                for (g, f) in lp.forces.iter_mut().enumerate() {
                    *f = self.robot.gripper_force(g);
                }
                let camera = self.robot.time() >= lp.next_camera_s;
                if camera {
                    self.robot.camera_frame(&mut lp.camera);
                    self.estimator.observe_fixtures(&lp.camera.fixtures);
                    lp.next_camera_s = self.robot.time() + camera_period;
                }
                let input = ControlInput {
                    t_s: t,
                    q: self.robot.q().as_slice(),
                    forces: &lp.forces,
                    camera: camera.then_some(&lp.camera),
                };
                let mut status = self.controller.step(&input, &mut lp.out);
                for (m, e) in lp.task_max.iter_mut().zip(&lp.out.task_errors) {
                    *m = m.max(*e);
                }
                self.robot.step(lp.out.v.as_slice(), &lp.out.grippers);
                self.forward_events(lp, report);
                for (oi, x) in lp.objects.iter_mut().enumerate() {
                    *x = self.robot.object_pose(oi);
                }
                self.observer.on_tick(&TickRecord {
                    t_s: self.robot.time(),
                    segment: index,
                    controller: &controller_name,
                    q: self.robot.q().as_slice(),
                    task_errors: &lp.out.task_errors,
                    task_errors_by_unit: &lp.out.task_errors_by_unit,
                    task_names: &names,
                    objects: &lp.objects,
                    object_names: &lp.object_names,
                    forces: &lp.forces,
                });
                if let (ControlStatus::Running, Some((_, reason))) = (&status, &lp.world_failure) {
                    status = ControlStatus::Failed {
                        reason: reason.clone(),
                    };
                }
                if status == ControlStatus::Running && t > duration + self.settings.max_overrun_s {
                    status = ControlStatus::Failed {
                        reason: format!(
                            "segment ran {:.1} s past its planned duration",
                            t - duration
                        ),
                    };
                }
                if status != ControlStatus::Running {
                    break status;
                }
                if self.stopped(
                    report,
                    Stage::Execution,
                    Some((index, &seg.transition)),
                    "during",
                ) {
                    let status = ControlStatus::Failed {
                        reason: self.stop.reason().to_string(),
                    };
                    self.observer.on_segment_end(index, seg, &status);
                    return Outcome::Stop;
                }
            };
            report.segments_executed += 1;
            report.executed_transitions.push(seg.transition.clone());
            report.execution.segments.push(SegmentSummary {
                index,
                transition: seg.transition.clone(),
                start_s: t_start,
                end_s: self.robot.time(),
                tasks: names
                    .iter()
                    .zip(&lp.task_max)
                    .map(|(task, &max_error)| TaskErrorMax {
                        task: task.clone(),
                        max_error,
                    })
                    .collect(),
            });
            self.observer.on_segment_end(index, seg, &status);
            if let Some((FailureKind::RobotLost, reason)) = &lp.world_failure {
                // Nothing can be executed without the robot (its commands are zeroed).
                let reason = reason.clone();
                return self.stop_in_segment(report, index, seg, FailureKind::RobotLost, reason);
            }
            if let Some((kind, reason)) = lp.world_failure.take() {
                // The plan no longer describes the world: wait for it to come to rest, then
                // estimate it again.
                let more = self.hold_still(index, lp);
                let outcome = self.mismatch(report, index, seg, kind, reason);
                // What else happened while the world came to rest (e.g. the box that slipped
                // fell off the table).
                for (kind, reason) in more {
                    self.fail(
                        report,
                        Stage::Execution,
                        Some(index),
                        Some(&seg.transition),
                        kind,
                        reason,
                        false,
                    );
                }
                return outcome;
            }
            if let ControlStatus::Failed { reason } = status {
                if self.is_approach(seg) {
                    // The servo did not bring the gripper onto the handle in time: correct
                    // the gripper's calibration from its marker before re-planning.
                    let m = self.robot.measure();
                    if let Some(g) = self.approach_gripper(seg) {
                        self.calibrate(g, &m, report);
                    }
                }
                return self.mismatch(report, index, seg, FailureKind::ControllerFailed, reason);
            }
            push_state(report, &seg.to_state);
            if seg.from_state != seg.to_state {
                let m = self.robot.measure();
                if let Some(reason) = self.plan_deviation(seg, &m) {
                    return self.mismatch(report, index, seg, FailureKind::WorldMismatch, reason);
                }
                if let Some(outcome) = self.pregrasp_check(seg, index, &m, report) {
                    return outcome;
                }
            }
        }
        Outcome::Completed
    }

    /// Records an unrecoverable failure outside any segment and stops the run, saying
    /// `stopped`.
    fn stop_run(
        &mut self,
        report: &mut RunReport,
        stage: Stage,
        kind: FailureKind,
        reason: String,
        stopped: String,
    ) {
        report.stopped = Some(stopped);
        self.fail(report, stage, None, None, kind, reason, false);
    }

    /// Records an unrecoverable failure of segment `index` and stops the run there.
    fn stop_in_segment(
        &mut self,
        report: &mut RunReport,
        index: usize,
        seg: &PlanSegment,
        kind: FailureKind,
        reason: String,
    ) -> Outcome {
        report.stopped = Some(format!("segment {index} (`{}`): {reason}", seg.transition));
        let transition = Some(seg.transition.as_str());
        self.fail(
            report,
            Stage::Execution,
            Some(index),
            transition,
            kind,
            reason,
            false,
        );
        Outcome::Stop
    }

    fn mismatch(
        &mut self,
        report: &mut RunReport,
        index: usize,
        seg: &PlanSegment,
        kind: FailureKind,
        reason: String,
    ) -> Outcome {
        let recoverable = report.replans < self.settings.max_replans;
        self.fail(
            report,
            Stage::Execution,
            Some(index),
            Some(&seg.transition),
            kind,
            reason.clone(),
            recoverable,
        );
        if recoverable {
            Outcome::Replan
        } else {
            report.stopped = Some(format!(
                "segment {index} (`{}`): {reason}; re-plan budget of {} used up",
                seg.transition, self.settings.max_replans
            ));
            Outcome::Stop
        }
    }

    /// Holds the robot still (zero velocity, grippers as they are) until the objects are at
    /// rest or `settle_wait_s` has passed; the ticks are recorded as controller `hold`.
    /// Returns the failures the world reported meanwhile.
    fn hold_still(&mut self, index: usize, lp: &mut Loop) -> Vec<(FailureKind, String)> {
        let mut failures = Vec::new();
        let t_end = self.robot.time() + self.settings.settle_wait_s;
        lp.out.v.fill(0.0);
        lp.out.grippers.fill(GripperCommand::Hold);
        while !self.robot.objects_at_rest() && self.robot.time() < t_end {
            if self.stop.is_raised() {
                return failures;
            }
            self.robot.step(lp.out.v.as_slice(), &lp.out.grippers);
            let events = self.robot.events();
            for e in &events[lp.events_seen..] {
                self.observer.on_world_event(e);
                if e.kind.is_failure() {
                    failures.push(world_failure(&e.kind));
                }
            }
            lp.events_seen = events.len();
            for (oi, x) in lp.objects.iter_mut().enumerate() {
                *x = self.robot.object_pose(oi);
            }
            for (g, f) in lp.forces.iter_mut().enumerate() {
                *f = self.robot.gripper_force(g);
            }
            self.observer.on_tick(&TickRecord {
                t_s: self.robot.time(),
                segment: index,
                controller: "hold",
                q: self.robot.q().as_slice(),
                task_errors: &[],
                task_errors_by_unit: &[],
                task_names: &[],
                objects: &lp.objects,
                object_names: &lp.object_names,
                forces: &lp.forces,
            });
        }
        failures
    }

    fn forward_events(&mut self, lp: &mut Loop, report: &mut RunReport) {
        let events = self.robot.events();
        for e in &events[lp.events_seen..] {
            self.observer.on_world_event(e);
            if lp.world_failure.is_none() && e.kind.is_failure() {
                lp.world_failure = Some(world_failure(&e.kind));
            }
            if let WorldEventKind::Grasped {
                gripper,
                handle,
                error_m,
                error_rad,
            } = &e.kind
            {
                report.grasps.push(GraspRecord {
                    t_s: e.t_s,
                    gripper: gripper.clone(),
                    handle: handle.clone(),
                    error_m: *error_m,
                    error_rad: *error_rad,
                });
            }
        }
        lp.events_seen = events.len();
    }

    /// Why the measured objects are not where the plan's end of `seg` puts them, if so: an
    /// object held at the segment's end is compared in its gripper's frame (the box in the
    /// hand, wherever the hand is), the others in the world (the box on the table).
    fn plan_deviation(&mut self, seg: &PlanSegment, m: &Measurements) -> Option<String> {
        let q_end = DVector::from_column_slice(segment_end(seg)?);
        let to = state_grasps(self.estimator.graph(), &seg.to_state)?;
        let scene = self.estimator.scene().clone();
        for (oi, o) in scene.objects.iter().enumerate() {
            let planned = free_flyer_pose(q_end.as_slice(), o.idx_q, &o.base);
            let holder = to
                .iter()
                .position(|h| h.is_some_and(|h| scene.handles[h].object == oi));
            let (p, r, frame) = match holder {
                Some(g) => {
                    let x_wg = self.estimator.gripper_pose(q_end.as_slice(), g);
                    let (p, r) = pose_error(
                        &x_wg.inverse_mul(&planned),
                        &m.grippers[g].inverse_mul(&m.objects[oi]),
                    );
                    (p, r, format!("in `{}`", scene.grippers[g].name))
                }
                None => {
                    let (p, r) = pose_error(&planned, &m.objects[oi]);
                    (p, r, "in the world".to_string())
                }
            };
            if p > self.settings.check_position_m || r > self.settings.check_rotation_rad {
                return Some(format!(
                    "after `{}`, object `{}` is {:.3} m and {:.1} deg from where the plan puts it {frame} (tolerance {} m, {:.1} deg)",
                    seg.transition,
                    o.name,
                    p,
                    r.to_degrees(),
                    self.settings.check_position_m,
                    self.settings.check_rotation_rad.to_degrees()
                ));
            }
        }
        None
    }

    /// Whether `seg` brings a gripper from its pregrasp onto the handle.
    fn is_approach(&self, seg: &PlanSegment) -> bool {
        let graph = self.estimator.graph();
        let waypoint = |name: &str| graph.state_by_name(name).map(|s| graph.state(s).waypoint);
        waypoint(&seg.from_state) == Some(Some(WaypointKind::Pregrasp))
            && waypoint(&seg.to_state).is_some_and(|w| w != Some(WaypointKind::Pregrasp))
    }

    /// The gripper whose grasp `seg`'s transition changes.
    fn approach_gripper(&self, seg: &PlanSegment) -> Option<usize> {
        transition_grasp(self.estimator.graph(), &seg.transition).map(|(g, _)| g)
    }

    /// Applies the calibration correction of gripper `g` that its end-effector marker shows
    /// to the estimator, projector, planner and controller, and records it.
    /// The camera frames of `initial_look_s` of the still scene, to the estimator's
    /// fixtures (the frames are read at once: the world does not move meanwhile).
    fn look_at_the_scene(&mut self) {
        let rate = self.robot.camera_rate_hz();
        let frames = (self.settings.initial_look_s * rate).round().max(0.0) as usize;
        let mut frame = CameraFrame::default();
        for _ in 0..frames {
            self.robot.camera_frame(&mut frame);
            self.estimator.observe_fixtures(&frame.fixtures);
        }
    }

    fn calibrate(&mut self, g: usize, m: &Measurements, report: &mut RunReport) -> Se3 {
        let gripper_name = self.estimator.scene().grippers[g].name.clone();
        let correction = self.estimator.gripper_correction(m, g);
        self.estimator.apply_calibration(&gripper_name, &correction);
        self.projector.apply_calibration(&gripper_name, &correction);
        let applied = self
            .planner
            .apply_calibration(&gripper_name, &correction)
            .and_then(|()| {
                self.controller
                    .apply_calibration(&gripper_name, &correction)
            });
        if let Err(e) = applied {
            self.fail(
                report,
                Stage::Execution,
                None,
                None,
                FailureKind::CalibrationMismatch,
                error_chain(&e),
                false,
            );
        }
        report.calibrations.push(CalibrationRecord {
            t_s: self.robot.time(),
            gripper: gripper_name,
            translation: [
                correction.translation.x,
                correction.translation.y,
                correction.translation.z,
            ],
            rotation_rad: log3(&correction.rotation).norm(),
        });
        correction
    }

    /// At a pregrasp waypoint: when the measured gripper-handle relative pose is further from
    /// the planned one than the approach servo can absorb, correct the calibration and
    /// re-plan.
    fn pregrasp_check(
        &mut self,
        seg: &PlanSegment,
        index: usize,
        m: &Measurements,
        report: &mut RunReport,
    ) -> Option<Outcome> {
        let graph = self.estimator.graph();
        let to = graph.state(graph.state_by_name(&seg.to_state)?);
        if to.waypoint != Some(WaypointKind::Pregrasp) {
            return None;
        }
        let (g, h) = transition_grasp(graph, &seg.transition)?;
        let q_end = DVector::from_column_slice(segment_end(seg)?);
        let scene = self.estimator.scene();
        let handle = scene.handles[h].clone();
        let object = scene.objects[handle.object].clone();
        let x_wg_plan = self.estimator.gripper_pose(q_end.as_slice(), g);
        let x_wh_plan = object.pose(q_end.as_slice()) * handle.x_oh;
        let planned = x_wg_plan.inverse_mul(&x_wh_plan);
        let measured = m.grippers[g].inverse_mul(&(m.objects[handle.object] * handle.x_oh));
        let deviation = (planned.translation - measured.translation).norm();
        if deviation <= self.settings.pregrasp_capture_m {
            return None;
        }
        let gripper_name = self.estimator.scene().grippers[g].name.clone();
        let correction = self.calibrate(g, m, report);
        let reason = format!(
            "at pregrasp, `{gripper_name}` is {deviation:.4} m from where the model puts it relative to `{}` (more than the {} m the approach servo absorbs): applied a calibration correction of {:.4} m",
            handle.name,
            self.settings.pregrasp_capture_m,
            correction.translation.norm()
        );
        Some(self.mismatch(report, index, seg, FailureKind::CalibrationMismatch, reason))
    }

    fn goal_deviation(&mut self, m: &Measurements) -> Option<String> {
        let scene = self.estimator.scene();
        for &(oi, goal) in &self.goal.objects {
            let (p, r) = pose_error(&goal, &m.objects[oi]);
            if p > self.settings.goal_position_m || r > self.settings.goal_rotation_rad {
                return Some(format!(
                    "object `{}` measured {:.4} m and {:.2} deg from its goal (tolerance {} m, {:.1} deg)",
                    scene.objects[oi].name,
                    p,
                    r.to_degrees(),
                    self.settings.goal_position_m,
                    self.settings.goal_rotation_rad.to_degrees()
                ));
            }
        }
        None
    }

    fn final_errors(&self) -> Vec<ObjectPoseError> {
        self.goal
            .objects
            .iter()
            .map(|&(oi, goal)| {
                let (p, r) = pose_error(&goal, &self.robot.object_pose(oi));
                ObjectPoseError {
                    object: self.robot.scene().objects[oi].name.clone(),
                    position_m: p,
                    rotation_deg: r.to_degrees(),
                }
            })
            .collect()
    }
}

/// The failure kind and reason of a world event that is a failure.
fn world_failure(kind: &WorldEventKind) -> (FailureKind, String) {
    match kind {
        WorldEventKind::Slipped { object, gripper } => (
            FailureKind::ObjectDropped,
            format!("object `{object}` slipped out of `{gripper}`"),
        ),
        WorldEventKind::Fell { object } => (
            FailureKind::ObjectFell,
            format!("object `{object}` fell off its support"),
        ),
        WorldEventKind::Tipped { object, tilt_rad } => (
            FailureKind::ObjectTipped,
            format!(
                "object `{object}` tipped over after release ({:.0} deg)",
                tilt_rad.to_degrees()
            ),
        ),
        WorldEventKind::Disturbed { object, moved_m } => (
            FailureKind::ObjectDisturbed,
            format!("object `{object}` was moved {moved_m:.3} m by an unplanned contact"),
        ),
        WorldEventKind::RobotContact { depth_m } => (
            FailureKind::RobotContact,
            format!(
                "a robot link penetrates the environment by {:.1} mm",
                depth_m * 1e3
            ),
        ),
        WorldEventKind::RobotLost { silent_s, reason } => (
            FailureKind::RobotLost,
            format!("the robot stopped answering ({reason}; nothing heard for {silent_s:.3} s): commands zeroed"),
        ),
        other => (FailureKind::WorldMismatch, format!("{other:?}")),
    }
}

fn push_state(report: &mut RunReport, state: &str) {
    if report.visited_states.last().map(String::as_str) != Some(state) {
        report.visited_states.push(state.to_string());
    }
}

/// (position error (m), rotation angle (rad)) between two poses.
pub fn pose_error(a: &Se3, b: &Se3) -> (f64, f64) {
    (
        (a.translation - b.translation).norm(),
        log3(&(a.rotation.transpose() * b.rotation)).norm(),
    )
}
