//! [`PhysicsScene`]: the rigid-body dynamics of the simulated world (rapier3d-f64).
//!
//! Bodies: every movable object (a free-flyer root joint) is a *dynamic* body with the mass,
//! centre of mass and inertia of its URDF `<inertial>` (a link without one gets
//! [`PhysicsSettings::default_density_kg_m3`] over its collision volume); the robots' links and
//! the environment bodies that have coordinates (the Talos table) are *kinematic* bodies moved
//! every step to the configuration the controller integrates, so they push what they touch;
//! the rest of the environment is *fixed*, and a floor plane at [`PhysicsSettings::floor_z_m`]
//! stops what falls. Shapes are the planner's ([`GeometryModel`]: the same parry shapes, the
//! same mesh mode), friction and restitution per object ([`BodyMaterial`]), gravity on −z.
//!
//! A grasp is the grip's compliance: a stiff spring-damper from the object (its centre of
//! mass and orientation) to where the hand holds it, at natural frequency
//! [`PhysicsSettings::grasp_frequency_rad_s`] for the object's own mass and inertia (the
//! object sags by g/ω² in the hand, 0.25 mm at 200 rad/s), with a *break force*: a load
//! beyond it makes the object slide in the grip (the spring's force stays at the break
//! force), and once it has slid [`PhysicsSettings::max_slide_m`] it is out of the hand (it
//! slipped). A hand pressing a held object into the table thus meets a bounded force and
//! slides along it, as a real grip, instead of a rigid joint's fight with the contact.
//! An object held by n grips gets 1/n of the coupling from each: the sum keeps the designed
//! frequency (two full couplings double the damping rate, at the explicit integrator's
//! stability limit for the rotation: the object spins up).
//! Contacts between an object and a gripper's *hand* (the link carrying the gripper frame and
//! the links below it: fingers) are off while that gripper holds it or is in the approach
//! zone of one of its handles (the grasp's own business: fingers closing around a handle),
//! and stay off after the hand leaves the zone until it no longer overlaps the object (a
//! hand the planner let pass through a handle's surroundings separates, it does not fling
//! the object); every other robot link, and every hand elsewhere, pushes objects.
//!
//! Determinism: one 1 ms step, sequential solver (no `parallel` feature), bodies and
//! colliders inserted in model order: the same inputs give bit-identical trajectories on one
//! build and platform. Cross-platform identity would need rapier's `enhanced-determinism`,
//! which also changes parry's arithmetic for the planner; it is not enabled.
//!
//! Conventions: SI units; the body of a link is placed at its joint frame (`X_WJ`); poses
//! of objects are those of their root joint frame, as `free_flyer_pose` reads them.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::prelude::{
    ActiveCollisionTypes, ColliderBuilder, ColliderHandle, Group, InteractionGroups,
    InteractionTestMode, MassProperties, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
    SharedShape,
};

use super::{ExecError, Scene};
use crate::geometry::{shape_pose_from_se3, GeometryModel, ShapePose};
use crate::math::Se3;
use crate::model::{forward_kinematics, BodyId, Data, JointId, Model};

/// Interaction groups: robots, environment, objects, floor.
const ROBOT: Group = Group::GROUP_1;
const ENVIRONMENT: Group = Group::GROUP_2;
const OBJECT: Group = Group::GROUP_3;
const FLOOR: Group = Group::GROUP_4;
/// Grippers whose hands have a group of their own (the groups left after the four above).
const HAND_GROUPS: usize = 28;
/// The hand of gripper `g` (the first [`HAND_GROUPS`] grippers; the others' hands are plain
/// robot links).
fn hand(g: usize) -> Group {
    if g < HAND_GROUPS {
        Group::from_bits_truncate(Group::GROUP_5.bits() << g)
    } else {
        ROBOT
    }
}
/// Every robot group (links and hands).
fn robot_groups() -> Group {
    Group::ALL - ENVIRONMENT - OBJECT - FLOOR
}

/// Physical parameters of an object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMaterial {
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Restitution (0: no bounce).
    pub restitution: f64,
    /// Linear force at which a grasp of the object breaks (N); `None`: the default,
    /// [`PhysicsSettings::break_force_weights`] times the object's weight.
    pub grasp_break_force_n: Option<f64>,
}

impl Default for BodyMaterial {
    fn default() -> Self {
        BodyMaterial {
            friction: 0.6,
            restitution: 0.0,
            grasp_break_force_n: None,
        }
    }
}

/// Parameters of the dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicsSettings {
    /// Gravity along −z (m/s²).
    pub gravity_mps2: f64,
    /// Height of the floor plane (m); `None`: under everything, at the lowest point of the
    /// robots' and the environment's geometry at the start (a table's underside when the
    /// arm stands on it, the soles of a humanoid).
    pub floor_z_m: Option<f64>,
    /// Density of an object link without `<inertial>` (kg/m³).
    pub default_density_kg_m3: f64,
    /// Default break force of a grasp, in multiples of the object's weight.
    pub break_force_weights: f64,
    /// Break force during a `slip` fault, in multiples of the object's weight (< 1: the
    /// object falls).
    pub slip_break_force_weights: f64,
    /// Distance from a handle within which a gripper is approaching it (m), added to the
    /// handle's and gripper's clearance.
    pub approach_zone_m: f64,
    /// Natural frequency of the grasp coupling (rad/s; stable for ω·dt < 2).
    pub grasp_frequency_rad_s: f64,
    /// Natural frequency of the grasp's rotation coupling (rad/s; stable for ω·dt < 2 on
    /// every axis, the torque being the object's inertia times the angular acceleration):
    /// stiffer than the translation, since a grip holds an object's orientation firmly.
    pub grasp_rotation_frequency_rad_s: f64,
    /// How far an object slides in an overloaded grip before it leaves it (m).
    pub max_slide_m: f64,
    /// Friction and restitution of the environment and the robots.
    pub environment: BodyMaterial,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            gravity_mps2: 9.81,
            floor_z_m: None,
            default_density_kg_m3: 500.0,
            break_force_weights: 20.0,
            slip_break_force_weights: 0.3,
            approach_zone_m: 0.03,
            grasp_frequency_rad_s: 200.0,
            max_slide_m: 0.02,
            grasp_rotation_frequency_rad_s: 500.0,
            environment: BodyMaterial::default(),
        }
    }
}

/// A kinematic link body (robot link, environment body with coordinates).
struct KinematicLink {
    joint: JointId,
    body: RigidBodyHandle,
}

/// A dynamic object body.
struct ObjectBody {
    body: RigidBodyHandle,
    mass_kg: f64,
    /// Centre of mass in the object frame (m).
    com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, object-frame axes (kg·m²).
    inertia: Matrix3<f64>,
    colliders: Vec<ColliderHandle>,
    weight_n: f64,
    break_force_n: f64,
    /// The hands whose contacts with the object are off.
    hands_off: Group,
    idx_q: usize,
    base: Se3,
}

/// A grasp: the object held at `x_ho` in the hand's (link body) frame.
struct GraspJoint {
    x_ho: Se3,
    object: usize,
    break_force_n: f64,
    /// How far the object has slid in the grip (m).
    slid_m: f64,
    /// The hand's pose at the previous step (for the target's velocity).
    last_target: Option<Se3>,
}

/// A gripper, as the dynamics sees it.
struct GripperBody {
    joint: Option<JointId>,
    /// `X_JG`: the gripper frame in its parent joint frame.
    x_jg: Se3,
    clearance_m: f64,
    grasp: Option<GraspJoint>,
}

/// The rapier world of a system: see the module doc.
pub struct PhysicsScene {
    model: Arc<Model>,
    data: Data,
    world: PhysicsWorld,
    links: Vec<KinematicLink>,
    objects: Vec<ObjectBody>,
    grippers: Vec<GripperBody>,
    /// Handles: (object, `X_OH`, clearance).
    handles: Vec<(usize, Se3, f64)>,
    settings: PhysicsSettings,
    /// Per object, the hands approaching or holding it (scratch of the contact rule).
    approached: Vec<Group>,
    /// Per object, how many grips hold it (scratch of the step).
    holders: Vec<u32>,
    /// Per gripper, the colliders of its hand.
    hand_colliders: Vec<Vec<ColliderHandle>>,
}

impl PhysicsScene {
    /// The dynamics of `scene` on `model` with the planner's `geometry`, at configuration
    /// `q`; `materials` has one entry per scene object.
    pub fn build(
        model: Arc<Model>,
        geometry: &GeometryModel,
        scene: &Scene,
        q: &[f64],
        materials: &[BodyMaterial],
        settings: PhysicsSettings,
    ) -> Result<PhysicsScene, ExecError> {
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, q);
        let mut world = PhysicsWorld::new();
        world.gravity = rapier3d_f64::math::Vector::new(0.0, 0.0, -settings.gravity_mps2);
        world.integration_parameters.dt = 1e-3;
        let object_of_body = |b: BodyId| {
            let name = &model.body(b).name;
            scene.objects.iter().position(|o| &o.name == name)
        };
        // Object bodies.
        let mut objects = Vec::with_capacity(scene.objects.len());
        for (oi, o) in scene.objects.iter().enumerate() {
            let body_id = model
                .body_id(&o.name)
                .ok_or_else(|| ExecError::UnknownFrame {
                    frame: o.name.clone(),
                    needed_by: "the physical world".into(),
                })?;
            let root = model
                .body(body_id)
                .root_joint
                .ok_or_else(|| ExecError::NotFreeFlyer {
                    body: o.name.clone(),
                    role: "an object",
                })?;
            let inertia = &model.joint(root).inertia;
            let x_wj = data.joint_placements[root.index()];
            let mut builder = RigidBodyBuilder::dynamic().pose(pose(&x_wj));
            let material = materials.get(oi).copied().unwrap_or_default();
            let has_inertia = inertia.mass > 0.0;
            if has_inertia {
                builder = builder.additional_mass_properties(mass_properties(
                    inertia.mass,
                    &inertia.com,
                    &inertia.rotational,
                ));
            }
            let body = world.insert_body(builder);
            let density = if has_inertia {
                0.0
            } else {
                settings.default_density_kg_m3
            };
            let mut colliders = Vec::new();
            let mut props = MassProperties::default();
            for g in geometry.objects() {
                if g.body != body_id {
                    continue;
                }
                if g.parent_joint != Some(root) {
                    return Err(ExecError::ArticulatedObject {
                        object: o.name.clone(),
                        geometry: g.name.clone(),
                    });
                }
                let c = ColliderBuilder::new(SharedShape::clone(&g.shape.shape))
                    .position(g.X_JS)
                    .density(density)
                    .friction(material.friction)
                    .restitution(material.restitution)
                    .collision_groups(groups(OBJECT, Group::ALL));
                colliders.push(world.insert_collider(c, Some(body)));
                if !has_inertia {
                    props += g.shape.shape.mass_properties(density).transform_by(&g.X_JS);
                }
            }
            let (mass, com, rotational) = if has_inertia {
                (inertia.mass, inertia.com, inertia.rotational)
            } else {
                let c = props.local_com;
                let i = props.reconstruct_inertia_matrix();
                let cols = i.to_cols_array();
                (
                    props.mass(),
                    Vector3::new(c.x, c.y, c.z),
                    Matrix3::from_column_slice(&cols),
                )
            };
            let weight_n = mass * settings.gravity_mps2;
            let break_force_n = material
                .grasp_break_force_n
                .unwrap_or(settings.break_force_weights * weight_n);
            objects.push(ObjectBody {
                body,
                mass_kg: mass,
                com,
                inertia: rotational,
                colliders,
                weight_n,
                break_force_n,
                hands_off: Group::empty(),
                idx_q: o.idx_q,
                base: o.base,
            });
        }
        // Robot links and environment bodies.
        let env = settings.environment;
        let fixed = world.insert_body(RigidBodyBuilder::fixed());
        let mut links: Vec<KinematicLink> = Vec::new();
        let robots: Vec<&str> = scene
            .grippers
            .iter()
            .map(|g| g.name.split('/').next().unwrap_or(""))
            .collect();
        // The joint carrying each gripper frame: a link is in that gripper's hand when this
        // joint is its joint or one of its ancestors.
        let gripper_joints: Vec<Option<JointId>> = scene
            .grippers
            .iter()
            .map(|g| {
                model
                    .frame(crate::model::FrameId::new(g.frame.frame))
                    .parent_joint
            })
            .collect();
        let hand_of = |mut j: Option<JointId>| {
            while let Some(jj) = j {
                if let Some(g) = gripper_joints.iter().position(|&gj| gj == Some(jj)) {
                    return Some(g);
                }
                j = geometry.joint_parent(jj);
            }
            None
        };
        let mut hand_colliders = vec![Vec::new(); scene.grippers.len()];
        for g in geometry.objects() {
            if object_of_body(g.body).is_some() {
                continue;
            }
            let is_robot = robots.contains(&model.body(g.body).name.as_str());
            let in_hand = is_robot.then(|| hand_of(g.parent_joint)).flatten();
            let (member, filter) = if is_robot {
                (in_hand.map_or(ROBOT, hand), OBJECT | ENVIRONMENT)
            } else {
                (ENVIRONMENT, OBJECT | robot_groups())
            };
            let parent = match g.parent_joint {
                None => fixed,
                Some(j) => match links.iter().find(|l| l.joint == j) {
                    Some(l) => l.body,
                    None => {
                        let x_wj = data.joint_placements[j.index()];
                        let body = world.insert_body(
                            RigidBodyBuilder::kinematic_position_based().pose(pose(&x_wj)),
                        );
                        links.push(KinematicLink { joint: j, body });
                        body
                    }
                },
            };
            let c = ColliderBuilder::new(SharedShape::clone(&g.shape.shape))
                .position(g.X_JS)
                .friction(env.friction)
                .restitution(env.restitution)
                .collision_groups(groups(member, filter))
                .active_collision_types(
                    ActiveCollisionTypes::default()
                        | ActiveCollisionTypes::KINEMATIC_FIXED
                        | ActiveCollisionTypes::KINEMATIC_KINEMATIC,
                );
            let c = world.insert_collider(c, Some(parent));
            if let Some(h) = in_hand {
                hand_colliders[h].push(c);
            }
        }
        let floor_z = settings.floor_z_m.unwrap_or_else(|| {
            let lowest = geometry
                .objects()
                .iter()
                .filter(|g| object_of_body(g.body).is_none())
                .map(|g| {
                    let x_ws = match g.parent_joint {
                        Some(j) => pose(&data.joint_placements[j.index()]) * g.X_JS,
                        None => g.X_JS,
                    };
                    g.shape.shape.compute_aabb(&x_ws).mins.z
                })
                .fold(f64::INFINITY, f64::min);
            if lowest.is_finite() {
                lowest
            } else {
                0.0
            }
        });
        let floor = ColliderBuilder::halfspace(nalgebra::Unit::new_unchecked(
            rapier3d_f64::math::Vector::Z,
        ))
        .translation(rapier3d_f64::math::Vector::new(0.0, 0.0, floor_z))
        .friction(env.friction)
        .restitution(env.restitution)
        .collision_groups(groups(FLOOR, OBJECT));
        world.insert_collider(floor, Some(fixed));
        // Grippers.
        let grippers = scene
            .grippers
            .iter()
            .map(|g| {
                let frame = model.frame(crate::model::FrameId::new(g.frame.frame));
                let joint = frame.parent_joint;
                GripperBody {
                    joint,
                    x_jg: frame.placement * g.frame.offset,
                    clearance_m: 0.0,
                    grasp: None,
                }
            })
            .collect();
        let handles = scene
            .handles
            .iter()
            .map(|h| (h.object, h.x_oh, 0.0))
            .collect();
        let approached = vec![Group::empty(); objects.len()];
        let holders = vec![0; objects.len()];
        Ok(PhysicsScene {
            model,
            data,
            world,
            links,
            objects,
            grippers,
            handles,
            settings,
            approached,
            holders,
            hand_colliders,
        })
    }

    /// Sets the approach clearances: gripper `g`'s and handle `h`'s (m).
    pub fn set_clearances(&mut self, grippers: &[f64], handles: &[f64]) {
        for (g, c) in self.grippers.iter_mut().zip(grippers) {
            g.clearance_m = *c;
        }
        for (h, c) in self.handles.iter_mut().zip(handles) {
            h.2 = *c;
        }
    }

    /// The settings.
    pub fn settings(&self) -> &PhysicsSettings {
        &self.settings
    }

    /// Advances by `dt_s`: the kinematic bodies are moved to `q` (the robots' new
    /// configuration), the dynamics stepped, and the objects' free-flyer coordinates of `q`
    /// overwritten with their new poses. Returns the objects whose grasp broke this step,
    /// as (gripper, object).
    pub fn step(&mut self, q: &mut [f64], dt_s: f64, broken: &mut Vec<(usize, usize)>) {
        forward_kinematics(&self.model, &mut self.data, q);
        for l in &self.links {
            let x = pose(&self.data.joint_placements[l.joint.index()]);
            self.world.bodies[l.body].set_next_kinematic_position(x);
        }
        self.update_robot_contacts();
        for o in &self.objects {
            let b = &mut self.world.bodies[o.body];
            b.reset_forces(false);
            b.reset_torques(false);
        }
        broken.clear();
        self.holders.fill(0);
        for g in &self.grippers {
            if let (Some(grasp), Some(_)) = (&g.grasp, g.joint) {
                self.holders[grasp.object] += 1;
            }
        }
        let omega = self.settings.grasp_frequency_rad_s;
        for (gi, g) in self.grippers.iter_mut().enumerate() {
            let (Some(grasp), Some(j)) = (g.grasp.as_mut(), g.joint) else {
                continue;
            };
            let o = &self.objects[grasp.object];
            // This grip's share of the object's coupling.
            let share = 1.0 / f64::from(self.holders[grasp.object].max(1));
            let target = self.data.joint_placements[j.index()] * grasp.x_ho;
            let last = grasp.last_target.replace(target).unwrap_or(target);
            let body = &self.world.bodies[o.body];
            let x_wo = se3(body.position());
            // Target and present centre of mass, their velocities.
            let p_t = target.act_point(&o.com);
            let p_last = last.act_point(&o.com);
            let v_t = (p_t - p_last) / dt_s;
            let w_t = crate::math::log3(&(target.rotation * last.rotation.transpose())) / dt_s;
            let p = x_wo.act_point(&o.com);
            let v = vector3(body.linvel());
            let w = vector3(body.angvel());
            let stiffness = share * o.mass_kg * omega * omega;
            let mut spring = (p_t - p) * stiffness;
            let load = spring.norm();
            if load > grasp.break_force_n {
                // Overloaded, the object slides in the grip: the hold point moves towards
                // it until the spring's force is the break force.
                let excess = (load - grasp.break_force_n) / stiffness;
                let towards = -(p_t - p) / load * stiffness * excess;
                let x_wj = self.data.joint_placements[j.index()];
                grasp.x_ho.translation += x_wj.rotation.transpose() * towards;
                grasp.slid_m += excess;
                spring *= grasp.break_force_n / load;
                if grasp.slid_m > self.settings.max_slide_m {
                    broken.push((gi, grasp.object));
                    g.grasp = None;
                    continue;
                }
            }
            let force = spring + (v_t - v) * (2.0 * share * o.mass_kg * omega);
            let rot_error = crate::math::log3(&(target.rotation * x_wo.rotation.transpose()));
            let inertia_w = x_wo.rotation * o.inertia * x_wo.rotation.transpose();
            let omega_r = self.settings.grasp_rotation_frequency_rad_s;
            let torque =
                inertia_w * (rot_error * (omega_r * omega_r) + (w_t - w) * (2.0 * omega_r)) * share;
            let b = &mut self.world.bodies[o.body];
            b.add_force(glam_vector(&force), true);
            b.add_torque(glam_vector(&torque), true);
        }
        self.world.integration_parameters.dt = dt_s;
        self.world.step();
        for o in &self.objects {
            let x = se3(self.world.bodies[o.body].position());
            super::set_free_flyer_pose(q, o.idx_q, &o.base, &x);
        }
    }

    /// Gripper `gi` grasps object `oi` where they are now.
    pub fn attach(&mut self, gi: usize, oi: usize) {
        let Some(j) = self.grippers[gi].joint else {
            return;
        };
        let x_wj = self.data.joint_placements[j.index()];
        let x_wo = se3(self.world.bodies[self.objects[oi].body].position());
        self.grippers[gi].grasp = Some(GraspJoint {
            x_ho: x_wj.inverse_mul(&x_wo),
            object: oi,
            break_force_n: self.objects[oi].break_force_n,
            slid_m: 0.0,
            last_target: None,
        });
    }

    /// Gripper `gi` lets go.
    pub fn detach(&mut self, gi: usize) {
        self.grippers[gi].grasp = None;
    }

    /// Lowers the break force of every grasp to the slip fault's.
    pub fn weaken_grasps(&mut self) {
        let k = self.settings.slip_break_force_weights;
        for g in &mut self.grippers {
            if let Some(grasp) = &mut g.grasp {
                grasp.break_force_n = k * self.objects[grasp.object].weight_n;
            }
        }
    }

    /// Puts object `oi` at `x_wo`, at rest (its grasps are gone).
    pub fn set_object_pose(&mut self, oi: usize, x_wo: &Se3) {
        for g in &mut self.grippers {
            if g.grasp.as_ref().is_some_and(|gr| gr.object == oi) {
                g.grasp = None;
            }
        }
        let b = &mut self.world.bodies[self.objects[oi].body];
        b.set_position(pose(x_wo), true);
        b.set_linvel(rapier3d_f64::math::Vector::ZERO, true);
        b.set_angvel(rapier3d_f64::math::Vector::ZERO, true);
    }

    /// Linear and angular speed of object `oi` (m/s, rad/s).
    pub fn object_speed(&self, oi: usize) -> (f64, f64) {
        let b = &self.world.bodies[self.objects[oi].body];
        (b.linvel().length(), b.angvel().length())
    }

    /// Whether object `oi` is asleep or nearly still.
    pub fn object_at_rest(&self, oi: usize, speed_mps: f64, rate_rad_s: f64) -> bool {
        let b = &self.world.bodies[self.objects[oi].body];
        b.is_sleeping() || (b.linvel().length() < speed_mps && b.angvel().length() < rate_rad_s)
    }

    /// The deepest penetration of a robot link into the environment (m; 0 when none).
    pub fn robot_environment_penetration(&self) -> f64 {
        let mut deepest: f64 = 0.0;
        for pair in self.world.narrow_phase.contact_pairs() {
            let (Some(a), Some(b)) = (
                self.world.colliders.get(pair.collider1),
                self.world.colliders.get(pair.collider2),
            ) else {
                continue;
            };
            let ga = a.collision_groups().memberships;
            let gb = b.collision_groups().memberships;
            let robot = |g: Group| robot_groups().intersects(g);
            let robot_env = (robot(ga) && gb == ENVIRONMENT) || (ga == ENVIRONMENT && robot(gb));
            if !robot_env {
                continue;
            }
            if let Some((_, c)) = pair.find_deepest_contact() {
                deepest = deepest.max(-c.dist);
            }
        }
        deepest
    }

    /// Turns the contacts between each object and the robots on or off (see the module
    /// doc).
    fn update_robot_contacts(&mut self) {
        self.approached.fill(Group::empty());
        for (gi, g) in self.grippers.iter().enumerate() {
            if let Some(grasp) = &g.grasp {
                self.approached[grasp.object] |= hand(gi);
            }
            let Some(j) = g.joint else { continue };
            let x_wg = self.data.joint_placements[j.index()] * g.x_jg;
            for (oi, x_oh, clearance) in &self.handles {
                let x_wo = se3(self.world.bodies[self.objects[*oi].body].position());
                let d = ((x_wo * x_oh).translation - x_wg.translation).norm();
                if d <= clearance + g.clearance_m + self.settings.approach_zone_m {
                    self.approached[*oi] |= hand(gi);
                }
            }
        }
        for (oi, o) in self.objects.iter().enumerate() {
            let leaving = o.hands_off - self.approached[oi];
            for gi in 0..self.grippers.len().min(HAND_GROUPS) {
                if leaving.contains(hand(gi)) && self.hand_overlaps(gi, oi) {
                    self.approached[oi] |= hand(gi);
                }
            }
        }
        for (o, &near) in self.objects.iter_mut().zip(&self.approached) {
            if o.hands_off == near {
                continue;
            }
            o.hands_off = near;
            let filter = Group::ALL - near;
            for &c in &o.colliders {
                if let Some(c) = self.world.colliders.get_mut(c) {
                    c.set_collision_groups(groups(OBJECT, filter));
                }
            }
        }
    }

    /// Whether a collider of gripper `gi`'s hand overlaps a collider of object `oi` (at
    /// their poses of the last step).
    fn hand_overlaps(&self, gi: usize, oi: usize) -> bool {
        let colliders = &self.world.colliders;
        self.hand_colliders[gi].iter().any(|&h| {
            self.objects[oi].colliders.iter().any(|&c| {
                let (Some(a), Some(b)) = (colliders.get(h), colliders.get(c)) else {
                    return false;
                };
                rapier3d_f64::parry::query::intersection_test(
                    a.position(),
                    a.shape(),
                    b.position(),
                    b.shape(),
                )
                .is_ok_and(|i| i.intersecting)
            })
        })
    }
}

fn groups(member: Group, filter: Group) -> InteractionGroups {
    InteractionGroups::new(member, filter, InteractionTestMode::And)
}

fn vector3(v: rapier3d_f64::math::Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn glam_vector(v: &Vector3<f64>) -> rapier3d_f64::math::Vector {
    rapier3d_f64::math::Vector::new(v.x, v.y, v.z)
}

/// rapier's pose of a placement.
fn pose(x: &Se3) -> ShapePose {
    shape_pose_from_se3(x)
}

/// The placement of a rapier pose.
fn se3(p: &ShapePose) -> Se3 {
    let q = p.rotation;
    let t = p.translation;
    Se3::from_quaternion_xyzw([q.x, q.y, q.z, q.w], Vector3::new(t.x, t.y, t.z))
}

fn mass_properties(mass: f64, com: &Vector3<f64>, inertia: &Matrix3<f64>) -> MassProperties {
    let m = rapier3d_f64::math::Matrix::from_cols_array(&[
        inertia[(0, 0)],
        inertia[(1, 0)],
        inertia[(2, 0)],
        inertia[(0, 1)],
        inertia[(1, 1)],
        inertia[(2, 1)],
        inertia[(0, 2)],
        inertia[(1, 2)],
        inertia[(2, 2)],
    ]);
    MassProperties::with_inertia_matrix(
        rapier3d_f64::math::Vector::new(com.x, com.y, com.z),
        mass,
        m,
    )
}
