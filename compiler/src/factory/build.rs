//! `build_graph`: states, transitions and constraints from the grasp enumeration.
//!
//! For each kept grasp vector S: a grasp state named `"g1 grasps h1 : g2 grasps h2"` (or
//! `"free"`), whose constraints (its *manifold*) are the grasps of S, the placement of every
//! object not held and the balance constraints, and whose *foliation* is the grasp
//! complements (partial masks) and placement complements; a loop `"Loop | <abbr>"`
//! (weight 0, path constraints = the foliation).
//!
//! For each grasp edge S -> S' = S + (g, h) (object o of h), as hpp-python's factory:
//! - if o rests (nobody holds it in S): waypoints `_pregrasp` (placement + pregrasp + rest
//!   of S), `_intersec` (placement + grasp + rest), `_preplace` (preplacement + grasp +
//!   rest); otherwise only `_pregrasp`. Waypoint states are named after the forward edge.
//! - forward `"g > h | <abbr S>"` and backward `"g < h | <abbr S'>"` waypoint transitions,
//!   weight 1, contained in S, with sub-transitions `_01 _12 ...` / `... _21 _10`, weight -1;
//!   the first `M = 2` sub-transitions (up to the grasp) lie in S with S's foliation, the
//!   others in S' with S''s foliation; `_12`/`_21` also carry the new grasp's complement; every
//!   sub-transition but the first of its chain is short. With `preplace_guide` (HPP's
//!   `setPreplaceGuide`), the intersection-preplacement sub-transitions also carry the
//!   object's placement complement.
//! - where S and S' are both foliated, level-set transitions `"<fwd>_ls"` (and `"<bwd>_ls"`
//!   when o rests), weight 10, whose first sub-transition is a level-set sub-transition
//!   (`_01_ls`, `_43_ls`) with condition/parameter constraints as HPP sets them.

use agimus_runtime::artifact::{StepKind, TransitionKind, WaypointKind};

use super::{
    enumerate_grasps, ConstraintId, ConstraintTable, FactoryError, Graph, GraspEnumeration,
    GraspState, GripperId, HandleId, NameArena, ObjectId, PoolRange, RuleSet, State, StateId,
    StateKind, Transition, TransitionId, NO_HANDLE,
};
use crate::ir::TaskIr;

/// Builds the constraint graph of a task (feature `test-support`; the product builds graphs
/// through [`crate::compile`]).
#[cfg(feature = "test-support")]
pub fn build_graph(ir: &TaskIr) -> Result<Graph, FactoryError> {
    build_graph_pruned(ir, &[])
}

/// Builds the constraint graph of a task without the states that hold every grasp of one of
/// `pruned` (gripper and handle names; see [`RuleSet::with_pruned`]).
pub(crate) fn build_graph_pruned(
    ir: &TaskIr,
    pruned: &[Vec<(String, String)>],
) -> Result<Graph, FactoryError> {
    let handle_object = check_task(ir)?;
    let rules = RuleSet::new(ir)?.with_pruned(ir, pruned)?;
    let grasps = enumerate_grasps(ir.grippers.len(), ir.handles.len(), &rules)?;
    Ok(Builder::new(ir, grasps, handle_object).run())
}

/// Checks what the factory relies on; returns the object of each handle.
fn check_task(ir: &TaskIr) -> Result<Vec<ObjectId>, FactoryError> {
    let limit = (NO_HANDLE - 1) as usize;
    for (what, count) in [
        ("grippers", ir.grippers.len()),
        ("handles", ir.handles.len()),
        ("objects", ir.objects.len()),
    ] {
        if count > limit {
            return Err(FactoryError::TooMany {
                what,
                count,
                max: limit,
            });
        }
    }
    fn unique<'a>(
        what: &'static str,
        names: impl Iterator<Item = &'a String>,
    ) -> Result<(), FactoryError> {
        let mut seen = std::collections::HashSet::new();
        for n in names {
            if !seen.insert(n) {
                return Err(FactoryError::DuplicateName {
                    what,
                    name: n.clone(),
                });
            }
        }
        Ok(())
    }
    unique("gripper", ir.grippers.iter().map(|g| &g.name))?;
    unique("handle", ir.handles.iter().map(|h| &h.name))?;
    unique("object", ir.objects.iter().map(|o| &o.name))?;
    let mut owner = vec![None; ir.handles.len()];
    for (oi, object) in ir.objects.iter().enumerate() {
        for &index in &object.handles {
            match ir.handles.get(index) {
                Some(h) if h.object == object.name && owner[index].is_none() => {
                    owner[index] = Some(ObjectId(oi as u16));
                }
                _ => {
                    return Err(FactoryError::BadHandleIndex {
                        object: object.name.clone(),
                        index,
                    })
                }
            }
        }
    }
    let mut handle_object = Vec::with_capacity(ir.handles.len());
    for (hi, o) in owner.into_iter().enumerate() {
        match o {
            Some(o) => handle_object.push(o),
            None => {
                return Err(FactoryError::OrphanHandle {
                    handle: ir.handles[hi].name.clone(),
                })
            }
        }
        if !ir.handles[hi].mask.iter().any(|&m| m) {
            return Err(FactoryError::EmptyMask {
                handle: ir.handles[hi].name.clone(),
            });
        }
    }
    Ok(handle_object)
}

/// The role of a state in a waypoint chain.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Start,
    Pregrasp,
    Intersec,
    Preplace,
    End,
}

fn forward_step(a: Role, b: Role) -> StepKind {
    match (a, b) {
        (Role::Start, _) => StepKind::ToPregrasp,
        (Role::Pregrasp, _) => StepKind::Approach,
        (Role::Intersec, _) => StepKind::Lift,
        _ => StepKind::Depart,
    }
}

fn backward_step(a: Role, b: Role) -> StepKind {
    // `a` is the state the backward sub-transition leaves.
    match (a, b) {
        (_, Role::Start) => StepKind::Retreat,
        (_, Role::Pregrasp) => StepKind::Release,
        (_, Role::Intersec) => StepKind::Lower,
        _ => StepKind::ToPreplace,
    }
}

struct Builder<'a> {
    ir: &'a TaskIr,
    g: Graph,
    scratch: String,
    list: Vec<ConstraintId>,
    manifold: Vec<ConstraintId>,
    object_held: Vec<bool>,
}

impl<'a> Builder<'a> {
    fn new(ir: &'a TaskIr, grasps: GraspEnumeration, handle_object: Vec<ObjectId>) -> Self {
        // Exact sizes: one pass over the edges.
        let mut waypoint_states = 0usize;
        let mut transitions = grasps.len();
        for e in &grasps.edges {
            let placed = !Self::object_held_in(&grasps, &handle_object, e.from as usize, e.handle);
            let n = if placed { 3 } else { 1 };
            waypoint_states += n;
            transitions += 2 * (n + 2) + 2;
        }
        let states = grasps.len() + waypoint_states;
        let names = NameArena::with_capacity(states + transitions, (states + transitions) * 64);
        let g = Graph {
            names,
            constraints: ConstraintTable::new(ir),
            grasp_states: Vec::with_capacity(grasps.len()),
            states: Vec::with_capacity(states),
            transitions: Vec::with_capacity(transitions),
            constraint_pool: Vec::with_capacity(states * 4 + transitions * 2),
            transition_pool: Vec::with_capacity(grasps.edges.len() * 14),
            handle_object,
            grasps,
        };
        Builder {
            ir,
            g,
            scratch: String::with_capacity(256),
            list: Vec::with_capacity(64),
            manifold: Vec::with_capacity(64),
            object_held: vec![false; ir.objects.len()],
        }
    }

    fn object_held_in(
        grasps: &GraspEnumeration,
        handle_object: &[ObjectId],
        v: usize,
        handle: u16,
    ) -> bool {
        let o = handle_object[handle as usize];
        grasps
            .vector(v)
            .iter()
            .any(|&h| h != NO_HANDLE && handle_object[h as usize] == o)
    }

    fn push_list(&mut self) -> PoolRange {
        let start = self.g.constraint_pool.len() as u32;
        self.g.constraint_pool.extend_from_slice(&self.list);
        PoolRange {
            start,
            len: self.list.len() as u32,
        }
    }

    fn push_name(&mut self) -> super::NameId {
        self.g.names.push(&self.scratch)
    }

    fn run(mut self) -> Graph {
        for v in 0..self.g.grasps.len() {
            self.grasp_state(v);
        }
        for v in 0..self.g.grasps.len() {
            self.loop_transition(v);
        }
        for e in 0..self.g.grasps.edges.len() {
            self.grasp_transitions(e);
        }
        self.apply_weights();
        self.g
    }

    /// The task's transition weights: the last pattern matching a transition's name sets
    /// its weight (sub-transitions, weight -1, are never chosen and keep it).
    fn apply_weights(&mut self) {
        let patterns: Vec<(regex::Regex, i8)> = self
            .ir
            .settings
            .transition_weights
            .iter()
            .filter_map(|(p, w)| crate::spec::full_match_regex(p).ok().map(|r| (r, *w)))
            .collect();
        if patterns.is_empty() {
            return;
        }
        for t in &mut self.g.transitions {
            if t.weight < 0 {
                continue;
            }
            let name = self.g.names.get(t.name);
            if let Some((_, w)) = patterns.iter().rev().find(|(r, _)| r.is_match(name)) {
                t.weight = *w;
            }
        }
    }

    fn grasp_state(&mut self, v: usize) {
        use std::fmt::Write;
        let ir = self.ir;
        self.object_held.fill(false);
        for &h in self.g.grasps.vector(v) {
            if h != NO_HANDLE {
                self.object_held[self.g.handle_object[h as usize].index()] = true;
            }
        }
        // Name and abbreviation.
        self.scratch.clear();
        let mut first = true;
        for (gi, &h) in self.g.grasps.vector(v).iter().enumerate() {
            if h != NO_HANDLE {
                if !first {
                    self.scratch.push_str(" : ");
                }
                first = false;
                let _ = write!(
                    self.scratch,
                    "{} grasps {}",
                    ir.grippers[gi].name, ir.handles[h as usize].name
                );
            }
        }
        if first {
            self.scratch.push_str("free");
        }
        let name = self.push_name();
        self.scratch.clear();
        let mut first = true;
        for (gi, &h) in self.g.grasps.vector(v).iter().enumerate() {
            if h != NO_HANDLE {
                if !first {
                    self.scratch.push(':');
                }
                first = false;
                let _ = write!(self.scratch, "{gi}-{h}");
            }
        }
        if first {
            self.scratch.push('f');
        }
        let abbr = self.push_name();
        // Manifold.
        self.list.clear();
        for gi in 0..ir.grippers.len() {
            let h = self.g.grasps.vector(v)[gi];
            if h != NO_HANDLE {
                if let Some(c) = self
                    .g
                    .constraints
                    .grasp(ir, GripperId(gi as u16), HandleId(h))
                {
                    self.list.push(c);
                }
            }
        }
        for oi in 0..ir.objects.len() {
            if !self.object_held[oi] {
                if let Some(c) = self.g.constraints.placement(ir, ObjectId(oi as u16)) {
                    self.list.push(c);
                }
            }
        }
        for i in 0..self.g.constraints.balance().len() {
            let (com, feet) = self.g.constraints.balance()[i];
            self.list.push(com);
            self.list.push(feet);
        }
        let manifold = self.push_list();
        // Foliation.
        self.list.clear();
        for gi in 0..ir.grippers.len() {
            let h = self.g.grasps.vector(v)[gi];
            if h != NO_HANDLE {
                if let Some(c) =
                    self.g
                        .constraints
                        .grasp_complement(ir, GripperId(gi as u16), HandleId(h))
                {
                    self.list.push(c);
                }
            }
        }
        for oi in 0..ir.objects.len() {
            if !self.object_held[oi] {
                let c = self
                    .g
                    .constraints
                    .placement_complement(ir, ObjectId(oi as u16));
                self.list.push(c);
            }
        }
        let foliation = self.push_list();
        let state = StateId(self.g.states.len() as u32);
        self.g.states.push(State {
            name,
            grasps: v as u32,
            constraints: manifold,
            kind: StateKind::Grasp,
        });
        self.g.grasp_states.push(GraspState {
            state,
            abbr,
            manifold,
            foliation,
        });
    }

    fn loop_transition(&mut self, v: usize) {
        let gs = self.g.grasp_states[v];
        self.scratch.clear();
        self.scratch.push_str("Loop | ");
        self.scratch.push_str(self.g.names.get(gs.abbr));
        let name = self.push_name();
        self.g.transitions.push(Transition {
            name,
            kind: TransitionKind::Loop,
            from: gs.state,
            to: gs.state,
            containing: gs.state,
            weight: 0,
            short: false,
            step: Some(StepKind::Transit),
            grasp: None,
            waypoints: PoolRange::default(),
            path_constraints: gs.foliation,
            level_set: None,
        });
    }

    fn push_transition(&mut self, t: Transition) -> TransitionId {
        let id = TransitionId(self.g.transitions.len() as u32);
        self.g.transitions.push(t);
        id
    }

    /// `list = a - b` (as sets, keeping `a`'s order).
    fn difference(&mut self, a: PoolRange, b: PoolRange) -> PoolRange {
        self.list.clear();
        for &c in &self.g.constraint_pool[a.range()] {
            if !self.g.constraint_pool[b.range()].contains(&c) {
                self.list.push(c);
            }
        }
        self.push_list()
    }

    fn grasp_transitions(&mut self, e: usize) {
        use std::fmt::Write;
        let ir = self.ir;
        let edge = self.g.grasps.edges[e];
        let sf = self.g.grasp_states[edge.from as usize];
        let st = self.g.grasp_states[edge.to as usize];
        let (g, h) = (GripperId(edge.gripper), HandleId(edge.handle));
        let o = self.g.handle_object[h.index()];
        let no_place = Self::object_held_in(
            &self.g.grasps,
            &self.g.handle_object,
            edge.from as usize,
            edge.handle,
        );
        let table = &mut self.g.constraints;
        let gc = table.grasp(ir, g, h);
        let gcc = table.grasp_complement(ir, g, h);
        let pgc = table.pregrasp(ir, g, h);
        let (pc, ppc) = if no_place {
            (None, None)
        } else {
            (table.placement(ir, o), table.preplacement(ir, o))
        };
        let pregrasp = pgc.is_some();
        let intersec = gc.is_some() && pc.is_some();
        let preplace = ppc.is_some();
        let n_waypoints = pregrasp as usize + intersec as usize + preplace as usize;
        let n_sub = n_waypoints + 1;
        let crossed = sf.foliation.len > 0 && st.foliation.len > 0;
        // HPP's `preplaceGuide`: the placement complement also holds from the intersection
        // to the preplacement waypoint.
        let guide = (ir.settings.preplace_guide && intersec && preplace)
            .then(|| table.placement_complement(ir, o));
        let guided_step = pregrasp as usize + intersec as usize;
        let gripper = &ir.grippers[g.index()].name;
        let handle = &ir.handles[h.index()].name;

        // Names of the two waypoint transitions; the forward one names the waypoints.
        self.scratch.clear();
        let _ = write!(
            self.scratch,
            "{gripper} > {handle} | {}",
            self.g.names.get(sf.abbr)
        );
        let fwd_name = self.push_name();
        self.scratch.clear();
        let _ = write!(
            self.scratch,
            "{gripper} < {handle} | {}",
            self.g.names.get(st.abbr)
        );
        let bwd_name = self.push_name();

        let parent = |name, kind, from, to, weight| Transition {
            name,
            kind,
            from,
            to,
            containing: sf.state,
            weight,
            short: false,
            step: None,
            grasp: Some((g, h)),
            waypoints: PoolRange::default(),
            path_constraints: PoolRange::default(),
            level_set: None,
        };
        let fwd = self.push_transition(parent(
            fwd_name,
            TransitionKind::Grasp,
            sf.state,
            st.state,
            1,
        ));
        let bwd = self.push_transition(parent(
            bwd_name,
            TransitionKind::Release,
            st.state,
            sf.state,
            1,
        ));
        let fwd_ls = if crossed {
            self.scratch.clear();
            self.scratch.push_str(self.g.names.get(fwd_name));
            self.scratch.push_str("_ls");
            let n = self.push_name();
            Some(self.push_transition(parent(
                n,
                TransitionKind::GraspLevelSet,
                sf.state,
                st.state,
                10,
            )))
        } else {
            None
        };
        let bwd_ls = if crossed && !no_place {
            self.scratch.clear();
            self.scratch.push_str(self.g.names.get(bwd_name));
            self.scratch.push_str("_ls");
            let n = self.push_name();
            Some(self.push_transition(parent(
                n,
                TransitionKind::ReleaseLevelSet,
                st.state,
                sf.state,
                10,
            )))
        } else {
            None
        };

        // Waypoint states: manifold = sf.manifold - pc.
        self.manifold.clear();
        for &c in &self.g.constraint_pool[sf.manifold.range()] {
            if Some(c) != pc {
                self.manifold.push(c);
            }
        }
        let mut states = [sf.state; 5];
        let mut roles = [Role::Start; 5];
        let mut k = 1;
        let waypoint_kinds = [
            (
                pregrasp,
                WaypointKind::Pregrasp,
                "_pregrasp",
                Role::Pregrasp,
            ),
            (
                intersec,
                WaypointKind::Intersec,
                "_intersec",
                Role::Intersec,
            ),
            (
                preplace,
                WaypointKind::Preplace,
                "_preplace",
                Role::Preplace,
            ),
        ];
        for (present, kind, suffix, role) in waypoint_kinds {
            if !present {
                continue;
            }
            self.list.clear();
            match kind {
                WaypointKind::Pregrasp => {
                    self.list.extend(pc);
                    self.list.extend(pgc);
                }
                WaypointKind::Intersec => {
                    self.list.extend(pc);
                    self.list.extend(gc);
                }
                WaypointKind::Preplace => {
                    self.list.extend(ppc);
                    self.list.extend(gc);
                }
            }
            for &c in &self.manifold {
                if !self.list.contains(&c) {
                    self.list.push(c);
                }
            }
            let constraints = self.push_list();
            self.scratch.clear();
            self.scratch.push_str(self.g.names.get(fwd_name));
            self.scratch.push_str(suffix);
            let name = self.push_name();
            let id = StateId(self.g.states.len() as u32);
            self.g.states.push(State {
                name,
                grasps: if kind == WaypointKind::Pregrasp {
                    edge.from
                } else {
                    edge.to
                },
                constraints,
                kind: StateKind::Waypoint {
                    transition: fwd,
                    kind,
                },
            });
            states[k] = id;
            roles[k] = role;
            k += 1;
        }
        states[k] = st.state;
        roles[k] = Role::End;

        // Sub-transitions.
        let m = if gc.is_none() {
            0
        } else {
            1 + pregrasp as usize
        };
        let mut fwd_subs = [TransitionId(0); 5];
        let mut bwd_subs = [TransitionId(0); 5];
        let mut fwd_ls_sub = None;
        let mut bwd_ls_sub = None;
        for i in 0..n_sub {
            let (containing, base) = if i < m {
                (sf.state, sf.foliation)
            } else {
                (st.state, st.foliation)
            };
            let extra = match (i, gcc, guide) {
                (1, Some(c), _) => Some(c),
                (k, _, Some(c)) if k == guided_step => Some(c),
                _ => None,
            };
            let path = match extra {
                Some(c) => {
                    self.list.clear();
                    self.list
                        .extend_from_slice(&self.g.constraint_pool[base.range()]);
                    if !self.list.contains(&c) {
                        self.list.push(c);
                    }
                    self.push_list()
                }
                None => base,
            };
            self.scratch.clear();
            self.scratch.push_str(self.g.names.get(fwd_name));
            let _ = write!(self.scratch, "_{}{}", i, i + 1);
            let name = self.push_name();
            fwd_subs[i] = self.push_transition(Transition {
                name,
                kind: TransitionKind::Step,
                from: states[i],
                to: states[i + 1],
                containing,
                weight: -1,
                short: i >= 1,
                step: Some(forward_step(roles[i], roles[i + 1])),
                grasp: Some((g, h)),
                waypoints: PoolRange::default(),
                path_constraints: path,
                level_set: None,
            });
            self.scratch.clear();
            self.scratch.push_str(self.g.names.get(bwd_name));
            let _ = write!(self.scratch, "_{}{}", i + 1, i);
            let name = self.push_name();
            bwd_subs[i] = self.push_transition(Transition {
                name,
                kind: TransitionKind::Step,
                from: states[i + 1],
                to: states[i],
                containing,
                weight: -1,
                short: i + 2 <= n_sub,
                step: Some(backward_step(roles[i + 1], roles[i])),
                grasp: Some((g, h)),
                waypoints: PoolRange::default(),
                path_constraints: path,
                level_set: None,
            });
            if crossed && i == 0 {
                let condition = self.difference(st.manifold, sf.manifold);
                let parameter = self.difference(st.foliation, sf.foliation);
                self.scratch.clear();
                self.scratch.push_str(self.g.names.get(fwd_name));
                self.scratch.push_str("_01_ls");
                let name = self.push_name();
                fwd_ls_sub = Some(self.push_transition(Transition {
                    name,
                    kind: TransitionKind::LevelSetStep,
                    from: states[0],
                    to: states[1],
                    containing: sf.state,
                    weight: -1,
                    short: false,
                    step: Some(forward_step(roles[0], roles[1])),
                    grasp: Some((g, h)),
                    waypoints: PoolRange::default(),
                    path_constraints: sf.foliation,
                    level_set: Some((condition, parameter)),
                }));
            }
            if crossed && !no_place && i == n_sub - 1 {
                let condition = sf.manifold;
                let parameter = self.difference(sf.foliation, st.foliation);
                self.scratch.clear();
                self.scratch.push_str(self.g.names.get(bwd_name));
                let _ = write!(self.scratch, "_{}{}_ls", i + 1, i);
                let name = self.push_name();
                bwd_ls_sub = Some(self.push_transition(Transition {
                    name,
                    kind: TransitionKind::LevelSetStep,
                    from: states[i + 1],
                    to: states[i],
                    containing: st.state,
                    weight: -1,
                    short: false,
                    step: Some(backward_step(roles[i + 1], roles[i])),
                    grasp: Some((g, h)),
                    waypoints: PoolRange::default(),
                    path_constraints: st.foliation,
                    level_set: Some((condition, parameter)),
                }));
            }
        }

        // Sub-transition lists.
        let pool = &mut self.g.transition_pool;
        let chain = |pool: &mut Vec<TransitionId>,
                     items: &mut dyn Iterator<Item = TransitionId>| {
            let start = pool.len() as u32;
            pool.extend(items);
            PoolRange {
                start,
                len: pool.len() as u32 - start,
            }
        };
        let fwd_range = chain(pool, &mut fwd_subs[..n_sub].iter().copied());
        let bwd_range = chain(pool, &mut bwd_subs[..n_sub].iter().rev().copied());
        self.g.transitions[fwd.index()].waypoints = fwd_range;
        self.g.transitions[bwd.index()].waypoints = bwd_range;
        if let (Some(t), Some(first)) = (fwd_ls, fwd_ls_sub) {
            let r = chain(
                pool,
                &mut std::iter::once(first).chain(fwd_subs[1..n_sub].iter().copied()),
            );
            self.g.transitions[t.index()].waypoints = r;
        }
        if let (Some(t), Some(first)) = (bwd_ls, bwd_ls_sub) {
            let r = chain(
                pool,
                &mut std::iter::once(first).chain(bwd_subs[..n_sub - 1].iter().rev().copied()),
            );
            self.g.transitions[t.index()].waypoints = r;
        }
    }
}
