//! [`SystemContext`]: the [`PlanningContext`](crate::planner::PlanningContext) of a real system — the
//! model's configuration space, the artifact's constraints projected by Newton-Raphson, and
//! certified continuous collision checking with one pair set per transition. (Longer than
//! most files: the sets, projectors and pair sets it builds are indexed together.)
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
//!
//! Projectors and validators are built on first use from their descriptions
//! (`SetBuilder`, `PairBuilder`) and kept in bounded caches. (Longer than most files:
//! the context, the builders of what it caches and its trait implementations are one
//! concept and read together.)

use std::collections::BTreeSet;

use rand_chacha::ChaCha8Rng;

use crate::artifact::{Artifact, ConstraintKind, GripperDef, HandleDef, StateDef};
use crate::constraints::{Constraint, ConstraintSet, LockedJoint};
use crate::geometry::{
    Collision, CollisionPairs, ContactAllowance, GeometryModel, GeometrySelector, PairExclusions,
};
use crate::graph::{ConstraintGraph, StateId, TransitionId};
use crate::model::{configuration, Data, Model};
use crate::solver::{PathEnd, PathProjector, PathProjectorSettings, Projector, ProjectorSettings};

use super::bounded_cache::BoundedCache;
use super::SUPPORT_INSET_M;
use crate::constraints::from_definition;
use crate::planner::{
    CollisionPair, ConfigurationPath, ConfigurationSpace, ConfigurationValidator,
    ContinuousOptions, ContinuousValidator, LeafProjector, PathFailure, PathFailureKind,
    PathValidation, PlanFailure, PlannerSettings, Polyline, PolylinePath, PolylineValidity,
    SegmentValidator, SegmentValidity, StraightPath,
};

/// The planning context of a compiled artifact on its model.
pub struct SystemContext<'m> {
    model: &'m Model,
    data: Data,
    velocity: Vec<f64>,
    /// What the constraint sets are made of.
    sets: SetBuilder<'m>,
    /// The set of each state, of each transition's target, of each transition's leaf.
    state_set: Vec<usize>,
    target_set: Vec<usize>,
    leaf_set: Vec<usize>,
    /// For a level-set sub-edge, the set of its target with its foliation's parameter
    /// constraints, and their names (right-hand sides from the leaf's configuration).
    level_target_set: Vec<Option<usize>>,
    level_parameters: Vec<Vec<String>>,
    /// Projectors of the states' sets (their right-hand sides stay the initial ones).
    state_projectors: BoundedCache<Projector>,
    /// Projectors of the targets' sets (right-hand sides set before every use).
    target_projectors: BoundedCache<Projector>,
    /// Path projectors of the leaves' sets (right-hand sides set before every use).
    path_projectors: BoundedCache<PathProjector>,
    locked_projectors: Vec<(StateId, Vec<usize>, Projector)>,
    /// What the pair sets are made of.
    pairs: PairBuilder,
    /// Pair set and validator of each pair key, built on first use.
    validators: BoundedCache<(CollisionPairs, ContinuousValidator)>,
    configuration_validator: ConfigurationValidator,
    transition_pairs: Vec<usize>,
    state_pairs: Vec<usize>,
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

/// What the constraint sets of a context are made of: the artifact's constraints, the
/// environment locks, and each distinct set as sorted constraint indices.
struct SetBuilder<'m> {
    model: &'m Model,
    constraints: Vec<Constraint>,
    environment: Vec<Constraint>,
    error_threshold: f64,
    set_ids: Vec<Vec<usize>>,
    q_init: Vec<f64>,
    projector_settings: ProjectorSettings,
    path_settings: PathProjectorSettings,
    /// Why a projector could not be built, once per set (the edges that need it fail).
    failures: BuildFailures,
}

/// The first reason each thing a context builds on first use could not be built, by a
/// description of it; [`SystemContext::build_failures`] reports them.
#[derive(Default)]
struct BuildFailures(std::cell::RefCell<std::collections::BTreeMap<String, String>>);

impl BuildFailures {
    /// Keeps `error` as the reason `what` could not be built, unless one is kept already.
    fn record(&self, what: impl FnOnce() -> String, error: &dyn std::error::Error) {
        let _ = (self.0.borrow_mut())
            .entry(what())
            .or_insert_with(|| crate::error_chain(error));
    }
}

impl SetBuilder<'_> {
    /// Set `id`: its constraints and the environment locks on one level, right-hand sides
    /// from the initial configuration.
    fn set(&self, data: &mut Data, id: usize) -> Result<ConstraintSet, PlanFailure> {
        let model = self.model;
        let mut set = ConstraintSet::new(model);
        let level = set.add_level(self.error_threshold);
        for &i in &self.set_ids[id] {
            set.push(level, self.constraints[i].clone())
                .map_err(|source| PlanFailure::Constraints { source })?;
        }
        for lock in &self.environment {
            set.push(level, lock.clone())
                .map_err(|source| PlanFailure::Constraints { source })?;
        }
        set.set_rhs_from_configuration(model, data, &self.q_init)
            .map_err(|source| PlanFailure::Constraints { source })?;
        Ok(set)
    }

    /// The value made by `make` of set `id` in `cache` (built if not kept).
    fn cached<'c, V>(
        &self,
        cache: &'c mut BoundedCache<V>,
        data: &mut Data,
        id: usize,
        make: impl FnOnce(&ConstraintSet) -> Result<V, crate::solver::SolverError>,
    ) -> Option<&'c mut V> {
        let what = || {
            let names = self.set_ids[id].iter().map(|&i| self.constraints[i].name());
            format!("projector of [{}]", names.collect::<Vec<_>>().join(", "))
        };
        let built = cache.get_or_try_build(id, || {
            let set = self.set(data, id)?;
            make(&set).map_err(|source| PlanFailure::Solver { source })
        });
        match built {
            Ok(v) => Some(v),
            Err(e) => {
                self.failures.record(what, &e);
                None
            }
        }
    }

    /// The projector of set `id` in `cache` (built if not kept).
    fn projector<'c>(
        &self,
        cache: &'c mut BoundedCache<Projector>,
        data: &mut Data,
        id: usize,
    ) -> Option<&'c mut Projector> {
        self.cached(cache, data, id, |set| {
            Projector::with_settings(self.model, set, self.projector_settings)
        })
    }

    /// The path projector of set `id` in `cache` (built if not kept).
    fn path_projector<'c>(
        &self,
        cache: &'c mut BoundedCache<PathProjector>,
        data: &mut Data,
        id: usize,
    ) -> Option<&'c mut PathProjector> {
        self.cached(cache, data, id, |set| {
            PathProjector::new(self.model, set, self.path_settings)
        })
    }
}

/// What the pair sets of a context are made of: the geometry, the model's base pairs and
/// each distinct pair key.
struct PairBuilder {
    geometry: GeometryModel,
    base: CollisionPairs,
    keys: Vec<PairKey>,
    options: ContinuousOptions,
    contact_penetration_m: f64,
    /// Why a pair set could not be built, once per key (the edges that need it fail).
    failures: BuildFailures,
}

impl PairBuilder {
    /// The pair set of key `k` and its validator.
    fn build(
        &self,
        model: &Model,
        k: usize,
    ) -> Result<(CollisionPairs, ContinuousValidator), PlanFailure> {
        let (grasps, placements, rigid) = &self.keys[k];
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
                    allowed_penetration_m: self.contact_penetration_m,
                })
                .collect(),
        };
        let pairs = self
            .base
            .with_exclusions(model, &self.geometry, &exclusions)
            .map_err(|source| PlanFailure::Geometry { source })?;
        // A link's joint (`Some(None)`: the world); a grasp naming a link the model lacks
        // joins nothing.
        let joint_of = |link: &str| model.frame_id(link).map(|f| model.frame(f).parent_joint);
        let rigid: Vec<_> = rigid
            .iter()
            .filter_map(|(gripper, handle)| Some((joint_of(gripper)?, joint_of(handle)?)))
            .collect();
        let validator = ContinuousValidator::new(model, &self.geometry, &pairs, self.options)
            .map_err(|source| PlanFailure::Validation { source })?
            .with_rigid_joints(model, &self.geometry, &pairs, &rigid);
        Ok((pairs, validator))
    }

    /// The pair set and validator of key `k` in `cache` (built if not kept).
    fn validator<'c>(
        &self,
        model: &Model,
        cache: &'c mut BoundedCache<(CollisionPairs, ContinuousValidator)>,
        k: usize,
    ) -> Option<&'c mut (CollisionPairs, ContinuousValidator)> {
        match cache.get_or_try_build(k, || self.build(model, k)) {
            Ok(v) => Some(v),
            Err(e) => {
                self.failures.record(|| format!("collision pairs {k}"), &e);
                None
            }
        }
    }
}

/// Memory the projectors of a context may take (bytes, estimated from their matrices).
const PROJECTOR_BUDGET_BYTES: usize = 192 << 20;
/// Memory the collision validators of a context may take (bytes, estimated).
const VALIDATOR_BUDGET_BYTES: usize = 64 << 20;
/// Fewest values each cache keeps, whatever their size.
const MIN_CACHED: usize = 8;
/// Most values each cache keeps (a graph of the bundled examples fits in it).
const MAX_CACHED: usize = 1024;

/// How many values of `bytes` each fit in `budget`, within [`MIN_CACHED`, `MAX_CACHED`].
fn capacity(budget: usize, bytes: usize) -> usize {
    (budget / bytes.max(1)).clamp(MIN_CACHED, MAX_CACHED)
}

/// What decides the pair set of a place of the graph and how it is validated: grasps
/// (gripper link, object), placements (object, support body), and the rigid grasps held
/// all along (gripper link, handle link).
type PairKey = (Vec<LinkPair>, Vec<LinkPair>, Vec<LinkPair>);

/// Two names: (gripper link, object), (object, support body) or (gripper link, handle link).
type LinkPair = (String, String);

impl<'m> SystemContext<'m> {
    /// Projects `q` onto constraint set `id` with right-hand sides from `q_from`, and, for
    /// `leaf = (q_leaf, names)`, those of the constraints named in `names` from `q_leaf`.
    fn project_through(
        &mut self,
        id: usize,
        q_from: &[f64],
        leaf: Option<(&[f64], &[String])>,
        q: &mut [f64],
    ) -> bool {
        let Some(p) = self
            .sets
            .projector(&mut self.target_projectors, &mut self.data, id)
        else {
            return false;
        };
        if p.set_rhs_from_configuration(self.model, &mut self.data, q_from)
            .is_err()
        {
            return false;
        }
        if let Some((q_leaf, names)) = leaf {
            let on_leaf = p.set_mut().set_rhs_from_configuration_if(
                self.model,
                &mut self.data,
                q_leaf,
                |c| names.iter().any(|n| n == c.name()),
            );
            if on_leaf.is_err() {
                return false;
            }
        }
        matches!(p.project(self.model, &mut self.data, q), Ok(r) if r.success)
    }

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
            .map(|def| from_definition(model, &artifact.contacts, def, SUPPORT_INSET_M))
            .collect::<Result<_, _>>()
            .map_err(|source| PlanFailure::Constraints { source })?;
        let environment = environment_locks(model, artifact)?;
        let mut data = Data::new(model);
        let projector_settings = ProjectorSettings {
            max_iterations: settings.projection_iterations,
            ..ProjectorSettings::default()
        };
        let path_settings = PathProjectorSettings {
            step: settings.path_projection_step,
            projector: projector_settings,
            ..PathProjectorSettings::default()
        };
        // The distinct sets: a state's constraints; a transition's target state's and its
        // path constraints; its containing state's and its path constraints (each in the
        // order written, without repeats: the order of the rows is the set's).
        let mut set_ids: Vec<Vec<usize>> = Vec::new();
        let mut set_index: std::collections::HashMap<Vec<usize>, usize> = Default::default();
        let mut intern = |ids: &mut dyn Iterator<Item = usize>| {
            let mut seen = BTreeSet::new();
            let key: Vec<usize> = ids.filter(|&i| seen.insert(i)).collect();
            *set_index.entry(key.clone()).or_insert_with(|| {
                set_ids.push(key);
                set_ids.len() - 1
            })
        };
        let state_ids = |s: StateId| graph.state(s).constraints.iter().map(|c| c.index());
        let state_set: Vec<usize> = graph
            .states()
            .map(|(id, _)| intern(&mut state_ids(id)))
            .collect();
        let mut target_set = Vec::with_capacity(graph.transition_count());
        let mut leaf_set = Vec::with_capacity(graph.transition_count());
        let mut level_target_set = Vec::with_capacity(graph.transition_count());
        let mut level_parameters = Vec::with_capacity(graph.transition_count());
        for (_, t) in graph.transitions() {
            let path = t.path_constraints.iter().map(|c| c.index());
            target_set.push(intern(&mut state_ids(t.to).chain(path.clone())));
            leaf_set.push(intern(
                &mut state_ids(t.containing_state).chain(path.clone()),
            ));
            // A level-set sub-edge's target with its foliation's parameter constraints.
            let parameters: Vec<usize> = match &t.level_set {
                Some((_, parameter)) => parameter.iter().map(|c| c.index()).collect(),
                None => Vec::new(),
            };
            level_target_set.push((!parameters.is_empty()).then(|| {
                intern(
                    &mut state_ids(t.to)
                        .chain(path)
                        .chain(parameters.iter().copied()),
                )
            }));
            level_parameters.push(
                parameters
                    .iter()
                    .map(|&i| artifact.constraints[i].name.clone())
                    .collect::<Vec<String>>(),
            );
        }
        let sets = SetBuilder {
            model,
            constraints,
            environment,
            error_threshold: settings.error_threshold,
            set_ids,
            q_init: q_init.to_vec(),
            projector_settings,
            path_settings,
            failures: BuildFailures::default(),
        };
        // Every set is built once here, so that a bad one fails now, not in the search;
        // the largest sizes the caches.
        let mut rows_max = 0;
        for id in 0..sets.set_ids.len() {
            let set = sets.set(&mut data, id)?;
            rows_max = rows_max.max(set.level_sizes().iter().sum::<usize>());
            if id == 0 {
                let _ = Projector::with_settings(model, &set, projector_settings)
                    .map_err(|source| PlanFailure::Solver { source })?;
            }
        }
        // A projector holds about a dozen row-by-velocity matrices (Jacobian, reduced and
        // stacked systems, factors, with a copy for its implicit fallback).
        let projector_bytes = 12 * 8 * (rows_max + model.nq()) * (model.nv() + 1);
        let projector_capacity = capacity(PROJECTOR_BUDGET_BYTES / 3, projector_bytes);
        let geometry = GeometryModel::build_with_parts(model, &artifact.convex_parts)
            .map_err(|source| PlanFailure::Geometry { source })?;
        let base = CollisionPairs::base(model, &geometry);
        let key_of = |states: &[StateId], along: Option<StateId>| {
            let (grasps, placements) = pair_key(artifact, graph, states);
            let rigid = along.map_or_else(Vec::new, |s| rigid_grasps(artifact, graph, s));
            (grasps, placements, rigid)
        };
        let mut keys: Vec<PairKey> = Vec::new();
        let mut key_index: std::collections::HashMap<PairKey, usize> = Default::default();
        let mut index_of = |key: PairKey| {
            *key_index.entry(key.clone()).or_insert_with(|| {
                keys.push(key);
                keys.len() - 1
            })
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
        let pairs = PairBuilder {
            geometry,
            base,
            keys,
            options: ContinuousOptions {
                tolerance_m: settings.collision_tolerance_m,
                ..ContinuousOptions::default()
            },
            contact_penetration_m: settings.contact_penetration_m,
            failures: BuildFailures::default(),
        };
        // Each key's validator is built once here (a bad one fails now), then dropped.
        for k in 0..pairs.keys.len() {
            let _ = pairs.build(model, k)?;
        }
        // A validator keeps a few numbers per pair and a copy of the model's data.
        let validator_bytes = 96 * pairs.base.len() + 64 * (model.nq() + pairs.geometry.len());
        let validator_capacity = capacity(VALIDATOR_BUDGET_BYTES, validator_bytes);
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
        let n_sets = sets.set_ids.len();
        Ok(SystemContext {
            model,
            configuration_validator: ConfigurationValidator::new(model, &pairs.geometry),
            data,
            velocity: model.velocity_limits().as_slice().to_vec(),
            sets,
            state_set,
            target_set,
            leaf_set,
            level_target_set,
            level_parameters,
            state_projectors: BoundedCache::new(n_sets, projector_capacity),
            target_projectors: BoundedCache::new(n_sets, projector_capacity),
            path_projectors: BoundedCache::new(n_sets, projector_capacity),
            locked_projectors: Vec::new(),
            validators: BoundedCache::new(pairs.keys.len(), validator_capacity),
            pairs,
            transition_pairs,
            state_pairs,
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
        &self.pairs.geometry
    }

    /// Projectors and validators built so far (a dropped one built again counts twice):
    /// how often the bounded caches had to build.
    pub fn built_checkers(&self) -> (usize, usize, usize) {
        (
            self.state_projectors.builds() + self.target_projectors.builds(),
            self.path_projectors.builds(),
            self.validators.builds(),
        )
    }

    /// Whether `q` lies on every constraint of `state` (initial right-hand sides).
    pub fn in_state(&mut self, state: StateId, q: &[f64]) -> bool {
        let id = self.state_set[state.index()];
        let model = self.sets.model;
        match self
            .sets
            .projector(&mut self.state_projectors, &mut self.data, id)
        {
            Some(p) => matches!(p.evaluate(model, &mut self.data, q), Ok((_, None))),
            None => false,
        }
    }

    /// A collision-free check of one configuration on the pairs of `transition`.
    pub fn configuration_collides_on(
        &mut self,
        transition: TransitionId,
        q: &[f64],
    ) -> Option<CollisionPair> {
        let k = self.transition_pairs[transition.index()];
        self.configuration_on_key(k, q).err().flatten()
    }

    /// Checks one configuration on the pairs of key `k`.
    fn configuration_on_key(&mut self, k: usize, q: &[f64]) -> Result<(), Option<CollisionPair>> {
        let Some((pairs, _)) = self.pairs.validator(self.model, &mut self.validators, k) else {
            return Err(None);
        };
        self.configuration_validator
            .validate(self.sets.model, &self.pairs.geometry, pairs, q)
            .map_err(|c| Some(pair_names(&self.pairs.geometry, &c)))
    }

    fn locked_projector(&mut self, state: StateId, locked: &[usize]) -> Option<&mut Projector> {
        let pos = self
            .locked_projectors
            .iter()
            .position(|(s, l, _)| *s == state && l == locked);
        let pos = match pos {
            Some(p) => p,
            None => match self.build_locked_projector(state, locked) {
                Ok(p) => {
                    self.locked_projectors.push((state, locked.to_vec(), p));
                    self.locked_projectors.len() - 1
                }
                Err(e) => {
                    let what =
                        || format!("projector of state {} with locked joints", state.index());
                    self.sets.failures.record(what, &e);
                    return None;
                }
            },
        };
        Some(&mut self.locked_projectors[pos].2)
    }

    /// The projector of `state`'s set with the joints whose coordinates are all `locked`
    /// kept where they are.
    fn build_locked_projector(
        &mut self,
        state: StateId,
        locked: &[usize],
    ) -> Result<Projector, PlanFailure> {
        let constraints = |source| PlanFailure::Constraints { source };
        let mut set = self
            .sets
            .set(&mut self.data, self.state_set[state.index()])?;
        let level = set.add_level(set.levels()[0].threshold);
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
            .map_err(constraints)?;
            set.push(level, Constraint::parametric(std::sync::Arc::new(f)))
                .map_err(constraints)?;
        }
        Projector::with_settings(self.model, &set, self.sets.projector_settings)
            .map_err(|source| PlanFailure::Solver { source })
    }

    /// What could not be built on first use (a projector, a pair set), once each, with the
    /// reason: the edges that needed it failed. Empty for a well-formed artifact.
    pub fn build_failures(&self) -> Vec<String> {
        let sets = self.sets.failures.0.borrow();
        let pairs = self.pairs.failures.0.borrow();
        (sets.iter().chain(pairs.iter()))
            .map(|(what, why)| format!("{what}: {why}"))
            .collect()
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
            out.copy_from_slice(&self.sets.q_init);
        }
        for r in &self.environment_q {
            out[r.clone()].copy_from_slice(&self.sets.q_init[r.clone()]);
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
        let id = self.target_set[transition.index()];
        self.project_through(id, q_from, None, q)
    }

    fn project_target_on_leaf(
        &mut self,
        transition: TransitionId,
        q_from: &[f64],
        q_leaf: &[f64],
        q: &mut [f64],
    ) -> bool {
        let Some(id) = self.level_target_set[transition.index()] else {
            return self.project_target(transition, q_from, q);
        };
        let names = std::mem::take(&mut self.level_parameters[transition.index()]);
        let ok = self.project_through(id, q_from, Some((q_leaf, &names)), q);
        self.level_parameters[transition.index()] = names;
        ok
    }

    fn project_state(&mut self, state: StateId, locked: &[usize], q: &mut [f64]) -> bool {
        let model = self.model;
        let mut data = Data::new(model);
        let q_start = self.sets.q_init.clone();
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
        let id = self.leaf_set[transition.index()];
        let Some(pp) = self
            .sets
            .path_projector(&mut self.path_projectors, &mut self.data, id)
        else {
            return false;
        };
        let p = pp.projector_mut();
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
        let id = self.leaf_set[transition.index()];
        let Some(pp) = self
            .sets
            .path_projector(&mut self.path_projectors, &mut self.data, id)
        else {
            return false;
        };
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
        let id = self.leaf_set[transition.index()];
        let Some(pp) = self
            .sets
            .path_projector(&mut self.path_projectors, &mut self.data, id)
        else {
            return f64::INFINITY;
        };
        let p = pp.projector_mut();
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
        let geometry = &self.pairs.geometry;
        let Some((pairs, validator)) = self.pairs.validator(self.model, &mut self.validators, k)
        else {
            // Not reached: every validator was built once in `new`.
            let failure = PathFailure {
                t: 0.0,
                kind: PathFailureKind::SampleLimit,
                collision: None,
            };
            let v = PathValidation {
                valid_until: 0.0,
                last_clear_sample: 0.0,
                failure: Some(failure),
                samples: 0,
            };
            return (v, None);
        };
        let v = validator.validate_path(self.model, geometry, pairs, path);
        let pair = v
            .failure
            .and_then(|f| f.collision)
            .map(|c| pair_names(geometry, &c));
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
        let k = self.state_pairs[state.index()];
        self.configuration_on_key(k, q)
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
