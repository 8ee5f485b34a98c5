//! [`SimWorld`]: the simulation the supervisor executes in. (Longer than most files: the
//! world's state, its two step functions and the grasp events it raises share that state.)
//!
//! The robot follows the commanded joint velocities exactly (the paper's kinematic
//! Stack-of-Tasks: integrated on the configuration manifold, free-flyers included, at `dt`,
//! 1 kHz by default). Objects are not actuated. A gripper grasps when it closes on one of
//! its handles with the gripper frame within tolerance of the handle frame (that is the
//! contact event a gripper-close task waits for).
//!
//! Two worlds: the *physical* one (with a [`PhysicsScene`], the default of `agimus run`)
//! simulates the objects' rigid-body dynamics: a grasp is a fixed joint with a break force,
//! a released object falls and settles on whatever face physics gives, robot links push
//! objects; [`ObjectMonitor`] turns what the dynamics does into events (settled, fell,
//! tipped, disturbed). The *kinematic* one attaches a grasped object rigidly and, on
//! release, snaps it onto the support polygon below it (within [`RestingTolerances`]) or
//! drops it to the floor.
//!
//! A gripper's closure is a number in [0, 1] (0 open, 1 closed) moved by a
//! [`GripperCommand`]; finger joints, when the gripper has some, follow it linearly from
//! their upper (open) to their lower (closed) limit (the runtime's convention: closing moves
//! fingers toward the lower limit). Closing on a handle stops the fingers
//! at `contact_closure`; further closing squeezes, and the grip force grows with the squeeze
//! up to `max_force_n`.
//!
//! Faults ([`FaultSet`]): a calibration offset makes every gripper's true frame
//! `X_WG_true = X_WG_model(q) · C_g` with `C_g` a seeded translation of the given norm;
//! `slip:<k>` drops whatever is held halfway through executed segment k (physically: the
//! grasps' break force falls below the object's weight); `miss-grasp:<k>` makes the fingers
//! close on nothing during segment k.
//!
//! Conventions: SI units; poses `X_WF`; quaternions (x, y, z, w); time in seconds.

use nalgebra::{DVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::object_monitor::{MonitorSettings, ObjectMonitor};
use super::run_monitor::TickHistogram;
use super::TickTimes;

mod physical;
use super::{
    grasp_error, rest_on_support, set_free_flyer_pose, ExecError, Fault, FaultSet, KinematicsPort,
    PhysicsScene, RestingPlace, RestingTolerances, Scene,
};
use crate::geometry::ConvexPolygon;
use crate::math::Se3;

/// What a gripper's fingers are told to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GripperCommand {
    /// Keep the closure.
    Hold,
    /// Close at `speed` (closure units per second).
    Close {
        /// Closure rate (1/s).
        speed: f64,
    },
    /// Open at `speed` (closure units per second).
    Open {
        /// Opening rate (1/s).
        speed: f64,
    },
}

/// Parameters of the simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldSettings {
    /// Integration step (s).
    pub dt_s: f64,
    /// Largest gripper-handle position error for a grasp to take (m).
    pub grasp_position_tolerance_m: f64,
    /// Largest gripper-handle rotation error for a grasp to take (rad).
    pub grasp_rotation_tolerance_rad: f64,
    /// Closure at which the fingers touch a handle.
    pub contact_closure: f64,
    /// Grip force per unit of squeeze (N).
    pub stiffness_n: f64,
    /// Largest grip force (N).
    pub max_force_n: f64,
    /// Settling tolerances of released objects.
    pub settle: RestingTolerances,
    /// Height of the floor a falling object ends on (m).
    pub floor_z_m: f64,
    /// What the physical world calls settled, tipped and disturbed.
    pub monitor: MonitorSettings,
}

impl Default for WorldSettings {
    fn default() -> Self {
        WorldSettings {
            dt_s: 1e-3,
            grasp_position_tolerance_m: 0.01,
            grasp_rotation_tolerance_rad: 0.1,
            contact_closure: 0.6,
            stiffness_n: 400.0,
            max_force_n: 40.0,
            settle: RestingTolerances::default(),
            floor_z_m: 0.0,
            monitor: MonitorSettings::default(),
        }
    }
}

/// Where an object is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ObjectStatus {
    /// Resting on support `support` with face `face`.
    Resting {
        /// Support index in [`Scene::supports`].
        support: usize,
        /// Face index in the object's faces.
        face: usize,
    },
    /// Held by gripper `gripper` (index in [`Scene::grippers`]), following it.
    Held {
        /// Gripper index.
        gripper: usize,
    },
    /// Fell to the floor.
    Fallen,
    /// Neither held nor on a support, and not falling (an object with no face).
    Floating,
    /// Falling, sliding or tumbling (physical world only).
    Moving,
}

/// Something that happened in the world.
#[derive(Clone, Debug, PartialEq)]
pub enum WorldEventKind {
    /// A gripper closed on a handle.
    Grasped {
        /// Gripper name.
        gripper: String,
        /// Handle name.
        handle: String,
        /// Distance of the true gripper frame from the handle frame at closure (m).
        error_m: f64,
        /// Angle between them (rad).
        error_rad: f64,
    },
    /// A gripper opened and let go of a handle.
    Released {
        /// Gripper name.
        gripper: String,
        /// Handle name.
        handle: String,
    },
    /// An object slipped out of a hand (fault).
    Slipped {
        /// Object name.
        object: String,
        /// Gripper name.
        gripper: String,
    },
    /// A gripper closed completely on nothing.
    ClosedOnNothing {
        /// Gripper name.
        gripper: String,
    },
    /// A released object settled on a support.
    Settled {
        /// Object name.
        object: String,
        /// The face it rests on.
        face: String,
        /// Support name.
        support: String,
        /// Drop (m).
        drop_m: f64,
    },
    /// A released object fell to the floor.
    Fell {
        /// Object name.
        object: String,
    },
    /// A released object came to rest turned over (its up direction moved by more than the
    /// monitor's tip angle since it left the hand).
    Tipped {
        /// Object name.
        object: String,
        /// Angle between its up direction at release and at rest (rad).
        tilt_rad: f64,
    },
    /// A resting object was moved by an unplanned contact.
    Disturbed {
        /// Object name.
        object: String,
        /// How far it moved from where it rested (m).
        moved_m: f64,
    },
    /// A robot link penetrates the environment.
    RobotContact {
        /// Deepest penetration (m).
        depth_m: f64,
    },
    /// The robot stopped answering: no joint states for `silent_s`, or its node left. Every
    /// later command is a zero velocity; the run ends.
    RobotLost {
        /// How long nothing was heard from it (s).
        silent_s: f64,
        /// What was seen.
        reason: String,
    },
}

impl WorldEventKind {
    /// Whether the event is a failure the supervisor must react to at once (the plan no
    /// longer describes the world).
    pub fn is_failure(&self) -> bool {
        matches!(
            self,
            WorldEventKind::Slipped { .. }
                | WorldEventKind::Fell { .. }
                | WorldEventKind::Tipped { .. }
                | WorldEventKind::Disturbed { .. }
                | WorldEventKind::RobotContact { .. }
                | WorldEventKind::RobotLost { .. }
        )
    }
}

/// A timestamped world event.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldEvent {
    /// Simulated time (s).
    pub t_s: f64,
    /// What happened.
    pub kind: WorldEventKind,
}

#[derive(Clone, Debug)]
struct GripperSim {
    closure: f64,
    squeeze: f64,
    holding: Option<usize>,
    closed_on_nothing: bool,
}

#[derive(Clone, Debug)]
struct ObjectSim {
    status: ObjectStatus,
    /// Pose of the object in the true frame of the gripper holding it.
    x_go: Se3,
}

/// The simulated world: the true configuration and contact state.
pub struct SimWorld {
    physics: Option<PhysicsScene>,
    physics_times: Option<TickHistogram>,
    monitors: Vec<ObjectMonitor>,
    broken: Vec<(usize, usize)>,
    robot_contact_reported: bool,
    kin: Box<dyn KinematicsPort>,
    scene: Scene,
    settings: WorldSettings,
    faults: FaultSet,
    q: DVector<f64>,
    q_next: DVector<f64>,
    dv: DVector<f64>,
    passive_v: Vec<usize>,
    t: f64,
    calibration: Vec<Se3>,
    grippers: Vec<GripperSim>,
    objects: Vec<ObjectSim>,
    supports: Vec<ConvexPolygon>,
    segment: Option<(usize, f64, f64)>,
    slipped: bool,
    events: Vec<WorldEvent>,
    /// Per fault of `faults`, whether it acted (calibration, noise and bias always do; a
    /// slip when its segment held something, a missed grasp when its segment closed a
    /// gripper).
    fault_acted: Vec<bool>,
}

impl SimWorld {
    /// A world at configuration `q0`; objects are settled onto the support under them (or
    /// fall). `seed` draws the calibration offsets.
    pub fn new(
        kin: Box<dyn KinematicsPort>,
        scene: Scene,
        q0: &[f64],
        settings: WorldSettings,
        faults: FaultSet,
        seed: u64,
    ) -> Result<SimWorld, ExecError> {
        Self::new_holding(kin, scene, q0, settings, faults, seed, &[])
    }

    /// [`SimWorld::new`], with the grippers of `held` (scene gripper, scene handle indices;
    /// pairs outside the scene are ignored) closed on their handles from the start,
    /// squeezing at full force, their objects held where `q0` puts them (a start on a grasp
    /// state); the other objects are settled.
    pub fn new_holding(
        kin: Box<dyn KinematicsPort>,
        scene: Scene,
        q0: &[f64],
        settings: WorldSettings,
        faults: FaultSet,
        seed: u64,
        held: &[(usize, usize)],
    ) -> Result<SimWorld, ExecError> {
        let nq = kin.layout().nq();
        let nv = kin.layout().nv();
        if q0.len() != nq {
            return Err(ExecError::DimensionMismatch {
                what: "initial configuration",
                got: q0.len(),
                expected: nq,
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xca11_b2a7);
        let offset = faults.calibration_m();
        let calibration = scene
            .grippers
            .iter()
            .map(|_| Se3::from_translation(random_unit(&mut rng) * offset))
            .collect();
        let mut passive_v = Vec::new();
        for idx_q in scene
            .objects
            .iter()
            .map(|o| o.idx_q)
            .chain(scene.fixtures.iter().map(|f| f.idx_q))
        {
            if let Some(slot) = kin.layout().slot_at_q(idx_q) {
                passive_v.extend(slot.idx_v..slot.idx_v + slot.space.nv());
            }
        }
        let grippers = scene
            .grippers
            .iter()
            .map(|_| GripperSim {
                closure: 0.0,
                squeeze: 0.0,
                holding: None,
                closed_on_nothing: false,
            })
            .collect();
        let objects = scene
            .objects
            .iter()
            .map(|_| ObjectSim {
                status: ObjectStatus::Floating,
                x_go: Se3::identity(),
            })
            .collect();
        let fault_acted = faults
            .faults
            .iter()
            .map(|f| !matches!(f, Fault::Slip { .. } | Fault::MissGrasp { .. }))
            .collect();
        let monitors = vec![ObjectMonitor::default(); scene.objects.len()];
        let mut world = SimWorld {
            physics: None,
            physics_times: None,
            monitors,
            broken: Vec::new(),
            robot_contact_reported: false,
            kin,
            scene,
            settings,
            faults,
            q: DVector::from_column_slice(q0),
            q_next: DVector::zeros(nq),
            dv: DVector::zeros(nv),
            passive_v,
            t: 0.0,
            calibration,
            grippers,
            objects,
            supports: Vec::new(),
            segment: None,
            slipped: false,
            events: Vec::new(),
            fault_acted,
        };
        let (grippers, handles) = (world.grippers.len(), world.scene.handles.len());
        for &(gi, hi) in held.iter().filter(|(g, h)| *g < grippers && *h < handles) {
            let g = &mut world.grippers[gi];
            g.holding = Some(hi);
            g.closure = world.settings.contact_closure;
            g.squeeze = world.settings.max_force_n / world.settings.stiffness_n;
            let oi = world.scene.handles[hi].object;
            if !matches!(world.objects[oi].status, ObjectStatus::Held { .. }) {
                let x_wg = world.gripper_pose(gi);
                let x_wo = world.object_pose(oi);
                world.objects[oi].status = ObjectStatus::Held { gripper: gi };
                world.objects[oi].x_go = x_wg.inverse_mul(&x_wo);
            }
        }
        world.write_fingers();
        for oi in 0..world.objects.len() {
            if !matches!(world.objects[oi].status, ObjectStatus::Held { .. }) {
                world.settle_object(oi);
            }
        }
        world.events.clear();
        Ok(world)
    }

    /// This world with rigid-body dynamics (built on [`SimWorld::q`], the objects settled).
    pub fn with_physics(mut self, physics: PhysicsScene) -> SimWorld {
        let q = self.q.clone();
        for (oi, m) in self.monitors.iter_mut().enumerate() {
            m.rested_at(self.scene.objects[oi].pose(q.as_slice()));
        }
        self.physics = Some(physics);
        for gi in 0..self.grippers.len() {
            if let (Some(hi), Some(p)) = (self.grippers[gi].holding, self.physics.as_mut()) {
                p.attach(gi, self.scene.handles[hi].object);
            }
        }
        self.physics_times = Some(TickHistogram::new());
        self
    }

    /// Wall time of the dynamics steps so far (physical world only).
    pub fn physics_step_times(&self) -> Option<TickTimes> {
        self.physics_times.as_ref().and_then(TickHistogram::times)
    }

    /// Puts object `oi` at `x_wo`, let go of by every gripper: in the physical world it
    /// falls, slides or settles from there; in the kinematic one it is settled by the rule.
    pub fn drop_object(&mut self, oi: usize, x_wo: &Se3) {
        for gi in 0..self.grippers.len() {
            if self.grippers[gi]
                .holding
                .is_some_and(|h| self.scene.handles[h].object == oi)
            {
                self.grippers[gi].holding = None;
            }
        }
        let obj = &self.scene.objects[oi];
        set_free_flyer_pose(self.q.as_mut_slice(), obj.idx_q, &obj.base, x_wo);
        match self.physics.as_mut() {
            Some(p) => {
                p.set_object_pose(oi, x_wo);
                self.objects[oi].status = ObjectStatus::Moving;
                self.monitors[oi].left_place(x_wo);
            }
            None => self.settle_object(oi),
        }
    }

    /// Whether objects follow rigid-body dynamics.
    pub fn is_physical(&self) -> bool {
        self.physics.is_some()
    }

    /// Whether every object is held or at rest (always true in the kinematic world).
    pub fn objects_at_rest(&self) -> bool {
        self.objects
            .iter()
            .all(|o| !matches!(o.status, ObjectStatus::Moving))
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The settings.
    pub fn settings(&self) -> &WorldSettings {
        &self.settings
    }

    /// The faults.
    pub fn faults(&self) -> &FaultSet {
        &self.faults
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The true configuration.
    pub fn q(&self) -> &DVector<f64> {
        &self.q
    }

    /// Moves the free-flyer at `idx_q` (a robot's floating base; `base` its root joint's
    /// placement) to `x_wb`: what a robot node does with a base that is not actuated but
    /// carried by its legs.
    pub fn place_free_flyer(&mut self, idx_q: usize, base: &Se3, x_wb: &Se3) {
        set_free_flyer_pose(self.q.as_mut_slice(), idx_q, base, x_wb);
    }

    /// The kinematics the world runs on (the true robot).
    pub fn kinematics(&mut self) -> &mut dyn KinematicsPort {
        self.kin.as_mut()
    }

    /// The events so far.
    pub fn events(&self) -> &[WorldEvent] {
        &self.events
    }

    /// The status of object `oi`.
    pub fn object_status(&self, oi: usize) -> ObjectStatus {
        self.objects[oi].status
    }

    /// The true pose of object `oi`, `X_WO`.
    pub fn object_pose(&self, oi: usize) -> Se3 {
        self.scene.objects[oi].pose(self.q.as_slice())
    }

    /// The true pose of fixture `fi` (an environment free-flyer).
    pub fn fixture_pose(&self, fi: usize) -> Se3 {
        let f = &self.scene.fixtures[fi];
        super::free_flyer_pose(self.q.as_slice(), f.idx_q, &f.base)
    }

    /// The calibration offset of gripper `gi`: `X_WG_true = X_WG_model · C_g`.
    pub fn calibration_offset(&self, gi: usize) -> Se3 {
        self.calibration[gi]
    }

    /// The true pose of gripper `gi`'s frame.
    pub fn gripper_pose(&mut self, gi: usize) -> Se3 {
        let g = &self.scene.grippers[gi];
        g.frame.placement(self.kin.as_mut(), self.q.as_slice()) * self.calibration[gi]
    }

    /// Gripper `gi`'s closure in [0, 1].
    pub fn gripper_closure(&self, gi: usize) -> f64 {
        self.grippers[gi].closure
    }

    /// Gripper `gi`'s grip force (N): what its force sensor reads.
    pub fn gripper_force(&self, gi: usize) -> f64 {
        let g = &self.grippers[gi];
        if g.holding.is_some() {
            (self.settings.stiffness_n * g.squeeze).min(self.settings.max_force_n)
        } else {
            0.0
        }
    }

    /// The handle gripper `gi` holds, if any.
    pub fn held_handle(&self, gi: usize) -> Option<usize> {
        self.grippers[gi].holding
    }

    /// Tells the world that executed segment `index` starts now and lasts about
    /// `duration_s` (used to time segment faults).
    pub fn begin_segment(&mut self, index: usize, duration_s: f64) {
        self.segment = Some((index, self.t, duration_s.max(2.0 * self.settings.dt_s)));
        self.slipped = false;
        self.robot_contact_reported = false;
    }

    /// Advances by one step: robot velocity `v` (length nv, tangent coordinates; the
    /// objects' and fixtures' entries are ignored) and one command per gripper.
    pub fn step(&mut self, v: &[f64], commands: &[GripperCommand]) {
        let dt = self.settings.dt_s;
        for (d, x) in self.dv.iter_mut().zip(v) {
            *d = x * dt;
        }
        for &i in &self.passive_v {
            self.dv[i] = 0.0;
        }
        self.kin.layout().integrate(
            self.q.as_slice(),
            self.dv.as_slice(),
            self.q_next.as_mut_slice(),
        );
        std::mem::swap(&mut self.q, &mut self.q_next);
        self.t += dt;
        for gi in 0..self.grippers.len() {
            let command = commands.get(gi).copied().unwrap_or(GripperCommand::Hold);
            self.step_gripper(gi, command);
        }
        self.maybe_slip();
        self.write_fingers();
        if self.physics.is_some() {
            self.step_physics();
        } else {
            self.follow_grippers();
        }
    }

    fn segment_index(&self) -> Option<usize> {
        self.segment.map(|s| s.0)
    }

    fn step_gripper(&mut self, gi: usize, command: GripperCommand) {
        let dt = self.settings.dt_s;
        let contact = self.settings.contact_closure;
        match command {
            GripperCommand::Hold => {}
            GripperCommand::Close { speed } => {
                let step = speed.abs() * dt;
                if self.grippers[gi].holding.is_some() {
                    // Squeezing stops where the grip force reaches its limit.
                    let full = self.settings.max_force_n / self.settings.stiffness_n;
                    self.grippers[gi].squeeze = (self.grippers[gi].squeeze + step).min(full);
                    return;
                }
                let before = self.grippers[gi].closure;
                let after = (before + step).min(1.0);
                if before < contact && after >= contact {
                    if let Some(hi) = self.handle_in_reach(gi) {
                        self.grasp(gi, hi);
                        self.grippers[gi].closure = contact;
                        return;
                    }
                }
                self.grippers[gi].closure = after;
                if after >= 1.0 && !self.grippers[gi].closed_on_nothing {
                    self.grippers[gi].closed_on_nothing = true;
                    self.push(WorldEventKind::ClosedOnNothing {
                        gripper: self.scene.grippers[gi].name.clone(),
                    });
                }
            }
            GripperCommand::Open { speed } => {
                let mut step = speed.abs() * dt;
                let g = &mut self.grippers[gi];
                g.closed_on_nothing = false;
                if g.holding.is_some() {
                    let used = step.min(g.squeeze);
                    g.squeeze -= used;
                    step -= used;
                    if step <= 0.0 {
                        return;
                    }
                    g.closure -= step;
                    self.release(gi, false);
                } else {
                    g.closure = (g.closure - step).max(0.0);
                }
            }
        }
    }

    /// The handle (not already held by this gripper) whose frame is within tolerance of
    /// gripper `gi`'s true frame.
    fn handle_in_reach(&mut self, gi: usize) -> Option<usize> {
        if let Some(k) = self
            .segment_index()
            .filter(|&k| self.faults.misses_grasp_at(k))
        {
            self.mark_acted(|f| matches!(f, Fault::MissGrasp { segment } if *segment == k));
            return None;
        }
        let x_wg = self.gripper_pose(gi);
        let mut best: Option<(usize, f64)> = None;
        for (hi, h) in self.scene.handles.iter().enumerate() {
            if self.objects[h.object].status == ObjectStatus::Fallen {
                continue;
            }
            if self.grippers.iter().any(|g| g.holding == Some(hi)) {
                continue;
            }
            let x_wh = self.scene.objects[h.object].pose(self.q.as_slice()) * h.x_oh;
            let (p, r) = grasp_error(&x_wg, &x_wh, &h.mask);
            if p <= self.settings.grasp_position_tolerance_m
                && r <= self.settings.grasp_rotation_tolerance_rad
                && best.is_none_or(|(_, e)| p < e)
            {
                best = Some((hi, p));
            }
        }
        best.map(|b| b.0)
    }

    fn grasp(&mut self, gi: usize, hi: usize) {
        let oi = self.scene.handles[hi].object;
        let h = &self.scene.handles[hi];
        let x_wh = self.scene.objects[oi].pose(self.q.as_slice()) * h.x_oh;
        let mask = h.mask;
        let (error_m, error_rad) = grasp_error(&self.gripper_pose(gi), &x_wh, &mask);
        self.grippers[gi].holding = Some(hi);
        self.grippers[gi].squeeze = 0.0;
        if !matches!(self.objects[oi].status, ObjectStatus::Held { .. }) {
            let x_wg = self.gripper_pose(gi);
            let x_wo = self.object_pose(oi);
            self.objects[oi].status = ObjectStatus::Held { gripper: gi };
            self.objects[oi].x_go = x_wg.inverse_mul(&x_wo);
        }
        if let Some(p) = self.physics.as_mut() {
            p.attach(gi, oi);
        }
        self.push(WorldEventKind::Grasped {
            gripper: self.scene.grippers[gi].name.clone(),
            handle: self.scene.handles[hi].name.clone(),
            error_m,
            error_rad,
        });
    }

    /// Lets go of what gripper `gi` holds (`slipped`: without opening).
    fn release(&mut self, gi: usize, slipped: bool) {
        let Some(hi) = self.grippers[gi].holding.take() else {
            return;
        };
        self.grippers[gi].squeeze = 0.0;
        if let Some(p) = self.physics.as_mut() {
            p.detach(gi);
        }
        let oi = self.scene.handles[hi].object;
        let kind = if slipped {
            WorldEventKind::Slipped {
                object: self.scene.objects[oi].name.clone(),
                gripper: self.scene.grippers[gi].name.clone(),
            }
        } else {
            WorldEventKind::Released {
                gripper: self.scene.grippers[gi].name.clone(),
                handle: self.scene.handles[hi].name.clone(),
            }
        };
        self.push(kind);
        if self.objects[oi].status != (ObjectStatus::Held { gripper: gi }) {
            return;
        }
        // Another gripper still holding the object takes it over.
        let other = (0..self.grippers.len()).find(|&g| {
            self.grippers[g]
                .holding
                .is_some_and(|h| self.scene.handles[h].object == oi)
        });
        match other {
            Some(g2) => {
                let x_wg = self.gripper_pose(g2);
                let x_wo = self.object_pose(oi);
                self.objects[oi].status = ObjectStatus::Held { gripper: g2 };
                self.objects[oi].x_go = x_wg.inverse_mul(&x_wo);
            }
            None if self.physics.is_some() => {
                let x_wo = self.object_pose(oi);
                self.objects[oi].status = ObjectStatus::Moving;
                self.monitors[oi].left_place(&x_wo);
            }
            None => self.settle_object(oi),
        }
    }

    fn maybe_slip(&mut self) {
        let Some((k, start, duration)) = self.segment else {
            return;
        };
        if self.slipped || !self.faults.slips_at(k) || self.t - start < 0.5 * duration {
            return;
        }
        self.slipped = true;
        let mut released = false;
        if let Some(p) = self.physics.as_mut() {
            // The grasps now break under the object's weight: it falls in the next steps.
            p.weaken_grasps();
            released = self.grippers.iter().any(|g| g.holding.is_some());
        } else {
            for gi in 0..self.grippers.len() {
                if self.grippers[gi].holding.is_some() {
                    self.release(gi, true);
                    released = true;
                }
            }
        }
        if released {
            self.mark_acted(|f| matches!(f, Fault::Slip { segment } if *segment == k));
        }
    }

    fn mark_acted(&mut self, which: impl Fn(&Fault) -> bool) {
        for (f, acted) in self.faults.faults.iter().zip(&mut self.fault_acted) {
            if which(f) {
                *acted = true;
            }
        }
    }

    /// The injected faults that have not acted so far (e.g. `slip:K` on a segment that held
    /// nothing, `miss-grasp:K` on one that closed no gripper), written as on the command line.
    pub fn faults_without_effect(&self) -> Vec<String> {
        self.faults
            .faults
            .iter()
            .zip(&self.fault_acted)
            .filter(|(_, &acted)| !acted)
            .map(|(f, _)| f.to_string())
            .collect()
    }

    /// Where object `oi`, at `x_wo`, rests on the supports as they are now, within
    /// `tolerances`.
    fn resting_place(
        &mut self,
        oi: usize,
        x_wo: &Se3,
        tolerances: &RestingTolerances,
    ) -> Option<RestingPlace> {
        let mut supports = std::mem::take(&mut self.supports);
        self.scene
            .world_supports(self.kin.as_mut(), self.q.as_slice(), &mut supports);
        let faces = &self.scene.objects[oi].faces;
        let result = rest_on_support(x_wo, faces, &supports, tolerances);
        self.supports = supports;
        result
    }

    fn settle_object(&mut self, oi: usize) {
        let x_wo = self.object_pose(oi);
        let settle = self.settings.settle;
        let result = self.resting_place(oi, &x_wo, &settle);
        let obj = &self.scene.objects[oi];
        match result {
            Some(s) => {
                set_free_flyer_pose(self.q.as_mut_slice(), obj.idx_q, &obj.base, &s.pose);
                self.objects[oi].status = ObjectStatus::Resting {
                    support: s.support,
                    face: s.face,
                };
                let kind = WorldEventKind::Settled {
                    object: obj.name.clone(),
                    face: obj.face_names[s.face].clone(),
                    support: self.scene.supports[s.support].name.clone(),
                    drop_m: s.drop_m,
                };
                self.push(kind);
            }
            None if obj.faces.is_empty() => {
                self.objects[oi].status = ObjectStatus::Floating;
            }
            None => {
                let mut fallen = x_wo;
                fallen.translation.z = self.settings.floor_z_m;
                set_free_flyer_pose(self.q.as_mut_slice(), obj.idx_q, &obj.base, &fallen);
                self.objects[oi].status = ObjectStatus::Fallen;
                let kind = WorldEventKind::Fell {
                    object: obj.name.clone(),
                };
                self.push(kind);
            }
        }
    }

    /// Places every held object in its gripper. An object held by a gripper on another
    /// object (a sphere on a cylinder's magnet) follows its carrier as the pass before placed
    /// it: one pass, and one more per such link, places a chain of any depth.
    fn follow_grippers(&mut self) {
        let links = (self.objects.iter())
            .filter(|o| {
                matches!(o.status, ObjectStatus::Held { gripper }
                    if self.scene.grippers[gripper].object.is_some())
            })
            .count();
        for _ in 0..=links {
            for oi in 0..self.objects.len() {
                if let ObjectStatus::Held { gripper } = self.objects[oi].status {
                    let x_wo = self.gripper_pose(gripper) * self.objects[oi].x_go;
                    let obj = &self.scene.objects[oi];
                    set_free_flyer_pose(self.q.as_mut_slice(), obj.idx_q, &obj.base, &x_wo);
                }
            }
        }
    }

    fn write_fingers(&mut self) {
        for (g, sim) in self.scene.grippers.iter().zip(&self.grippers) {
            for f in &g.fingers {
                self.q[f.idx_q] = f.upper + sim.closure * (f.lower - f.upper);
            }
        }
    }

    fn push(&mut self, kind: WorldEventKind) {
        self.events.push(WorldEvent { t_s: self.t, kind });
    }
}

/// A uniformly distributed unit vector.
pub(crate) fn random_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}
