//! [`SystemContext`]: the [`PlanningContext`](super::PlanningContext) of a real system — the
//! model's configuration space, the artifact's constraints projected by Newton-Raphson, and
//! certified continuous collision checking with one pair set per transition.
//!
//! Constraint sets (one level each, threshold [`PlannerSettings::error_threshold`]):
//! - of a state: its constraints;
//! - the *target* set of a transition: its target state's constraints and its path
//!   constraints;
//! - the *leaf* set of a transition: its containing state's constraints and its path
//!   constraints (projected progressively along paths).
//!
//! Right-hand sides of parametric constraints (complements, locked joints, feet poses) come
//! from the configuration an edge starts from; they are first set from the initial
//! configuration, so that constraints such as the feet poses of a balancing robot keep their
//! initial value.
//!
//! Pair sets: the base pairs of the model, minus the pairs (gripper link, held object) of
//! every grasp of the transition's containing, source and target states, and with the pairs
//! (placed object, its supports) allowed to touch by
//! [`PlannerSettings::contact_penetration_m`] where the object is placed. Along a
//! transition whose containing state holds an object by a rigid grasp (full handle mask),
//! the gripper link's joint and the handle link's joint keep their relative pose: the
//! validator checks the pairs between geometries so joined once per path
//! ([`ContinuousValidator::with_rigid_joints`]). Units: m, rad.

use std::collections::BTreeSet;

use rand_chacha::ChaCha8Rng;

use crate::artifact::{Artifact, ConstraintKind, GripperDef, HandleDef, StateDef};
use crate::constraints::{Constraint, ConstraintSet, LockedJoint};
use crate::geometry::{
    Collision, CollisionPairs, ContactAllowance, GeometryModel, GeometryOptions, GeometrySelector,
    PairExclusions,
};
use crate::graph::{ConstraintGraph, StateId, TransitionId};
use crate::model::{configuration, Data, Model};
use crate::solver::{PathEnd, PathProjector, PathProjectorSettings, Projector, ProjectorSettings};

use super::artifact_constraints::constraint_from_definition;
use super::{
    CollisionPair, ConfigurationPath, ConfigurationSpace, ConfigurationValidator,
    ContinuousOptions, ContinuousValidator, LeafProjector, PathValidation, PlanFailure,
    PlannerSettings, Polyline, PolylinePath, PolylineValidity, SegmentValidator, SegmentValidity,
    StraightPath,
};

/// The planning context of a compiled artifact on its model.
pub struct SystemContext<'m> {
    model: &'m Model,
    geometry: GeometryModel,
    data: Data,
    velocity: Vec<f64>,
    projector_settings: ProjectorSettings,
    state_sets: Vec<ConstraintSet>,
    state_projectors: Vec<Projector>,
    target_projectors: Vec<Projector>,
    leaf_projectors: Vec<PathProjector>,
    locked_projectors: Vec<(StateId, Vec<usize>, Projector)>,
    pair_sets: Vec<CollisionPairs>,
    validators: Vec<ContinuousValidator>,
    configuration_validator: ConfigurationValidator,
    transition_pairs: Vec<usize>,
    state_pairs: Vec<usize>,
    q_init: Vec<f64>,
    /// Sampling bounds: the model's, except the coordinates of environment bodies, which
    /// are pinned to their initial values.
    sample_lower: Vec<f64>,
    sample_upper: Vec<f64>,
    /// Coordinate ranges of environment bodies (kept at their initial values).
    environment_q: Vec<std::ops::Range<usize>>,
    /// [`PlannerSettings::settle_distance`].
    settle_distance: f64,
    /// [`PlannerSettings::goal_tolerance`].
    goal_tolerance: f64,
}

/// What decides the pair set of a place of the graph and how it is validated: grasps
/// (gripper link, object), placements (object, support body), and the rigid grasps held
/// all along (gripper link, handle link).
type PairKey = (Vec<LinkPair>, Vec<LinkPair>, Vec<LinkPair>);

/// Two names: (gripper link, object), (object, support body) or (gripper link, handle link).
type LinkPair = (String, String);

impl<'m> SystemContext<'m> {
    /// Builds the constraint sets, projectors and collision checkers of `artifact`'s graph.
    pub fn new(
        model: &'m Model,
        artifact: &Artifact,
        graph: &ConstraintGraph,
        q_init: &[f64],
        settings: &PlannerSettings,
    ) -> Result<SystemContext<'m>, PlanFailure> {
        let constraints: Vec<Constraint> = artifact
            .constraints
            .iter()
            .map(|def| constraint_from_definition(model, artifact, def))
            .collect::<Result<_, _>>()
            .map_err(|source| PlanFailure::Constraints { source })?;
        let environment = environment_locks(model, artifact)?;
        let mut data = Data::new(model);
        let projector_settings = ProjectorSettings {
            max_iterations: settings.projection_iterations,
            ..ProjectorSettings::default()
        };
        let make_set = |data: &mut Data, ids: &mut dyn Iterator<Item = usize>| {
            let mut set = ConstraintSet::new(model);
            let level = set.add_level(settings.error_threshold);
            let mut seen = BTreeSet::new();
            for i in ids {
                if seen.insert(i) {
                    set.push(level, constraints[i].clone())
                        .map_err(|source| PlanFailure::Constraints { source })?;
                }
            }
            for lock in &environment {
                set.push(level, lock.clone())
                    .map_err(|source| PlanFailure::Constraints { source })?;
            }
            set.set_rhs_from_configuration(model, data, q_init)
                .map_err(|source| PlanFailure::Constraints { source })?;
            Ok::<_, PlanFailure>(set)
        };
        let state_ids = |s: StateId| graph.state(s).constraints.iter().map(|c| c.index());
        let mut state_sets = Vec::with_capacity(graph.state_count());
        for (id, _) in graph.states() {
            state_sets.push(make_set(&mut data, &mut state_ids(id))?);
        }
        let solver = |e| PlanFailure::Solver { source: e };
        let state_projectors = state_sets
            .iter()
            .map(|s| Projector::with_settings(model, s, projector_settings))
            .collect::<Result<Vec<_>, _>>()
            .map_err(solver)?;
        let path_settings = PathProjectorSettings {
            step: settings.path_projection_step,
            projector: projector_settings,
            ..PathProjectorSettings::default()
        };
        let mut target_projectors = Vec::with_capacity(graph.transition_count());
        let mut leaf_projectors = Vec::with_capacity(graph.transition_count());
        for (_, t) in graph.transitions() {
            let path = t.path_constraints.iter().map(|c| c.index());
            let target = make_set(&mut data, &mut state_ids(t.to).chain(path.clone()))?;
            let leaf = make_set(&mut data, &mut state_ids(t.containing_state).chain(path))?;
            target_projectors.push(
                Projector::with_settings(model, &target, projector_settings).map_err(solver)?,
            );
            leaf_projectors.push(PathProjector::new(model, &leaf, path_settings).map_err(solver)?);
        }
        let geometry = GeometryModel::build(model, &GeometryOptions::default())
            .map_err(|source| PlanFailure::Geometry { source })?;
        let base = CollisionPairs::base(model, &geometry);
        let key_of = |states: &[StateId], along: Option<StateId>| {
            let (grasps, placements) = pair_key(artifact, graph, states);
            let rigid = along.map_or_else(Vec::new, |s| rigid_grasps(artifact, graph, s));
            (grasps, placements, rigid)
        };
        let mut keys: Vec<PairKey> = Vec::new();
        let mut index_of = |key: PairKey| match keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                keys.push(key);
                keys.len() - 1
            }
        };
        let state_pairs: Vec<usize> = graph
            .states()
            .map(|(id, _)| index_of(key_of(&[id], None)))
            .collect();
        let transition_pairs: Vec<usize> = graph
            .transitions()
            .map(|(_, t)| {
                index_of(key_of(
                    &[t.containing_state, t.from, t.to],
                    Some(t.containing_state),
                ))
            })
            .collect();
        let options = ContinuousOptions {
            tolerance_m: settings.collision_tolerance_m,
            ..ContinuousOptions::default()
        };
        let mut pair_sets = Vec::with_capacity(keys.len());
        let mut validators = Vec::with_capacity(keys.len());
        for (grasps, placements, rigid) in &keys {
            let exclusions = PairExclusions {
                excluded: grasps
                    .iter()
                    .map(|(link, object)| {
                        (
                            GeometrySelector::Link(link.clone()),
                            GeometrySelector::Body(object.clone()),
                        )
                    })
                    .collect(),
                contacts: placements
                    .iter()
                    .map(|(object, support)| ContactAllowance {
                        a: GeometrySelector::Body(object.clone()),
                        b: GeometrySelector::Body(support.clone()),
                        allowed_penetration_m: settings.contact_penetration_m,
                    })
                    .collect(),
            };
            let pairs = base
                .with_exclusions(model, &geometry, &exclusions)
                .map_err(|source| PlanFailure::Geometry { source })?;
            // A link's joint (`Some(None)`: the world); a grasp naming a link the model
            // lacks joins nothing.
            let joint_of = |link: &str| model.frame_id(link).map(|f| model.frame(f).parent_joint);
            let rigid: Vec<_> = rigid
                .iter()
                .filter_map(|(gripper, handle)| Some((joint_of(gripper)?, joint_of(handle)?)))
                .collect();
            validators.push(
                ContinuousValidator::new(model, &geometry, &pairs, options)
                    .map_err(|source| PlanFailure::Validation { source })?
                    .with_rigid_joints(model, &geometry, &pairs, &rigid),
            );
            pair_sets.push(pairs);
        }
        let environment_q: Vec<std::ops::Range<usize>> = environment_bodies(model, artifact)
            .map(|b| b.q_range.clone())
            .collect();
        let mut sample_lower = model.lower_limits().as_slice().to_vec();
        let mut sample_upper = model.upper_limits().as_slice().to_vec();
        for r in &environment_q {
            sample_lower[r.clone()].copy_from_slice(&q_init[r.clone()]);
            sample_upper[r.clone()].copy_from_slice(&q_init[r.clone()]);
        }
        let mut probe = vec![0.0; model.nq()];
        let mut rng = <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
        configuration::random_configuration_within(
            model,
            &sample_lower,
            &sample_upper,
            &mut rng,
            &mut probe,
        )
        .map_err(|source| PlanFailure::Sampling { source })?;
        Ok(SystemContext {
            model,
            configuration_validator: ConfigurationValidator::new(model, &geometry),
            geometry,
            data,
            velocity: model.velocity_limits().as_slice().to_vec(),
            projector_settings,
            state_sets,
            state_projectors,
            target_projectors,
            leaf_projectors,
            locked_projectors: Vec::new(),
            pair_sets,
            validators,
            transition_pairs,
            state_pairs,
            q_init: q_init.to_vec(),
            sample_lower,
            sample_upper,
            environment_q,
            settle_distance: settings.settle_distance,
            goal_tolerance: settings.goal_tolerance,
        })
    }

    /// How far a start configuration may be settled onto a state
    /// ([`PlannerSettings::settle_distance`]).
    pub fn settle_distance(&self) -> f64 {
        self.settle_distance
    }

    /// How far a partial goal's given coordinates may give way
    /// ([`PlannerSettings::goal_tolerance`]).
    pub fn goal_tolerance(&self) -> f64 {
        self.goal_tolerance
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// The collision geometry.
    pub fn geometry(&self) -> &GeometryModel {
        &self.geometry
    }

    /// The pairs checked along `transition`.
    pub fn transition_pairs(&self, transition: TransitionId) -> &CollisionPairs {
        &self.pair_sets[self.transition_pairs[transition.index()]]
    }

    /// The pairs checked for configurations of `state`.
    pub fn state_pairs(&self, state: StateId) -> &CollisionPairs {
        &self.pair_sets[self.state_pairs[state.index()]]
    }

    /// Whether `q` lies on every constraint of `state` (initial right-hand sides).
    pub fn in_state(&mut self, state: StateId, q: &[f64]) -> bool {
        let p = &mut self.state_projectors[state.index()];
        matches!(p.evaluate(self.model, &mut self.data, q), Ok((_, None)))
    }

    /// A collision-free check of one configuration on the pairs of `transition`.
    pub fn configuration_collides_on(
        &mut self,
        transition: TransitionId,
        q: &[f64],
    ) -> Option<CollisionPair> {
        let pairs = &self.pair_sets[self.transition_pairs[transition.index()]];
        self.configuration_validator
            .validate(self.model, &self.geometry, pairs, q)
            .err()
            .map(|c| pair_names(&self.geometry, &c))
    }

    fn locked_projector(&mut self, state: StateId, locked: &[usize]) -> Option<&mut Projector> {
        let pos = self
            .locked_projectors
            .iter()
            .position(|(s, l, _)| *s == state && l == locked);
        let pos = match pos {
            Some(p) => p,
            None => {
                let mut set = self.state_sets[state.index()].clone();
                let level = set.add_level(self.state_sets[state.index()].levels()[0].threshold);
                let level = if set.levels()[0].constraints.is_empty() {
                    level
                } else {
                    0
                };
                for (j, joint) in self.model.joints().iter().enumerate() {
                    let r = joint.idx_q..joint.idx_q + joint.nq;
                    if joint.nq == 0 || !r.clone().all(|k| locked.contains(&k)) {
                        continue;
                    }
                    let name = format!("{LOCK_PREFIX}{}", joint.name);
                    let f = crate::constraints::LockedJoint::new(
                        &name,
                        self.model,
                        crate::model::JointId::new(j),
                    )
                    .ok()?;
                    set.push(level, Constraint::parametric(std::sync::Arc::new(f)))
                        .ok()?;
                }
                let p = Projector::with_settings(self.model, &set, self.projector_settings).ok()?;
                self.locked_projectors.push((state, locked.to_vec(), p));
                self.locked_projectors.len() - 1
            }
        };
        Some(&mut self.locked_projectors[pos].2)
    }
}

/// Name prefix of the locked-joint constraints [`SystemContext`] adds for kept coordinates.
const LOCK_PREFIX: &str = "locked ";

/// The grasps (gripper link, object) and placements (object, support body) of `states`.
fn pair_key(
    artifact: &Artifact,
    graph: &ConstraintGraph,
    states: &[StateId],
) -> (Vec<LinkPair>, Vec<LinkPair>) {
    let mut grasps = BTreeSet::new();
    let mut placements = BTreeSet::new();
    for &s in states {
        let name = &graph.state(s).name;
        let Some(def) = artifact.states.iter().find(|d| &d.name == name) else {
            continue;
        };
        for (gripper, h) in state_grasps(artifact, def) {
            let _ = grasps.insert((gripper.link.clone(), h.object.clone()));
        }
        for c in &def.constraints {
            let Some(cd) = artifact.constraints.iter().find(|d| &d.name == c) else {
                continue;
            };
            if let ConstraintKind::Placement {
                object,
                environment_contacts,
                ..
            }
            | ConstraintKind::Preplacement {
                object,
                environment_contacts,
                ..
            } = &cd.kind
            {
                for e in environment_contacts {
                    if let Some(contact) = artifact.contacts.iter().find(|k| &k.name == e) {
                        let _ = placements.insert((object.clone(), contact.owner.clone()));
                    }
                }
            }
        }
    }
    (
        grasps.into_iter().collect(),
        placements.into_iter().collect(),
    )
}

/// The grasps of `state` that hold their object rigidly (every coordinate of the handle's
/// mask constrained): (gripper link, handle link). Along a leaf of the state, the two
/// links keep their relative pose.
fn rigid_grasps(artifact: &Artifact, graph: &ConstraintGraph, state: StateId) -> Vec<LinkPair> {
    let name = &graph.state(state).name;
    let Some(def) = artifact.states.iter().find(|d| &d.name == name) else {
        return Vec::new();
    };
    let out: BTreeSet<LinkPair> = state_grasps(artifact, def)
        .filter(|(_, h)| h.mask.iter().all(|&m| m))
        .map(|(gripper, h)| (gripper.link.clone(), h.link.clone()))
        .collect();
    out.into_iter().collect()
}

/// The grasps of a state's definition: (gripper, handle held), those the artifact defines.
fn state_grasps<'a>(
    artifact: &'a Artifact,
    def: &'a StateDef,
) -> impl Iterator<Item = (&'a GripperDef, &'a HandleDef)> + 'a {
    def.grasps.iter().enumerate().filter_map(|(g, handle)| {
        let gripper = artifact.grippers.get(g)?;
        let handle = handle.as_ref()?;
        let h = artifact.handles.iter().find(|h| &h.name == handle)?;
        Some((gripper, h))
    })
}

impl ConfigurationSpace for SystemContext<'_> {
    fn nq(&self) -> usize {
        self.model.nq()
    }

    fn nv(&self) -> usize {
        self.model.nv()
    }

    fn random_configuration(&self, rng: &mut ChaCha8Rng, out: &mut [f64]) {
        // Bounds were checked in `new`.
        if configuration::random_configuration_within(
            self.model,
            &self.sample_lower,
            &self.sample_upper,
            rng,
            out,
        )
        .is_err()
        {
            out.copy_from_slice(&self.q_init);
        }
        for r in &self.environment_q {
            out[r.clone()].copy_from_slice(&self.q_init[r.clone()]);
        }
    }

    fn distance(&self, q0: &[f64], q1: &[f64]) -> f64 {
        configuration::distance(self.model, q0, q1)
    }

    fn interpolate(&self, q0: &[f64], q1: &[f64], t: f64, out: &mut [f64]) {
        configuration::interpolate(self.model, q0, q1, t, out);
    }

    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        configuration::difference(self.model, q0, q1, out);
    }

    fn velocity_limits(&self) -> &[f64] {
        &self.velocity
    }
}

impl LeafProjector for SystemContext<'_> {
    fn project_target(&mut self, transition: TransitionId, q_from: &[f64], q: &mut [f64]) -> bool {
        let p = &mut self.target_projectors[transition.index()];
        if p.set_rhs_from_configuration(self.model, &mut self.data, q_from)
            .is_err()
        {
            return false;
        }
        matches!(p.project(self.model, &mut self.data, q), Ok(r) if r.success)
    }

    fn project_state(&mut self, state: StateId, locked: &[usize], q: &mut [f64]) -> bool {
        let model = self.model;
        let mut data = Data::new(model);
        let q_start = self.q_init.clone();
        let Some(p) = self.locked_projector(state, locked) else {
            return false;
        };
        let set = p.set_mut();
        if set
            .set_rhs_from_configuration(model, &mut data, &q_start)
            .is_err()
            || set
                .set_rhs_from_configuration_if(model, &mut data, q, |c| {
                    c.name().starts_with(LOCK_PREFIX)
                })
                .is_err()
        {
            return false;
        }
        matches!(p.project(model, &mut data, q), Ok(r) if r.success)
    }

    fn satisfies_state(&mut self, state: StateId, q: &[f64]) -> bool {
        self.in_state(state, q)
    }

    fn on_leaf(&mut self, transition: TransitionId, q_from: &[f64], q: &[f64]) -> bool {
        let p = self.leaf_projectors[transition.index()].projector_mut();
        if p.set_rhs_from_configuration(self.model, &mut self.data, q_from)
            .is_err()
        {
            return false;
        }
        matches!(p.evaluate(self.model, &mut self.data, q), Ok((_, None)))
    }

    fn project_path(
        &mut self,
        transition: TransitionId,
        q_from: &[f64],
        q0: &[f64],
        q1: &[f64],
        out: &mut Polyline,
    ) -> bool {
        out.clear();
        let pp = &mut self.leaf_projectors[transition.index()];
        if pp
            .projector_mut()
            .set_rhs_from_configuration(self.model, &mut self.data, q_from)
            .is_err()
        {
            return false;
        }
        let end = pp.project_each(self.model, &mut self.data, q0, q1, |_, q| out.push(q));
        matches!(end, Ok(PathEnd::Complete))
    }

    fn leaf_residual(&mut self, transition: TransitionId, q_from: &[f64], q: &[f64]) -> f64 {
        let p = self.leaf_projectors[transition.index()].projector_mut();
        if p.set_rhs_from_configuration(self.model, &mut self.data, q_from)
            .is_err()
        {
            return f64::INFINITY;
        }
        match p.evaluate(self.model, &mut self.data, q) {
            Ok((phi, _)) => phi.sqrt(),
            Err(_) => f64::INFINITY,
        }
    }
}

impl SystemContext<'_> {
    /// Validates `path` on the pairs of `transition`: the result and the colliding pair's
    /// names.
    fn validate_on(
        &mut self,
        transition: TransitionId,
        path: &dyn ConfigurationPath,
    ) -> (PathValidation, Option<CollisionPair>) {
        let k = self.transition_pairs[transition.index()];
        let v =
            self.validators[k].validate_path(self.model, &self.geometry, &self.pair_sets[k], path);
        let pair = v
            .failure
            .and_then(|f| f.collision)
            .map(|c| pair_names(&self.geometry, &c));
        (v, pair)
    }
}

impl SegmentValidator for SystemContext<'_> {
    fn validate_segment(
        &mut self,
        transition: TransitionId,
        q0: &[f64],
        q1: &[f64],
    ) -> SegmentValidity {
        match self.validate_on(transition, &StraightPath { q0, q1 }) {
            (v, _) if v.is_valid() => SegmentValidity::Valid,
            (v, pair) => SegmentValidity::Invalid {
                valid_until: v.valid_until,
                pair,
            },
        }
    }

    fn validate_polyline(&mut self, transition: TransitionId, path: &Polyline) -> PolylineValidity {
        let polyline = PolylinePath { polyline: path };
        match self.validate_on(transition, &polyline) {
            (v, _) if v.is_valid() => PolylineValidity::Valid,
            (v, pair) => PolylineValidity::Invalid {
                valid_points: polyline.points_before(v.valid_until),
                pair,
            },
        }
    }

    fn validate_configuration(
        &mut self,
        state: StateId,
        q: &[f64],
    ) -> Result<(), Option<CollisionPair>> {
        let pairs = &self.pair_sets[self.state_pairs[state.index()]];
        self.configuration_validator
            .validate(self.model, &self.geometry, pairs, q)
            .map_err(|c| Some(pair_names(&self.geometry, &c)))
    }
}

/// The geometry names of a colliding pair.
fn pair_names(geometry: &GeometryModel, c: &Collision) -> CollisionPair {
    let (a, b) = c.names(geometry);
    CollisionPair::new(a, b)
}

/// Bodies of the system that are neither a robot (a body with a gripper) nor an object of
/// the task, and that have coordinates (e.g. a table on a free-flyer whose pose was
/// estimated): the planner does not move them.
fn environment_bodies<'a>(
    model: &'a Model,
    artifact: &'a Artifact,
) -> impl Iterator<Item = &'a crate::model::Body> + 'a {
    model.bodies().iter().filter(move |b| {
        !b.q_range.is_empty()
            && !artifact.grippers.iter().any(|g| g.robot == b.name)
            && !artifact.objects.iter().any(|o| o.name == b.name)
    })
}

/// One locked-joint constraint (parametric: its right-hand side is the initial
/// configuration's) per joint of every environment body.
fn environment_locks(model: &Model, artifact: &Artifact) -> Result<Vec<Constraint>, PlanFailure> {
    let mut locks = Vec::new();
    for body in environment_bodies(model, artifact) {
        for index in body.joints.clone() {
            let joint = &model.joints()[index];
            if joint.nq == 0 {
                continue;
            }
            let id = model.joint_id(&joint.name).expect("joint of the model");
            let lock = LockedJoint::new(&format!("locked {}", joint.name), model, id)
                .map_err(|source| PlanFailure::Constraints { source })?;
            locks.push(Constraint::parametric(std::sync::Arc::new(lock)));
        }
    }
    Ok(locks)
}
