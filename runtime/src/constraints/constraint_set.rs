//! [`ConstraintSet`]: constraints grouped in priority levels, evaluated together.
//!
//! Conventions: level 0 has the highest priority; a lower level is solved in the null space
//! of the levels above it. The stacked error and Jacobian list the levels in order, the
//! constraints of a level in insertion order. Each level has an error threshold (Euclidean
//! norm of its stacked error, in the constraints' units) under which it is satisfied, and may
//! be *optional* (its error is reduced when possible but does not decide success, like
//! HPP's last optional level). Evaluation updates the kinematics once per configuration for
//! the union of the functions' [`Requirements`]; nothing allocates.

use std::ops::Range;

use nalgebra::DMatrix;

use super::{
    update_kinematics, update_subtree_masses, Constraint, ConstraintError, Requirements, Workspace,
};
use crate::model::{Data, Model};

/// Default error threshold of a level (norm of its error).
pub const DEFAULT_ERROR_THRESHOLD: f64 = 1e-6;

/// One priority level.
#[derive(Clone, Debug)]
pub struct PriorityLevel {
    /// Its constraints, in order.
    pub constraints: Vec<Constraint>,
    /// Error threshold: satisfied when the norm of the level's error is at most this.
    pub threshold: f64,
    /// Whether success ignores this level.
    pub optional: bool,
}

/// Constraints in priority levels; see the module doc.
#[derive(Clone, Debug)]
pub struct ConstraintSet {
    nq: usize,
    nv: usize,
    levels: Vec<PriorityLevel>,
    requirements: Requirements,
}

impl ConstraintSet {
    /// An empty set for `model`.
    pub fn new(model: &Model) -> ConstraintSet {
        ConstraintSet {
            nq: model.nq(),
            nv: model.nv(),
            levels: Vec::new(),
            requirements: Requirements::default(),
        }
    }

    /// Appends a (required) level with error threshold `threshold`; returns its index.
    pub fn add_level(&mut self, threshold: f64) -> usize {
        self.levels.push(PriorityLevel {
            constraints: Vec::new(),
            threshold,
            optional: false,
        });
        self.levels.len() - 1
    }

    /// Appends an optional level (see the module doc); returns its index.
    pub fn add_optional_level(&mut self, threshold: f64) -> usize {
        let l = self.add_level(threshold);
        self.levels[l].optional = true;
        l
    }

    /// Adds `constraint` to level `level`.
    pub fn push(&mut self, level: usize, constraint: Constraint) -> Result<(), ConstraintError> {
        let levels = self.levels.len();
        if constraint.function().nv() != self.nv {
            return Err(ConstraintError::ModelMismatch {
                constraint: constraint.name().to_owned(),
                expected: constraint.function().nv(),
                found: self.nv,
            });
        }
        let slot = self
            .levels
            .get_mut(level)
            .ok_or(ConstraintError::NoSuchLevel { level, levels })?;
        self.requirements = self
            .requirements
            .union(constraint.function().requirements());
        slot.constraints.push(constraint);
        Ok(())
    }

    /// The levels.
    pub fn levels(&self) -> &[PriorityLevel] {
        &self.levels
    }

    /// Mutable access to the levels (to change thresholds or right-hand sides).
    pub fn levels_mut(&mut self) -> &mut [PriorityLevel] {
        &mut self.levels
    }

    /// Every constraint with its level, in stacking order.
    pub fn constraints(&self) -> impl Iterator<Item = (usize, &Constraint)> {
        self.levels
            .iter()
            .enumerate()
            .flat_map(|(l, lv)| lv.constraints.iter().map(move |c| (l, c)))
    }

    /// The constraint named `name`, if any (first match in stacking order).
    pub fn find_mut(&mut self, name: &str) -> Option<&mut Constraint> {
        self.levels
            .iter_mut()
            .flat_map(|l| l.constraints.iter_mut())
            .find(|c| c.name() == name)
    }

    /// nq of the model the set is for.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// nv of the model the set is for.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Number of error rows of every level.
    pub fn level_sizes(&self) -> Vec<usize> {
        self.levels
            .iter()
            .map(|l| {
                l.constraints
                    .iter()
                    .map(|c| c.function().error_size())
                    .sum()
            })
            .collect()
    }

    /// Total number of error rows.
    pub fn error_size(&self) -> usize {
        self.constraints()
            .map(|(_, c)| c.function().error_size())
            .sum()
    }

    /// The rows of every constraint in the stacked error, in stacking order.
    pub fn constraint_rows(&self) -> Vec<Range<usize>> {
        let mut start = 0;
        self.constraints()
            .map(|(_, c)| {
                let r = start..start + c.function().error_size();
                start = r.end;
                r
            })
            .collect()
    }

    /// What the set's functions read from the data.
    pub fn requirements(&self) -> Requirements {
        self.requirements
    }

    fn check_q(&self, q: &[f64]) -> Result<(), ConstraintError> {
        if q.len() != self.nq {
            return Err(ConstraintError::DimensionMismatch {
                what: "configuration",
                expected: self.nq,
                found: q.len(),
            });
        }
        Ok(())
    }

    /// Sets the right-hand side of every parametric constraint to its value at `q`.
    pub fn set_rhs_from_configuration(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
    ) -> Result<(), ConstraintError> {
        self.set_rhs_from_configuration_if(model, data, q, |_| true)
    }

    /// Sets the right-hand side of the parametric constraints that `select` picks to their
    /// value at `q` (the others keep theirs), e.g. locked joints at goal values while the
    /// feet keep the start's leaf.
    pub fn set_rhs_from_configuration_if(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        select: impl Fn(&Constraint) -> bool,
    ) -> Result<(), ConstraintError> {
        self.set_rhs_where(model, data, q, |c| c.is_parametric() && select(c))
    }

    /// Sets the right-hand side of *every* constraint (parametric or not) to its value at
    /// `q`, so that `q` satisfies the set.
    pub fn set_all_rhs_from_configuration(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
    ) -> Result<(), ConstraintError> {
        self.set_rhs_where(model, data, q, |_| true)
    }

    /// Sets the right-hand side of the constraints `select` picks to their value at `q`.
    fn set_rhs_where(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        select: impl Fn(&Constraint) -> bool,
    ) -> Result<(), ConstraintError> {
        self.check_q(q)?;
        update_kinematics(model, data, q, self.requirements);
        for c in self
            .levels
            .iter_mut()
            .flat_map(|l| l.constraints.iter_mut())
        {
            if select(c) {
                let f = c.function().clone();
                f.value(model, data, q, c.rhs_mut());
            }
        }
        Ok(())
    }

    /// Writes the stacked error at `q` (length [`Self::error_size`]); updates `data`.
    ///
    /// # Panics
    /// If `q` or `error` have the wrong length (this is the inner loop; see
    /// [`Self::error_size`]).
    pub fn evaluate(&self, model: &Model, data: &mut Data, q: &[f64], error: &mut [f64]) {
        update_kinematics(model, data, q, self.requirements);
        self.errors_at(model, data, q, error, None);
    }

    /// [`Self::evaluate`] with `data`'s forward kinematics already up to date at `q` (the
    /// centre-of-mass quantities are updated when a constraint needs them).
    ///
    /// # Panics
    /// As [`Self::evaluate`].
    pub fn evaluate_with_kinematics(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        error: &mut [f64],
    ) {
        if self.requirements.center_of_mass {
            update_subtree_masses(model, data);
        }
        self.errors_at(model, data, q, error, None);
    }

    /// [`Self::evaluate_with_kinematics`] for the constraints `i` (stacking order) with
    /// `only[i]` true; the rows of the others are left as they were (a solver that changed
    /// only coordinates they do not depend on keeps their errors). The centre-of-mass
    /// quantities are updated when a selected constraint needs them.
    ///
    /// # Panics
    /// As [`Self::evaluate`], and if `only` is shorter than the number of constraints.
    pub fn evaluate_some_with_kinematics(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        error: &mut [f64],
        only: &[bool],
    ) {
        let com = self
            .constraints()
            .zip(only)
            .any(|((_, c), &o)| o && c.function().requirements().center_of_mass);
        if com {
            update_subtree_masses(model, data);
        }
        self.errors_at(model, data, q, error, Some(only));
    }

    /// Writes the stacked error and Jacobian (`error_size × nv`) at `q`; updates `data`.
    ///
    /// # Panics
    /// If the buffers have the wrong size.
    pub fn evaluate_with_jacobian(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        workspace: &mut Workspace,
        error: &mut [f64],
        jacobian: &mut DMatrix<f64>,
    ) {
        update_kinematics(model, data, q, self.requirements);
        self.errors_at(model, data, q, error, None);
        self.jacobian(model, data, q, workspace, jacobian);
    }

    /// Writes the stacked Jacobian (`error_size × nv`) at `q`, with `data` already up to date
    /// at `q` (after [`Self::evaluate`] at the same `q`).
    ///
    /// # Panics
    /// If `jacobian` has the wrong size.
    pub fn jacobian(
        &self,
        model: &Model,
        data: &Data,
        q: &[f64],
        workspace: &mut Workspace,
        jacobian: &mut DMatrix<f64>,
    ) {
        self.jacobian_except(model, data, q, workspace, jacobian, &[]);
    }

    /// [`Self::jacobian`] without the rows of the constraints `i` (stacking order) with
    /// `skip[i]` true, which are left as they were (a solver that does not read them saves
    /// their cost). A `skip` shorter than the number of constraints skips none beyond it.
    ///
    /// # Panics
    /// If `jacobian` has the wrong size.
    pub fn jacobian_except(
        &self,
        model: &Model,
        data: &Data,
        q: &[f64],
        workspace: &mut Workspace,
        jacobian: &mut DMatrix<f64>,
        skip: &[bool],
    ) {
        let mut row = 0;
        for (i, (_, c)) in self.constraints().enumerate() {
            let f = c.function();
            let m = f.error_size();
            if skip.get(i).copied().unwrap_or(false) {
                row += m;
                continue;
            }
            f.jacobian(
                model,
                data,
                q,
                c.rhs(),
                workspace,
                jacobian.view_mut((row, 0), (m, self.nv)),
            );
            row += m;
        }
    }

    /// The errors of the constraints `i` with `only[i]` true (all when `only` is `None`); the
    /// rows of the others are left as they were.
    fn errors_at(
        &self,
        model: &Model,
        data: &Data,
        q: &[f64],
        error: &mut [f64],
        only: Option<&[bool]>,
    ) {
        let mut row = 0;
        for (i, (_, c)) in self.constraints().enumerate() {
            let f = c.function();
            let m = f.error_size();
            if only.is_none_or(|o| o[i]) {
                f.error(model, data, q, c.rhs(), &mut error[row..row + m]);
            }
            row += m;
        }
    }

    /// Whether `q` satisfies every required level (updates `data`); `error` is scratch of
    /// length [`Self::error_size`].
    pub fn is_satisfied(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        error: &mut [f64],
    ) -> bool {
        self.evaluate(model, data, q, error);
        let mut row = 0;
        let mut ok = true;
        for level in &self.levels {
            let m: usize = level
                .constraints
                .iter()
                .map(|c| c.function().error_size())
                .sum();
            let n2: f64 = error[row..row + m].iter().map(|e| e * e).sum();
            if !level.optional && n2.sqrt() > level.threshold {
                ok = false;
            }
            row += m;
        }
        ok
    }
}
