//! [`Projector`]: Newton-Raphson projection of a configuration onto a [`ConstraintSet`].
//!
//! # Method
//!
//! Iteration: `q_{k+1} = saturate(q_k ⊕ α d_k)` where `d_k` is the hierarchical
//! least-squares solution of `J_l d = -e_l` over the priority levels
//! ([`HierarchicalLeastSquares`]: each level in the null space of the levels above,
//! rank-revealing, optionally damped), scaled down to `max_step_norm`, and
//! `α ∈ {1, 1/2, ..}` is chosen by backtracking on the squared error `φ = Σ |e_l|²` of the
//! required levels down to the first one above its threshold (a lexicographic merit: a
//! lower level cannot be traded against a higher one that is not solved yet) (Armijo:
//! `φ(α) ≤ (1 - 2cα) φ(0)`; when no step satisfies it, the smallest step is taken if it
//! decreases φ at all, else the projection fails with [`FailureReason::NoDescent`]; after
//! `max_stalled_steps` such steps in a row it fails with [`FailureReason::Stalled`]: the
//! iterates crawl into a local minimum of φ off the manifold, and planners are better
//! served by an early failure than by spending the remaining iterations there).
//!
//! Joint limits: after each step q is clamped to the model's bounds (scalar joints,
//! free-flyer and planar translations). A bounded coordinate on its bound that the step
//! would push further out is held there and the step is solved again: the solver slides
//! along the bound instead of stalling on it. A scalar joint is held by freezing its column
//! (on a single level, by [`HierarchicalLeastSquares::freeze`]'s null-space correction of
//! the first solution when it keeps the residual); a translation by a row of a top priority
//! level (its derivative along `q ⊕ v`, so a free-flyer's world translation is held, not a
//! body velocity coordinate).
//!
//! The step is computed for the levels down to the first unsatisfied one only; the levels
//! below wait until it is solved (they would otherwise pull the iterate off it).
//!
//! Explicit constraints ([`ProjectorSettings::explicit`], on by default): locked joints and
//! grasps of free-flying objects are solved by substitution (their coordinates are set from
//! the others before every evaluation), and the Newton step acts on the remaining velocity
//! coordinates and the remaining constraints' rows only, through the chain rule; see the
//! `explicit` module. The result lies on the same manifold; the step is smaller and cheaper
//! (a held object follows the hand instead of being solved for). At the start, after the
//! substitution, only the constraints that
//! [`crate::constraints::DifferentiableFunction::depends_on`] a substituted joint are
//! evaluated again (balance constraints of a robot do not depend on the object it holds).
//!
//! Termination: success when every required level's error norm is at most its threshold;
//! failure after `max_iterations` steps, on no descent, or on a non-finite value. On
//! failure the best iterate met is returned, in the lexicographic order (deepest level
//! satisfied, then smallest error of the first unsatisfied level), so a failing lower level
//! never leaves a higher level unsolved that was solved on the way. The set's right-hand
//! sides are used as they are (set them first, e.g. with
//! [`ConstraintSet::set_rhs_from_configuration`]). Every buffer is allocated in
//! [`Projector::new`]; a step does not allocate.

use nalgebra::{DMatrix, DVector};

use super::explicit::ExplicitConstraints;
use super::joint_bounds::JointBounds;
use super::{
    FailureReason, HierarchicalLeastSquares, ProjectionReport, ProjectorSettings, SolverError,
};
use crate::constraints::{ConstraintSet, Workspace};
use crate::model::configuration::integrate;
use crate::model::{Data, Model};

/// A Newton-Raphson projector with its workspaces; see the module doc.
#[derive(Clone, Debug)]
pub struct Projector {
    set: ConstraintSet,
    settings: ProjectorSettings,
    /// The hierarchy of the implicit levels alone (the first solve of a step, when no bound
    /// is held) and with the bound level on top (the second).
    hls: HierarchicalLeastSquares,
    hls_bounded: HierarchicalLeastSquares,
    workspace: Workspace,
    /// Constraints solved by substitution, and the free columns and implicit rows they leave.
    explicit: ExplicitConstraints,
    /// Stacked error and Jacobian (all constraints; the explicit ones' rows are not filled).
    error: DVector<f64>,
    jacobian: DMatrix<f64>,
    /// The step on all velocity coordinates (zero on the explicit ones) and on the free ones.
    step: DVector<f64>,
    step_free: DVector<f64>,
    trial: DVector<f64>,
    best: DVector<f64>,
    trial_error: DVector<f64>,
    bounds: JointBounds,
    /// The bounded coordinates that are not explicit (their rows are the top level).
    bound_ids: Vec<usize>,
    /// The reduced Jacobian, transposed (free columns × implicit rows, as the hierarchical
    /// least squares factors it), and its target.
    reduced_t: DMatrix<f64>,
    reduced_target: DVector<f64>,
    /// Bound rows on top of the reduced Jacobian, for the second solve.
    stacked: DMatrix<f64>,
    stacked_target: DVector<f64>,
    row: Vec<f64>,
    /// The free column of every bounded coordinate in `bound_ids` (its first velocity
    /// coordinate), and which free columns a step holds (scalar coordinates on a bound).
    bound_columns: Vec<usize>,
    frozen: Vec<bool>,
    frozen_columns: Vec<usize>,
    /// Rows of every level, and whether it counts for success.
    level_rows: Vec<(usize, usize, f64, bool)>,
    /// First row of every level in the implicit rows.
    reduced_level_start: Vec<usize>,
    /// Rows of every constraint.
    constraint_rows: Vec<(usize, usize)>,
    residuals: Vec<f64>,
    /// The bounded coordinates of the explicit joints (locked and attached).
    explicit_bound_ids: Vec<usize>,
    /// The configuration a projection started from.
    start: DVector<f64>,
    /// The same projector with every constraint implicit, for a projection whose explicit
    /// result leaves an object's bounds (`None` when nothing is explicit).
    fallback: Option<Box<Projector>>,
}

impl Projector {
    /// A projector onto (a copy of) `set` with default settings.
    pub fn new(model: &Model, set: &ConstraintSet) -> Result<Projector, SolverError> {
        Projector::with_settings(model, set, ProjectorSettings::default())
    }

    /// A projector onto (a copy of) `set` with `settings`.
    pub fn with_settings(
        model: &Model,
        set: &ConstraintSet,
        settings: ProjectorSettings,
    ) -> Result<Projector, SolverError> {
        if set.nq() != model.nq() || set.nv() != model.nv() {
            return Err(SolverError::ModelMismatch {
                set_nq: set.nq(),
                set_nv: set.nv(),
                model_nq: model.nq(),
                model_nv: model.nv(),
            });
        }
        check_settings(&settings)?;
        let (nq, nv) = (model.nq(), model.nv());
        let sizes = set.level_sizes();
        let m: usize = sizes.iter().sum();
        let mut level_rows = Vec::with_capacity(sizes.len());
        let mut start = 0;
        for (level, &size) in set.levels().iter().zip(&sizes) {
            level_rows.push((start, start + size, level.threshold, !level.optional));
            start += size;
        }
        let explicit = ExplicitConstraints::new(model, set, settings.explicit);
        let bounds = JointBounds::new(model);
        let (bound_ids, explicit_bound_ids): (Vec<usize>, Vec<usize>) =
            (0..bounds.len()).partition(|&i| explicit.is_free(bounds.velocity_index(i)));
        let fallback = if explicit.any() {
            let implicit = ProjectorSettings {
                explicit: false,
                ..settings
            };
            Some(Box::new(Projector::with_settings(model, set, implicit)?))
        } else {
            None
        };
        let (nf, mi) = (explicit.free().len(), explicit.rows().len());
        let reduced_level_start: Vec<usize> = level_rows
            .iter()
            .map(|&(a, _, _, _)| explicit.rows().iter().filter(|&&r| r < a).count())
            .collect();
        let mut hls_sizes = vec![bound_ids.len()];
        for (l, &start) in reduced_level_start.iter().enumerate() {
            let end = reduced_level_start.get(l + 1).copied().unwrap_or(mi);
            hls_sizes.push(end - start);
        }
        let hls = HierarchicalLeastSquares::new(nf, &hls_sizes[1..]);
        let nb = bound_ids.len();
        let bound_columns = bound_ids
            .iter()
            .map(|&i| {
                let k = bounds.velocity_index(i);
                explicit.free().iter().position(|&f| f == k).unwrap_or(0)
            })
            .collect();
        let constraint_rows = set
            .constraint_rows()
            .into_iter()
            .map(|r| (r.start, r.end))
            .collect::<Vec<_>>();
        Ok(Projector {
            set: set.clone(),
            settings,
            hls,
            hls_bounded: HierarchicalLeastSquares::new(nf, &hls_sizes),
            workspace: Workspace::new(nv),
            explicit,
            error: DVector::zeros(m),
            jacobian: DMatrix::zeros(m, nv),
            step: DVector::zeros(nv),
            step_free: DVector::zeros(nf),
            trial: DVector::zeros(nq),
            best: DVector::zeros(nq),
            trial_error: DVector::zeros(m),
            reduced_t: DMatrix::zeros(nf, mi),
            reduced_target: DVector::zeros(mi),
            stacked: DMatrix::zeros(nb + mi, nf),
            stacked_target: DVector::zeros(nb + mi),
            row: vec![0.0; nv],
            bound_columns,
            frozen: vec![false; nf],
            frozen_columns: Vec::with_capacity(nb),
            bounds,
            bound_ids,
            reduced_level_start,
            residuals: vec![0.0; constraint_rows.len()],
            level_rows,
            constraint_rows,
            explicit_bound_ids,
            start: DVector::zeros(nq),
            fallback,
        })
    }

    /// The constraint set projected onto.
    pub fn set(&self) -> &ConstraintSet {
        &self.set
    }

    /// Mutable access to the set, to change right-hand sides or thresholds. Adding
    /// constraints or levels through it is not supported (the workspaces are sized once):
    /// build a new projector instead.
    pub fn set_mut(&mut self) -> &mut ConstraintSet {
        &mut self.set
    }

    /// The settings.
    pub fn settings(&self) -> &ProjectorSettings {
        &self.settings
    }

    /// Sets the right-hand sides of the set's parametric constraints from `q`.
    pub fn set_rhs_from_configuration(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
    ) -> Result<(), SolverError> {
        self.check_q(q)?;
        self.set.set_rhs_from_configuration(model, data, q)?;
        Ok(())
    }

    /// For every velocity coordinate, whether the Newton step solves for it (`false`: an
    /// explicit constraint sets it by substitution, a locked joint or a held free-flying
    /// object, a continuous function of the others on the set). All true when explicit
    /// constraints are disabled.
    pub(crate) fn solved_coordinates(&self) -> &[bool] {
        self.explicit.free_mask()
    }

    /// Error norm of every constraint (stacking order) at the configuration returned by the
    /// last [`Self::project`] or [`Self::evaluate`].
    pub fn residuals(&self) -> &[f64] {
        &self.residuals
    }

    fn check_q(&self, q: &[f64]) -> Result<(), SolverError> {
        if q.len() != self.set.nq() {
            return Err(SolverError::DimensionMismatch {
                what: "configuration",
                expected: self.set.nq(),
                found: q.len(),
            });
        }
        Ok(())
    }

    /// Evaluates the set at `q`: fills [`Self::residuals`] and returns (squared error of the
    /// required levels, the first required level above threshold).
    pub fn evaluate(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
    ) -> Result<(f64, Option<usize>), SolverError> {
        self.check_q(q)?;
        self.set.evaluate(model, data, q, self.error.as_mut_slice());
        Ok(self.assess())
    }

    /// Squared error of the required levels and first unsatisfied level, from `self.error`;
    /// updates the residuals.
    fn assess(&mut self) -> (f64, Option<usize>) {
        for (r, &(a, b)) in self.residuals.iter_mut().zip(&self.constraint_rows) {
            *r = self.error.as_slice()[a..b]
                .iter()
                .map(|e| e * e)
                .sum::<f64>()
                .sqrt();
        }
        let mut phi = 0.0;
        let mut worst = None;
        for (l, &(a, b, threshold, required)) in self.level_rows.iter().enumerate() {
            if !required {
                continue;
            }
            let n2: f64 = self.error.as_slice()[a..b].iter().map(|e| e * e).sum();
            phi += n2;
            if worst.is_none() && (n2.is_nan() || n2.sqrt() > threshold) {
                worst = Some(l);
            }
        }
        (phi, worst)
    }

    /// Squared error of the required levels down to `last` (all when `None`).
    fn merit(&self, error: &DVector<f64>, last: Option<usize>) -> f64 {
        let n = last.map_or(self.level_rows.len(), |l| l + 1);
        self.level_rows[..n]
            .iter()
            .filter(|r| r.3)
            .map(|&(a, b, _, _)| error.as_slice()[a..b].iter().map(|e| e * e).sum::<f64>())
            .sum()
    }

    /// Projects `q` (in place) onto the set; `data` is scratch for `model`.
    ///
    /// With explicit constraints, a result (success or failure) whose explicit coordinates
    /// leave their bounds (an object carried beyond its root's bounds) is replaced by the
    /// fully implicit projection from the same start, which keeps every coordinate within its
    /// bounds.
    pub fn project(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &mut [f64],
    ) -> Result<ProjectionReport, SolverError> {
        self.check_q(q)?;
        if self.fallback.is_none() {
            return self.project_once(model, data, q);
        }
        self.start.copy_from_slice(q);
        let report = self.project_once(model, data, q)?;
        let (lo, hi) = (model.lower_limits(), model.upper_limits());
        let within = self.explicit_bound_ids.iter().all(|&i| {
            let k = self.bounds.position_index(i);
            q[k] >= lo[k] && q[k] <= hi[k]
        });
        if within {
            return Ok(report);
        }
        let Some(fallback) = self.fallback.as_mut() else {
            return Ok(report);
        };
        for (mine, theirs) in self.set.levels().iter().zip(fallback.set.levels_mut()) {
            theirs.threshold = mine.threshold;
            theirs.optional = mine.optional;
            for (a, b) in mine.constraints.iter().zip(theirs.constraints.iter_mut()) {
                b.rhs_mut().copy_from_slice(a.rhs());
            }
        }
        q.copy_from_slice(self.start.as_slice());
        let mut implicit = fallback.project_once(model, data, q)?;
        implicit.iterations += report.iterations;
        self.residuals.copy_from_slice(&fallback.residuals);
        Ok(implicit)
    }

    fn project_once(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &mut [f64],
    ) -> Result<ProjectionReport, SolverError> {
        if self.settings.saturate {
            self.bounds.saturate(model, q);
        } else {
            self.bounds.clear();
        }
        let mut iterations = 0;
        let mut stalled = 0;
        let mut best: Option<(usize, f64)> = None;
        let levels = self.level_rows.len();
        self.set.evaluate(model, data, q, self.error.as_mut_slice());
        // A configuration already on the set is returned as it is; otherwise the explicit
        // coordinates are set first (they would move by up to the thresholds).
        if self.explicit.any() && self.assess().1.is_some() {
            let r = self.set.requirements();
            let current = r.kinematics || r.center_of_mass;
            if self.explicit.apply(model, data, &self.set, q, current) {
                // Only the constraints that depend on the coordinates just set change.
                self.set.evaluate_some_with_kinematics(
                    model,
                    data,
                    q,
                    self.error.as_mut_slice(),
                    self.explicit.affected(),
                );
            } else {
                self.set.evaluate(model, data, q, self.error.as_mut_slice());
            }
        }
        loop {
            let (phi, worst) = self.assess();
            if !phi.is_finite() {
                let r = FailureReason::NonFinite;
                return Ok(self.fail(model, data, q, iterations, r, best));
            }
            if worst.is_none() {
                return Ok(ProjectionReport {
                    success: true,
                    iterations,
                    error_norm: phi.sqrt(),
                    worst_level: None,
                    failure: None,
                });
            }
            // Lexicographic merit: the levels down to the first unsatisfied one (a lower level
            // may not be traded against a higher one that is not solved yet).
            let phi = self.merit(&self.error, worst);
            let key = (worst.unwrap_or(levels), phi);
            if best.is_none_or(|b| key.0 > b.0 || (key.0 == b.0 && key.1 < b.1)) {
                best = Some(key);
                self.best.copy_from_slice(q);
            }
            if iterations >= self.settings.max_iterations {
                let r = FailureReason::MaxIterations;
                return Ok(self.fail(model, data, q, iterations, r, best));
            }
            if stalled >= self.settings.max_stalled_steps {
                let r = FailureReason::Stalled;
                return Ok(self.fail(model, data, q, iterations, r, best));
            }
            iterations += 1;
            // `data` is up to date at q (its error was the last evaluation).
            self.set.jacobian_except(
                model,
                data,
                q,
                &mut self.workspace,
                &mut self.jacobian,
                self.explicit.is_explicit(),
            );
            self.compute_step(model, data, q, worst);
            // Backtracking line search.
            let mut alpha = 1.0;
            let mut accepted = false;
            for halving in 0..=self.settings.max_halvings {
                self.trial_step(model, data, q, alpha);
                let phi_trial = self.merit(&self.trial_error, worst);
                let armijo = phi_trial <= (1.0 - 2.0 * self.settings.armijo * alpha) * phi;
                let last = halving == self.settings.max_halvings;
                if armijo || (last && phi_trial < phi) {
                    accepted = true;
                    stalled = if armijo { 0 } else { stalled + 1 };
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                let r = FailureReason::NoDescent;
                return Ok(self.fail(model, data, q, iterations, r, best));
            }

            q.copy_from_slice(self.trial.as_slice());
            std::mem::swap(&mut self.error, &mut self.trial_error);
        }
    }

    /// On failure: returns to the best iterate in the lexicographic order (deepest level
    /// reached, then smallest error) and reports there. `self.error` and `data` are those of
    /// `q` except after [`FailureReason::NoDescent`] (`data` was last evaluated at a rejected
    /// trial point): when `q` is the best, nothing else is evaluated again.
    fn fail(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &mut [f64],
        iterations: usize,
        reason: FailureReason,
        best: Option<(usize, f64)>,
    ) -> ProjectionReport {
        let current = reason != FailureReason::NoDescent;
        let moved = best.is_some() && q != self.best.as_slice();
        if moved {
            q.copy_from_slice(self.best.as_slice());
        }
        if moved || !current {
            self.set.evaluate(model, data, q, self.error.as_mut_slice());
        }
        let (phi, worst) = self.assess();
        ProjectionReport {
            success: false,
            iterations,
            error_norm: phi.sqrt(),
            worst_level: worst,
            failure: Some(reason),
        }
    }

    /// The Newton direction into `self.step` for the levels down to `worst` (the rows of
    /// the levels below are removed), on the free columns and implicit rows (the explicit
    /// coordinates' entries are zero). Bounded coordinates on a bound that the step would
    /// push further out are then held by rows of a top priority level, and the step solved
    /// again.
    fn compute_step(&mut self, model: &Model, data: &Data, q: &[f64], worst: Option<usize>) {
        let nb = self.bound_ids.len();
        let nf = self.step_free.len();
        self.explicit
            .reduce(model, data, &self.set, &self.jacobian, &mut self.reduced_t);
        for (t, &r) in self
            .reduced_target
            .as_mut_slice()
            .iter_mut()
            .zip(self.explicit.rows())
        {
            *t = -self.error[r];
        }
        if let Some(&first) = worst.and_then(|w| self.reduced_level_start.get(w + 1)) {
            self.reduced_target.as_mut_slice()[first..].fill(0.0);
            self.reduced_t.as_mut_slice()[first * nf..].fill(0.0);
        }
        self.frozen.fill(false);
        self.frozen_columns.clear();
        self.solve_reduced();
        // A scalar coordinate is held by freezing its column (the same solution as a unit
        // row on top, without the extra level); a translation by its row.
        let mut held = false;
        for (b, &i) in self.bound_ids.iter().enumerate() {
            let c = self.bound_columns[b];
            let rate = if self.bounds.is_scalar(i) {
                self.step_free[c]
            } else {
                self.bounds.row(i, q, &mut self.row);
                self.explicit
                    .free()
                    .iter()
                    .zip(self.step_free.iter())
                    .map(|(&k, s)| self.row[k] * s)
                    .sum()
            };
            if !self.bounds.pushes_out(i, rate) {
                continue;
            }
            if self.bounds.is_scalar(i) {
                self.frozen[c] = true;
                self.frozen_columns.push(c);
                continue;
            }
            if !held {
                self.stacked.view_mut((0, 0), (nb, nf)).fill(0.0);
                held = true;
            }
            for (c, &k) in self.explicit.free().iter().enumerate() {
                self.stacked[(b, c)] = self.row[k];
            }
        }
        // Held columns alone: the solution is updated within the null space of the rows
        // when that keeps the residual (`HierarchicalLeastSquares::freeze`), else solved
        // again with them frozen.
        if !self.frozen_columns.is_empty()
            && !held
            && !self
                .hls
                .freeze(&self.frozen_columns, self.step_free.as_mut_slice())
        {
            self.solve_reduced();
        }
        if held {
            for (t, row) in self.reduced_t.as_slice().chunks_exact(nf).enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    self.stacked[(nb + t, c)] = x;
                }
            }
            self.stacked_target.as_mut_slice()[..nb].fill(0.0);
            self.stacked_target.as_mut_slice()[nb..]
                .copy_from_slice(self.reduced_target.as_slice());
            self.hls_bounded.solve(
                &self.stacked,
                self.stacked_target.as_slice(),
                &self.frozen,
                &self.settings.rank,
                self.step_free.as_mut_slice(),
            );
        }
        let n = self.step_free.norm();
        if n > self.settings.max_step_norm {
            self.step_free *= self.settings.max_step_norm / n;
        }
        self.step.fill(0.0);
        for (&k, &s) in self.explicit.free().iter().zip(self.step_free.iter()) {
            self.step[k] = s;
        }
    }

    /// The step on the free columns from the reduced problem, with the frozen columns held.
    fn solve_reduced(&mut self) {
        self.hls.solve_transposed(
            self.reduced_t.as_slice(),
            self.reduced_target.as_slice(),
            &self.frozen,
            &self.settings.rank,
            self.step_free.as_mut_slice(),
        );
    }

    /// `self.trial = saturate(q ⊕ α step)` and its error in `self.trial_error`.
    fn trial_step(&mut self, model: &Model, data: &mut Data, q: &[f64], alpha: f64) {
        self.step *= alpha;
        integrate(model, q, self.step.as_slice(), self.trial.as_mut_slice());
        self.step /= alpha;
        if self.settings.saturate {
            self.bounds.saturate(model, self.trial.as_mut_slice());
        }
        let trial = self.trial.as_mut_slice();
        let error = self.trial_error.as_mut_slice();
        if self.explicit.apply(model, data, &self.set, trial, false) {
            self.set.evaluate_with_kinematics(model, data, trial, error);
        } else {
            self.set.evaluate(model, data, trial, error);
        }
    }
}

fn check_settings(s: &ProjectorSettings) -> Result<(), SolverError> {
    let bad = |name, value, range| Err(SolverError::InvalidSetting { name, value, range });
    if !(s.armijo > 0.0 && s.armijo < 0.5) {
        return bad("armijo", s.armijo, "(0, 0.5)");
    }
    if s.max_step_norm.is_nan() || s.max_step_norm <= 0.0 {
        return bad("max_step_norm", s.max_step_norm, "(0, ∞]");
    }
    if !(s.rank.rank_tolerance >= 0.0 && s.rank.rank_tolerance.is_finite()) {
        return bad("rank.rank_tolerance", s.rank.rank_tolerance, "[0, ∞)");
    }
    if !(s.rank.damping >= 0.0 && s.rank.damping.is_finite()) {
        return bad("rank.damping", s.rank.damping, "[0, ∞)");
    }
    Ok(())
}
