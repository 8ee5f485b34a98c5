//! [`Controller`]: a runnable stack of tasks — references, end conditions, joint limits and
//! velocity continuity around the [`HierarchicalSolver`].
//!
//! One tick ([`Controller::step`]): update every task's reference (from the planned path at
//! `t`, held from the segment start, or a finger closing/opening at a speed); run forward
//! kinematics at `q`; write each level's Jacobian and desired velocity
//! `ė* = −λ e + feed-forward`; bound the velocity by the joint limits
//! ([`super::set_joint_limit_bounds`]); solve; blend with the velocity the previous
//! controller was sending; evaluate the end conditions.
//!
//! **Velocity continuity.** When a controller starts ([`Controller::start`]) it receives the
//! velocity `q̇_prev` the previous one sent last. For `blend_window_s` seconds it sends
//! `α q̇_new + (1 − α) q̇_prev` with `α` rising linearly from 0 to 1, so the commanded velocity
//! has no jump at a switch; the blend is then clipped to the current velocity bounds, so the
//! joint limits hold during the window too. With a window of 0 the new stack acts at once.
//!
//! **End conditions** (from the artifact, [`EndCondition`]): `PathEnd` is met when the
//! reference path is finished and the task's error norm is under its threshold — or, for a
//! posture tracking the path, once it has settled where the levels above hold it — and times
//! out `timeout_s` after the path end; `Contact` / `ContactBreak` are met, and latched, when
//! the contact force of the task's gripper (given by the simulation in [`References`]) rises
//! above / falls below the threshold (time out `timeout_s` after the start). A controller
//! that closes a gripper is done at contact; otherwise when its contacts are broken, the path
//! is finished and every `PathEnd` task is met. `Persistent` tasks never block.
//!
//! **Phases of a segment.** A closing finger waits until the path is finished and every
//! `MeasuredPath` task with a `PathEnd` condition is met (approach, then close); while a
//! contact-break task has not broken its contact, [`Controller::holds_path`] asks the caller
//! to hold the reference at the path's start (open, then retreat).
//!
//! **Held objects and fixed coordinates.** Coordinates the stack does not actuate are fixed at
//! zero velocity ([`Controller::set_fixed_coordinates`]); an object a gripper holds enters the
//! task Jacobians through the gripper ([`Attachment`]).
//!
//! Conventions: time in s, velocities in the tangent space (nv), forces in N. Nothing in
//! [`Controller::step`] allocates.

use nalgebra::{DVector, Vector3, Vector6};

use crate::artifact::EndCondition;
use crate::math::Se3;
use crate::model::{forward_kinematics, frame_placement, Data, FrameId, Model};

use super::attachment::Attachments;

mod end_conditions;
use super::tasks::ErrorUnit;
use super::{
    set_joint_limit_bounds, Attachment, ControlError, HierarchicalSolver, SolveReport,
    StackProblem, StackSolverSettings, SupportPolygon, Task, TaskOutput,
};

/// Where a task's reference comes from, each tick.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ReferenceSource {
    /// The planned path: the task's value and velocity at the reference configuration and
    /// velocity of [`References`].
    PlannedPath,
    /// The planned path, as [`Self::PlannedPath`], for a task whose current value is
    /// measured: the caller writes the measured poses into the configuration it passes (a
    /// visual servo). A finger closing in the same controller waits until every such task
    /// with a `PathEnd` condition is met.
    MeasuredPath,
    /// The task's value at the start of the segment, held.
    SegmentStart,
    /// Whatever was set on the task before the controller started (fixed placement).
    Fixed,
    /// Finger joints moving at `speed` (units/s) toward their lower (`closing`) or upper limit
    /// until the contact event of gripper `gripper` (index in [`Controller::grippers`]).
    Finger {
        /// Gripper index.
        gripper: usize,
        /// Toward the lower limit when closing (the convention of this runtime), upper when
        /// opening.
        closing: bool,
        /// Finger speed (rad/s or m/s).
        speed: f64,
    },
    /// A translation-along-axis task driven to a fixed displacement (m) from its start.
    Displacement {
        /// Target displacement (m).
        target_m: f64,
    },
}

/// What a gripper's fingers are doing under a controller (see [`Controller::finger_phase`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FingerPhase {
    /// A closing task waits for the path to end (and its servo tasks to converge).
    WaitingToClose,
    /// Closing until contact.
    Closing,
    /// Closed on contact: the grip is held.
    Contact,
    /// Opening until the contact breaks.
    Opening,
    /// Open: the contact broke.
    Released,
}

impl ReferenceSource {
    /// Whether the reference is sampled from the planned path (planned or measured).
    pub fn follows_path(&self) -> bool {
        matches!(
            self,
            ReferenceSource::PlannedPath | ReferenceSource::MeasuredPath
        )
    }
}

/// One task of a controller with its gain, end condition and reference source.
#[derive(Clone, Debug)]
pub struct StackTask {
    /// Name, unique in the controller.
    pub name: String,
    /// What it regulates.
    pub task: Task,
    /// Gain λ (1/s).
    pub gain_per_s: f64,
    /// When it is done.
    pub end: EndCondition,
    /// Where its reference comes from.
    pub reference: ReferenceSource,
}

/// What the supervisor feeds a controller each tick.
#[derive(Clone, Copy, Debug)]
pub struct References<'a> {
    /// Planned configuration at the current time (nq).
    pub configuration: &'a [f64],
    /// Planned velocity at the current time (nv).
    pub velocity: &'a [f64],
    /// Whether the reference path of the segment is finished (its time elapsed).
    pub path_finished: bool,
    /// Contact force measured at each gripper of [`Controller::grippers`] (N).
    pub contact_forces_n: &'a [f64],
}

/// Settings of a controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerSettings {
    /// Numerical settings of the hierarchical solver.
    pub solver: StackSolverSettings,
    /// Fraction of the distance to a position limit one step may cover, `(0, 1]`.
    pub limit_fraction: f64,
    /// Velocity blending window at a switch (s). Default 0.05 s.
    pub blend_window_s: f64,
    /// Half length (x) and half width (y) of a foot sole around its frame (m), for the support
    /// polygon of centre-of-mass tasks. Default Talos-like (0.1, 0.065).
    pub foot_half_extents_m: [f64; 2],
    /// Margin kept inside the support polygon (m). Default 0.02.
    pub support_margin_m: f64,
    /// Window over which a posture task that tracks the planned path is found settled after
    /// the path end (s): its error decayed at less than half its gain over the window, the
    /// levels above holding it (e.g. a servo corrected from measurements). Default 0.1 s.
    pub settle_window_s: f64,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        ControllerSettings {
            solver: StackSolverSettings::default(),
            limit_fraction: 0.5,
            blend_window_s: 0.05,
            foot_half_extents_m: [0.1, 0.065],
            support_margin_m: 0.02,
            settle_window_s: 0.1,
        }
    }
}

/// The state of a controller after a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerStatus {
    /// Still executing.
    Running,
    /// Every end condition is met: switch to the next controller.
    Done,
    /// Task `task` (index in [`Controller::tasks`]) timed out.
    TimedOut {
        /// Index of the task.
        task: usize,
    },
}

/// What one tick did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Status after the tick.
    pub status: ControllerStatus,
    /// What the solver's bound handling did.
    pub solve: SolveReport,
    /// Blend factor applied (1 = the new stack alone).
    pub blend: f64,
}

#[derive(Clone, Copy, Debug, Default)]
struct TaskState {
    error_norm: f64,
    /// The norm of the rows in each unit of [`ErrorUnit::ALL`]; NaN for a unit without rows.
    error_norm_by_unit: [f64; 2],
    latched: bool,
    /// A `PathEnd` condition holds at the last tick.
    met: bool,
    /// Posture settling: the error at the start of the current window, and that start (s).
    window_error: f64,
    window_start: Option<f64>,
    settled: bool,
}

/// A runnable stack of tasks (see the module documentation).
#[derive(Clone, Debug)]
pub struct Controller {
    name: String,
    levels: Vec<Vec<StackTask>>,
    states: Vec<TaskState>,
    grippers: Vec<String>,
    foot_frames: Vec<Vec<FrameId>>,
    settings: ControllerSettings,
    solver: HierarchicalSolver,
    problem: StackProblem,
    data_ref: Data,
    qdot_new: DVector<f64>,
    qdot_prev: DVector<f64>,
    started: bool,
    t_start: f64,
    t_path_end: Option<f64>,
    recorded: Option<(usize, Se3)>,
    record_frames: Vec<Option<(FrameId, FrameId)>>,
    error_buf: Vec<f64>,
    /// Per task (stack order), the unit of each error row.
    row_units: Vec<Vec<ErrorUnit>>,
    ff_buf: Vec<f64>,
    attachments: Attachments,
    fixed: Vec<bool>,
    closing_allowed: bool,
    frame_offsets: Vec<(FrameId, Se3)>,
}

impl Controller {
    /// A controller over `levels` (highest priority first) for `model`.
    ///
    /// `foot_frames[k]` lists, for the k-th centre-of-mass task met in stack order, the foot
    /// frames whose soles make its support polygon (may be empty: no saturation);
    /// `record_frames[k]`, for the k-th task, the (gripper, object) frames whose relative
    /// placement is recorded when its contact breaks.
    pub fn new(
        name: &str,
        levels: Vec<Vec<StackTask>>,
        grippers: Vec<String>,
        foot_frames: Vec<Vec<FrameId>>,
        record_frames: Vec<Option<(FrameId, FrameId)>>,
        model: &Model,
        settings: ControllerSettings,
    ) -> Result<Self, ControlError> {
        let n_tasks: usize = levels.iter().map(Vec::len).sum();
        if n_tasks == 0 {
            return Err(ControlError::EmptyStack {
                controller: name.to_owned(),
            });
        }
        for t in levels.iter().flatten() {
            if !(t.gain_per_s.is_finite() && t.gain_per_s >= 0.0) {
                return Err(ControlError::InvalidGain {
                    task: t.name.clone(),
                    gain_per_s: t.gain_per_s,
                });
            }
        }
        let dims: Vec<usize> = levels
            .iter()
            .map(|l| l.iter().map(|t| t.task.dim()).sum())
            .collect();
        let nv = model.nv();
        let max_dim = levels
            .iter()
            .flatten()
            .map(|t| t.task.dim())
            .max()
            .unwrap_or(0);
        let mut record_frames = record_frames;
        record_frames.resize(n_tasks, None);
        let row_units = levels
            .iter()
            .flatten()
            .map(|t| t.task.row_units(model))
            .collect();
        Ok(Controller {
            name: name.to_owned(),
            states: vec![TaskState::default(); n_tasks],
            levels,
            grippers,
            foot_frames,
            settings,
            solver: HierarchicalSolver::new(&dims, nv, settings.solver),
            problem: StackProblem::new(&dims, nv),
            data_ref: Data::new(model),
            qdot_new: DVector::zeros(nv),
            qdot_prev: DVector::zeros(nv),
            started: false,
            t_start: 0.0,
            t_path_end: None,
            recorded: None,
            record_frames,
            error_buf: vec![0.0; max_dim],
            row_units,
            ff_buf: vec![0.0; max_dim],
            attachments: Attachments::new(nv, 4),
            fixed: vec![false; nv],
            closing_allowed: false,
            frame_offsets: Vec::with_capacity(4),
        })
    }

    /// Holds the velocity coordinates where `fixed` is true (nv) at zero: the coordinates
    /// this stack does not actuate (objects, environment bodies, fingers a gripper drives).
    pub fn set_fixed_coordinates(&mut self, fixed: &[bool]) -> Result<(), ControlError> {
        check_len("fixed coordinates", fixed.len(), self.fixed.len())?;
        self.fixed.copy_from_slice(fixed);
        self.solver.set_fixed_coordinates(fixed)
    }

    /// The objects held rigidly by a frame from now on (see [`Attachment`]); their
    /// coordinates should be fixed. An object held by a frame of another attached object
    /// comes after it in the list. Allocates only past four attachments.
    pub fn set_attachments(&mut self, attachments: &[Attachment]) {
        self.attachments.set(attachments);
    }

    /// The attachments in use.
    pub fn attachments(&self) -> &[Attachment] {
        self.attachments.list()
    }

    /// Places frame `frame` at `offset` after its model frame in the current value of every
    /// relative-pose task that involves it (a calibration offset measured by the camera; see
    /// [`super::RelativePoseTask`]). Planned references keep the model frame.
    pub fn set_frame_offset(&mut self, frame: FrameId, offset: Se3) {
        match self.frame_offsets.iter_mut().find(|(f, _)| *f == frame) {
            Some(entry) => entry.1 = offset,
            None => self.frame_offsets.push((frame, offset)),
        }
        let offsets = &self.frame_offsets;
        let of = |f: Option<FrameId>| {
            f.and_then(|f| offsets.iter().find(|(g, _)| *g == f))
                .map_or(Se3::identity(), |e| e.1)
        };
        for task in self.levels.iter_mut().flatten() {
            if let Task::RelativePose(t) = &mut task.task {
                if t.frame() == frame || t.relative_to() == Some(frame) {
                    t.set_offsets(of(Some(t.frame())), of(t.relative_to()));
                }
            }
        }
    }

    /// Whether the reference path is held at its start: a contact-break task has not broken
    /// its contact yet (a release opens the gripper before the motion).
    pub fn holds_path(&self) -> bool {
        self.tasks()
            .zip(&self.states)
            .any(|(t, s)| matches!(t.end, EndCondition::ContactBreak { .. }) && !s.latched)
    }

    /// What the fingers of gripper `gripper` (index in [`Self::grippers`]) are doing.
    pub fn finger_phase(&self, gripper: usize) -> Option<FingerPhase> {
        self.tasks()
            .zip(&self.states)
            .find_map(|(t, s)| match t.reference {
                ReferenceSource::Finger {
                    gripper: g,
                    closing,
                    ..
                } if g == gripper => Some(match (closing, s.latched) {
                    (true, true) => FingerPhase::Contact,
                    (true, false) if self.closing_allowed => FingerPhase::Closing,
                    (true, false) => FingerPhase::WaitingToClose,
                    (false, false) => FingerPhase::Opening,
                    (false, true) => FingerPhase::Released,
                }),
                _ => None,
            })
    }

    /// Controller name (the transition it executes).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The grippers whose contact forces [`References::contact_forces_n`] lists, in order.
    pub fn grippers(&self) -> &[String] {
        &self.grippers
    }

    /// The tasks, in stack order (level by level).
    pub fn tasks(&self) -> impl Iterator<Item = &StackTask> {
        self.levels.iter().flatten()
    }

    /// The levels of tasks, highest priority first.
    pub fn levels(&self) -> &[Vec<StackTask>] {
        &self.levels
    }

    /// Mutable access to the levels (e.g. to set `Fixed` references before starting).
    pub fn levels_mut(&mut self) -> &mut [Vec<StackTask>] {
        &mut self.levels
    }

    /// The error norm of each task at the last tick, in stack order.
    pub fn error_norms(&self) -> impl Iterator<Item = f64> + '_ {
        self.states.iter().map(|s| s.error_norm)
    }

    /// Per task, the norms of its error rows in metres and in radians
    /// ([`ErrorUnit::ALL`] order); NaN for a unit the task has no row in.
    pub fn error_norms_by_unit(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.states.iter().map(|s| s.error_norm_by_unit)
    }

    /// The solver (ranks, null-space dimensions of the last tick).
    pub fn solver(&self) -> &HierarchicalSolver {
        &self.solver
    }

    /// The placement recorded at a contact break: (task index, `X_GO` = object in gripper).
    pub fn recorded_placement(&self) -> Option<(usize, Se3)> {
        self.recorded
    }

    /// Starts the controller at `q` and time `t` (s), taking over from a previous controller
    /// that was sending `previous_qdot` (nv; zeros when starting from rest).
    pub fn start(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        t: f64,
        previous_qdot: &[f64],
    ) -> Result<(), ControlError> {
        check_len("q", q.len(), model.nq())?;
        check_len("previous qdot", previous_qdot.len(), model.nv())?;
        self.qdot_prev.as_mut_slice().copy_from_slice(previous_qdot);
        self.begin(model, data, q, t)
    }

    /// Segment-start state: support polygons, held references, finger and axis origins.
    fn begin(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        t: f64,
    ) -> Result<(), ControlError> {
        self.t_start = t;
        self.t_path_end = None;
        self.recorded = None;
        for s in &mut self.states {
            *s = TaskState::default();
        }
        forward_kinematics(model, data, q);
        let mut com_index = 0;
        for task in self.levels.iter_mut().flatten() {
            match &mut task.task {
                Task::CenterOfMass(t) => {
                    let feet = self.foot_frames.get(com_index).cloned().unwrap_or_default();
                    com_index += 1;
                    if !feet.is_empty() {
                        let [hx, hy] = self.settings.foot_half_extents_m;
                        let mut pts = Vec::with_capacity(4 * feet.len());
                        for f in feet {
                            let x = frame_placement(model, data, f);
                            for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
                                let p = x.act_point(&Vector3::new(sx * hx, sy * hy, 0.0));
                                pts.push([p.x, p.y]);
                            }
                        }
                        let poly =
                            SupportPolygon::from_points(&pts, self.settings.support_margin_m)
                                .ok_or_else(|| ControlError::DegenerateSupport {
                                    task: task.name.clone(),
                                })?;
                        t.set_support(Some(poly));
                    }
                    if task.reference == ReferenceSource::SegmentStart {
                        let c = t.compute(model, data, q);
                        t.set_reference(c, Vector3::zeros());
                        forward_kinematics(model, data, q);
                    }
                }
                Task::RelativePose(t) => {
                    if task.reference == ReferenceSource::SegmentStart {
                        let x = t.current_placement(model, data);
                        t.set_reference(x, Vector6::zeros());
                    }
                }
                Task::Posture(t) => match task.reference {
                    ReferenceSource::SegmentStart | ReferenceSource::Finger { .. } => {
                        let (r, v) = t.reference_mut();
                        r.as_mut_slice().copy_from_slice(q);
                        v.fill(0.0);
                    }
                    _ => {}
                },
                Task::TranslationAlongAxis(t) => {
                    // Origin: the frame's position at the start (displacement 0 there).
                    let pos = t.frame_position(model, data);
                    t.set_origin(pos);
                    if let ReferenceSource::Displacement { .. } | ReferenceSource::SegmentStart =
                        task.reference
                    {
                        t.set_reference(0.0, 0.0);
                    }
                }
            }
        }
        self.started = true;
        Ok(())
    }

    /// One control tick at configuration `q` (nq) and time `t` (s) with time step `dt` (s);
    /// writes the velocity to send into `qdot` (nv). Starts the controller from rest if
    /// [`Self::start`] was not called.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        t: f64,
        references: &References<'_>,
        dt: f64,
        qdot: &mut DVector<f64>,
    ) -> Result<StepReport, ControlError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(ControlError::InvalidTimeStep { dt_s: dt });
        }
        check_len("q", q.len(), model.nq())?;
        check_len("qdot", qdot.len(), model.nv())?;
        check_len(
            "reference configuration",
            references.configuration.len(),
            model.nq(),
        )?;
        check_len("reference velocity", references.velocity.len(), model.nv())?;
        check_len(
            "contact forces",
            references.contact_forces_n.len(),
            self.grippers.len(),
        )?;
        if !self.started {
            self.qdot_prev.fill(0.0);
            self.begin(model, data, q, t)?;
        }
        if references.path_finished && self.t_path_end.is_none() {
            self.t_path_end = Some(t);
        }
        self.update_references(model, references, dt)?;
        forward_kinematics(model, data, q);
        self.attachments.update(model, data);
        let mut index = 0;
        let (error_buf, ff_buf) = (&mut self.error_buf, &mut self.ff_buf);
        for (level, rows) in self.levels.iter_mut().zip(self.problem.levels.iter_mut()) {
            let mut row = 0;
            for task in level.iter_mut() {
                let dim = task.task.dim();
                let mut out = TaskOutput {
                    error: &mut error_buf[..dim],
                    jacobian: rows.jacobian.rows_mut(row, dim),
                    feedforward: &mut ff_buf[..dim],
                };
                task.task.evaluate(model, data, q, &mut out);
                let mut norm2 = 0.0;
                let mut by_unit = [f64::NAN; 2];
                for k in 0..dim {
                    norm2 += error_buf[k] * error_buf[k];
                    rows.desired[row + k] = -task.gain_per_s * error_buf[k] + ff_buf[k];
                    let u = self.row_units[index][k] as usize;
                    by_unit[u] = if by_unit[u].is_nan() { 0.0 } else { by_unit[u] }
                        + error_buf[k] * error_buf[k];
                }
                self.states[index].error_norm = norm2.sqrt();
                self.states[index].error_norm_by_unit = by_unit.map(f64::sqrt);
                row += dim;
                index += 1;
            }
            let m = rows.jacobian.nrows();
            self.attachments.fold(rows.jacobian.as_mut_slice(), m);
        }
        set_joint_limit_bounds(
            model,
            q,
            dt,
            self.settings.limit_fraction,
            &mut self.problem.bounds,
        )?;
        let solve = self.solver.solve(&self.problem, &mut self.qdot_new)?;
        let blend = if self.settings.blend_window_s > 0.0 {
            ((t - self.t_start) / self.settings.blend_window_s).clamp(0.0, 1.0)
        } else {
            1.0
        };
        for i in 0..qdot.len() {
            let v = blend * self.qdot_new[i] + (1.0 - blend) * self.qdot_prev[i];
            qdot[i] = if self.fixed[i] {
                0.0
            } else {
                v.clamp(self.problem.bounds.lower[i], self.problem.bounds.upper[i])
            };
        }
        let status = self.end_status(model, data, t, references);
        Ok(StepReport {
            status,
            solve,
            blend,
        })
    }

    fn update_references(
        &mut self,
        model: &Model,
        references: &References<'_>,
        dt: f64,
    ) -> Result<(), ControlError> {
        let needs_path = self
            .levels
            .iter()
            .flatten()
            .any(|t| t.reference.follows_path());
        if needs_path {
            forward_kinematics(model, &mut self.data_ref, references.configuration);
        }
        let q_ref = references.configuration;
        let v_ref = references.velocity;
        for (index, task) in self.levels.iter_mut().flatten().enumerate() {
            let latched = self.states[index].latched;
            match (&mut task.task, &task.reference) {
                (Task::RelativePose(t), r) if r.follows_path() => {
                    let x = t.placement(model, &mut self.data_ref);
                    let nu = t.relative_velocity(model, &mut self.data_ref, v_ref);
                    t.set_reference(x, nu);
                }
                (Task::CenterOfMass(t), r) if r.follows_path() => {
                    // `data_ref` holds the kinematics at `q_ref` (`needs_path`).
                    let c = t.compute_from_placements(model, &mut self.data_ref);
                    let cd = t.velocity(v_ref);
                    t.set_reference(c, cd);
                }
                (Task::Posture(t), r) if r.follows_path() => {
                    t.set_reference(q_ref, v_ref);
                }
                (Task::TranslationAlongAxis(t), r) if r.follows_path() => {
                    let s = t.displacement(model, &mut self.data_ref);
                    let rate = t.rate(model, &mut self.data_ref, v_ref);
                    t.set_reference(s, rate);
                }
                (Task::TranslationAlongAxis(t), ReferenceSource::Displacement { target_m }) => {
                    t.set_reference(*target_m, 0.0);
                }
                (Task::Posture(t), ReferenceSource::Finger { closing, speed, .. }) => {
                    let rows_len = t.dim();
                    for k in 0..rows_len {
                        let r = t.rows()[k];
                        let joint = model
                            .joints()
                            .iter()
                            .find(|j| j.idx_v == r && j.nv == 1 && j.mimic.is_none());
                        let Some(joint) = joint else { continue };
                        let iq = joint.idx_q;
                        let (lo, hi) = (model.lower_limits()[iq], model.upper_limits()[iq]);
                        let (reference, velocity) = t.reference_mut();
                        if latched || (*closing && !self.closing_allowed) {
                            velocity[r] = 0.0;
                            continue;
                        }
                        let dir = if *closing { -1.0 } else { 1.0 };
                        let target = if *closing { lo } else { hi };
                        let next = reference[iq] + dir * speed.abs() * dt;
                        let reached = if *closing {
                            next <= target
                        } else {
                            next >= target
                        };
                        if reached && target.is_finite() {
                            reference[iq] = target;
                            velocity[r] = 0.0;
                        } else {
                            reference[iq] = next;
                            velocity[r] = dir * speed.abs();
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }
}

fn check_len(what: &'static str, found: usize, expected: usize) -> Result<(), ControlError> {
    if found == expected {
        Ok(())
    } else {
        Err(ControlError::VectorSize {
            what,
            found,
            expected,
        })
    }
}
