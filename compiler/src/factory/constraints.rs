//! [`ConstraintTable`]: the named numerical constraints of a graph, created on first use.
//!
//! Names are HPP's: `"<gripper> grasps <handle>"`, `"<gripper> grasps <handle>/complement"`
//! (only when the handle's mask is partial), `"<gripper> pregrasps <handle>"`,
//! `"place_<object>"`, `"place_<object>/complement"`, `"preplace_<object>"` (only when the
//! object has contact surfaces and the environment has some), `"<object>/root_joint"` (a
//! locked joint replacing the placement complement of an object without contacts), and, for
//! humanoids (not produced by HPP's factory), `"balance_<robot>/com"` and
//! `"balance_<robot>/feet"`.

use super::{ConstraintId, GripperId, HandleId, NameArena, NameId, ObjectId};
use crate::ir::TaskIr;

/// What a constraint of the table is, by ids (see [`agimus_runtime::artifact::ConstraintKind`]
/// for the precise definitions the artifact carries).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FactoryConstraint {
    /// Grasp of a handle by a gripper.
    Grasp(GripperId, HandleId),
    /// The coordinates a partial grasp leaves free.
    GraspComplement(GripperId, HandleId),
    /// Pregrasp of a handle by a gripper.
    Pregrasp(GripperId, HandleId),
    /// Placement of an object on the environment contacts.
    Placement(ObjectId),
    /// Placement complement (x, y, yaw on the support).
    PlacementComplement(ObjectId),
    /// Preplacement of an object.
    Preplacement(ObjectId),
    /// Locked root joint of an object with no contact surface.
    LockedRoot(ObjectId),
    /// Centre of mass of the robot of `TaskIr::balance[i]` over its feet.
    BalanceCom(u16),
    /// Feet of the robot of `TaskIr::balance[i]` fixed.
    BalanceFeet(u16),
}

/// The constraints of a graph, each created once, in order of first use.
#[derive(Clone, Debug)]
pub struct ConstraintTable {
    handles: usize,
    kinds: Vec<FactoryConstraint>,
    names: Vec<NameId>,
    /// Name storage of the constraint names.
    pub arena: NameArena,
    grasp: Vec<Option<ConstraintId>>,
    grasp_complement: Vec<Option<ConstraintId>>,
    pregrasp: Vec<Option<ConstraintId>>,
    placement: Vec<Option<ConstraintId>>,
    placement_complement: Vec<Option<ConstraintId>>,
    preplacement: Vec<Option<ConstraintId>>,
    balance: Vec<(ConstraintId, ConstraintId)>,
}

impl ConstraintTable {
    /// An empty table for a task (balance constraints are created at once, in order).
    pub fn new(ir: &TaskIr) -> Self {
        let gh = ir.grippers.len() * ir.handles.len();
        let objects = ir.objects.len();
        let mut table = ConstraintTable {
            handles: ir.handles.len(),
            kinds: Vec::new(),
            names: Vec::new(),
            arena: NameArena::default(),
            grasp: vec![None; gh],
            grasp_complement: vec![None; gh],
            pregrasp: vec![None; gh],
            placement: vec![None; objects],
            placement_complement: vec![None; objects],
            preplacement: vec![None; objects],
            balance: Vec::new(),
        };
        for (i, b) in ir.balance.iter().enumerate() {
            let com = table.add(
                FactoryConstraint::BalanceCom(i as u16),
                format_args!("balance_{}/com", b.robot),
            );
            let feet = table.add(
                FactoryConstraint::BalanceFeet(i as u16),
                format_args!("balance_{}/feet", b.robot),
            );
            table.balance.push((com, feet));
        }
        table
    }

    fn add(&mut self, kind: FactoryConstraint, name: std::fmt::Arguments<'_>) -> ConstraintId {
        let id = ConstraintId(self.kinds.len() as u32);
        self.kinds.push(kind);
        let name = self.arena.push_fmt(name);
        self.names.push(name);
        id
    }

    /// Number of constraints.
    pub fn len(&self) -> usize {
        self.kinds.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.kinds.is_empty()
    }

    /// The kind of a constraint.
    pub fn kind(&self, id: ConstraintId) -> FactoryConstraint {
        self.kinds[id.index()]
    }

    /// The name of a constraint.
    pub fn name(&self, id: ConstraintId) -> &str {
        self.arena.get(self.names[id.index()])
    }

    /// All constraints in creation order.
    pub fn iter(&self) -> impl Iterator<Item = (ConstraintId, FactoryConstraint)> + '_ {
        self.kinds
            .iter()
            .enumerate()
            .map(|(i, k)| (ConstraintId(i as u32), *k))
    }

    /// The balance constraints `(com, feet)` of every humanoid.
    pub fn balance(&self) -> &[(ConstraintId, ConstraintId)] {
        &self.balance
    }

    /// The grasp constraint of `(g, h)`, `None` when the handle's mask is all false.
    pub fn grasp(&mut self, ir: &TaskIr, g: GripperId, h: HandleId) -> Option<ConstraintId> {
        let k = g.index() * self.handles + h.index();
        if self.grasp[k].is_none() && ir.handles[h.index()].mask.iter().any(|&m| m) {
            let gn = &ir.grippers[g.index()].name;
            let hn = &ir.handles[h.index()].name;
            self.grasp[k] = Some(self.add(
                FactoryConstraint::Grasp(g, h),
                format_args!("{gn} grasps {hn}"),
            ));
        }
        self.grasp[k]
    }

    /// The grasp complement of `(g, h)`, `None` when the mask is full.
    pub fn grasp_complement(
        &mut self,
        ir: &TaskIr,
        g: GripperId,
        h: HandleId,
    ) -> Option<ConstraintId> {
        let k = g.index() * self.handles + h.index();
        if self.grasp_complement[k].is_none() && ir.handles[h.index()].mask.iter().any(|&m| !m) {
            let gn = &ir.grippers[g.index()].name;
            let hn = &ir.handles[h.index()].name;
            self.grasp_complement[k] = Some(self.add(
                FactoryConstraint::GraspComplement(g, h),
                format_args!("{gn} grasps {hn}/complement"),
            ));
        }
        self.grasp_complement[k]
    }

    /// The pregrasp constraint of `(g, h)`, `None` when the handle's mask is all false.
    pub fn pregrasp(&mut self, ir: &TaskIr, g: GripperId, h: HandleId) -> Option<ConstraintId> {
        let k = g.index() * self.handles + h.index();
        if self.pregrasp[k].is_none() && ir.handles[h.index()].mask.iter().any(|&m| m) {
            let gn = &ir.grippers[g.index()].name;
            let hn = &ir.handles[h.index()].name;
            self.pregrasp[k] = Some(self.add(
                FactoryConstraint::Pregrasp(g, h),
                format_args!("{gn} pregrasps {hn}"),
            ));
        }
        self.pregrasp[k]
    }

    fn has_placement(ir: &TaskIr, o: ObjectId) -> bool {
        !ir.objects[o.index()].contacts.is_empty() && !ir.environment_contacts.is_empty()
    }

    /// The placement of an object, `None` without contact surfaces.
    pub fn placement(&mut self, ir: &TaskIr, o: ObjectId) -> Option<ConstraintId> {
        if self.placement[o.index()].is_none() && Self::has_placement(ir, o) {
            let on = &ir.objects[o.index()].name;
            self.placement[o.index()] =
                Some(self.add(FactoryConstraint::Placement(o), format_args!("place_{on}")));
        }
        self.placement[o.index()]
    }

    /// The placement complement of an object (its locked root joint without contact
    /// surfaces); always present.
    pub fn placement_complement(&mut self, ir: &TaskIr, o: ObjectId) -> ConstraintId {
        if let Some(id) = self.placement_complement[o.index()] {
            return id;
        }
        let on = &ir.objects[o.index()].name;
        let id = if Self::has_placement(ir, o) {
            self.add(
                FactoryConstraint::PlacementComplement(o),
                format_args!("place_{on}/complement"),
            )
        } else {
            self.add(
                FactoryConstraint::LockedRoot(o),
                format_args!("{on}/root_joint"),
            )
        };
        self.placement_complement[o.index()] = Some(id);
        id
    }

    /// The preplacement of an object, `None` without contact surfaces.
    pub fn preplacement(&mut self, ir: &TaskIr, o: ObjectId) -> Option<ConstraintId> {
        if self.preplacement[o.index()].is_none() && Self::has_placement(ir, o) {
            let on = &ir.objects[o.index()].name;
            self.preplacement[o.index()] = Some(self.add(
                FactoryConstraint::Preplacement(o),
                format_args!("preplace_{on}"),
            ));
        }
        self.preplacement[o.index()]
    }
}
