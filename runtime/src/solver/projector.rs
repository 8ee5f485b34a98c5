//! [`Projector`]: Newton-Raphson projection of a configuration onto a [`ConstraintSet`].
//!
//! Iteration: `q_{k+1} = saturate(q_k ⊕ α d_k)` where `d_k` is the hierarchical
//! least-squares solution of `J_l d = -e_l` over the priority levels
//! ([`HierarchicalLeastSquares`]: each level in the null space of the levels above,
//! rank-revealing, optionally damped), scaled down to `max_step_norm`, and `α ∈ {1, 1/2, ..}`
//! is chosen by backtracking on the squared error `φ = Σ |e_l|²` of the required levels down
//! to the first one above its threshold (a lexicographic merit: a lower level cannot be
//! traded against a higher one that is not solved yet) (Armijo:
//! `φ(α) ≤ (1 - 2cα) φ(0)`; when no step satisfies it, the smallest step is taken if it
//! decreases φ at all, else the projection fails with [`FailureReason::NoDescent`]).
//!
//! Joint limits: after each step q is clamped to the model's bounds (scalar joints,
//! free-flyer and planar translations). A bounded coordinate on its bound that the step would
//! push further out is held there by a row of a top priority level (its derivative along
//! `q ⊕ v`, so a free-flyer's world translation is held, not a body velocity coordinate),
//! and the step is solved again: the solver slides along the bound instead of stalling on
//! it.
//!
//! The step is computed for the levels down to the first unsatisfied one only; the levels
//! below wait until it is solved (they would otherwise pull the iterate off it).
//!
//! Termination: success when every required level's error norm is at most its threshold;
//! failure after `max_iterations` steps, on no descent, or on a non-finite value. On failure
//! the best iterate met is returned, in the lexicographic order (deepest level satisfied,
//! then smallest error of the first unsatisfied level), so a failing lower level never
//! leaves a higher level unsolved that was solved on the way. The set's
//! right-hand sides are used as they are (set them first, e.g. with
//! [`ConstraintSet::set_rhs_from_configuration`]). Every buffer is allocated in
//! [`Projector::new`]; a step does not allocate.

use nalgebra::{DMatrix, DVector};

use super::configuration_ops::integrate;
use super::joint_bounds::JointBounds;
use super::{
    FailureReason, HierarchicalLeastSquares, ProjectionReport, ProjectorSettings, SolverError,
};
use crate::constraints::{ConstraintSet, Workspace};
use crate::model::{Data, Model};

/// A Newton-Raphson projector with its workspaces; see the module doc.
#[derive(Clone, Debug)]
pub struct Projector {
    set: ConstraintSet,
    settings: ProjectorSettings,
    hls: HierarchicalLeastSquares,
    workspace: Workspace,
    /// Stacked error and Jacobian.
    error: DVector<f64>,
    jacobian: DMatrix<f64>,
    step: DVector<f64>,
    trial: DVector<f64>,
    best: DVector<f64>,
    trial_error: DVector<f64>,
    bounds: JointBounds,
    /// Bound rows on top of the constraint rows, for the hierarchical solve.
    stacked: DMatrix<f64>,
    stacked_target: DVector<f64>,
    row: Vec<f64>,
    no_frozen: Vec<bool>,
    /// Rows of every level, and whether it counts for success.
    level_rows: Vec<(usize, usize, f64, bool)>,
    /// Rows of every constraint.
    constraint_rows: Vec<(usize, usize)>,
    residuals: Vec<f64>,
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
        let bounds = JointBounds::new(model);
        let mut hls_sizes = vec![bounds.len()];
        hls_sizes.extend_from_slice(&sizes);
        let constraint_rows = set
            .constraint_rows()
            .into_iter()
            .map(|r| (r.start, r.end))
            .collect::<Vec<_>>();
        Ok(Projector {
            set: set.clone(),
            settings,
            hls: HierarchicalLeastSquares::new(nv, &hls_sizes),
            workspace: Workspace::new(nv),
            error: DVector::zeros(m),
            jacobian: DMatrix::zeros(m, nv),
            step: DVector::zeros(nv),
            trial: DVector::zeros(nq),
            best: DVector::zeros(nq),
            trial_error: DVector::zeros(m),
            stacked: DMatrix::zeros(bounds.len() + m, nv),
            stacked_target: DVector::zeros(bounds.len() + m),
            row: vec![0.0; nv],
            no_frozen: vec![false; nv],
            bounds,
            residuals: vec![0.0; constraint_rows.len()],
            level_rows,
            constraint_rows,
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
    pub fn project(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &mut [f64],
    ) -> Result<ProjectionReport, SolverError> {
        self.check_q(q)?;
        let nv = model.nv();
        if self.settings.saturate {
            self.bounds.saturate(model, q);
        } else {
            self.bounds.clear();
        }
        let mut iterations = 0;
        let mut best: Option<(usize, f64)> = None;
        let levels = self.level_rows.len();
        self.set.evaluate(model, data, q, self.error.as_mut_slice());
        loop {
            let (phi, worst) = self.assess();
            if !phi.is_finite() {
                return Ok(self.fail(model, data, q, iterations, FailureReason::NonFinite, best));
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
            iterations += 1;
            // `data` is up to date at q (its error was the last evaluation).
            self.set
                .jacobian(model, data, q, &mut self.workspace, &mut self.jacobian);
            self.compute_step(q, nv, worst);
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
    /// reached, then smallest error) and reports there.
    fn fail(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &mut [f64],
        iterations: usize,
        reason: FailureReason,
        best: Option<(usize, f64)>,
    ) -> ProjectionReport {
        if best.is_some() && q != self.best.as_slice() {
            q.copy_from_slice(self.best.as_slice());
        }
        self.set.evaluate(model, data, q, self.error.as_mut_slice());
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
    /// the levels below are removed). Bounded coordinates on a bound that the step would
    /// push further out are then held by rows of a top priority level, and the step solved
    /// again.
    fn compute_step(&mut self, q: &[f64], nv: usize, worst: Option<usize>) {
        let nb = self.bounds.len();
        let m = self.error.len();
        self.stacked.view_mut((0, 0), (nb, nv)).fill(0.0);
        self.stacked
            .view_mut((nb, 0), (m, nv))
            .copy_from(&self.jacobian);
        self.stacked_target.as_mut_slice()[..nb].fill(0.0);
        for (t, e) in self.stacked_target.as_mut_slice()[nb..]
            .iter_mut()
            .zip(self.error.iter())
        {
            *t = -e;
        }
        if let Some(&(first_unused, _, _, _)) = worst.and_then(|w| self.level_rows.get(w + 1)) {
            let first = nb + first_unused;
            self.stacked_target.as_mut_slice()[first..].fill(0.0);
            self.stacked
                .view_mut((first, 0), (nb + m - first, nv))
                .fill(0.0);
        }
        self.hls.solve(
            &self.stacked,
            self.stacked_target.as_slice(),
            &self.no_frozen,
            &self.settings.rank,
            self.step.as_mut_slice(),
        );
        let mut held = false;
        for i in 0..nb {
            self.bounds.row(i, q, &mut self.row);
            let rate: f64 = self
                .row
                .iter()
                .zip(self.step.iter())
                .map(|(a, b)| a * b)
                .sum();
            if self.bounds.pushes_out(i, rate) {
                for k in 0..nv {
                    self.stacked[(i, k)] = self.row[k];
                }
                held = true;
            }
        }
        if held {
            self.hls.solve(
                &self.stacked,
                self.stacked_target.as_slice(),
                &self.no_frozen,
                &self.settings.rank,
                self.step.as_mut_slice(),
            );
        }
        let n = self.step.norm();
        if n > self.settings.max_step_norm {
            self.step *= self.settings.max_step_norm / n;
        }
    }

    /// `self.trial = saturate(q ⊕ α step)` and its error in `self.trial_error`.
    fn trial_step(&mut self, model: &Model, data: &mut Data, q: &[f64], alpha: f64) {
        self.step *= alpha;
        integrate(model, q, self.step.as_slice(), self.trial.as_mut_slice());
        self.step /= alpha;
        if self.settings.saturate {
            self.bounds.saturate(model, self.trial.as_mut_slice());
        }
        self.set.evaluate(
            model,
            data,
            self.trial.as_slice(),
            self.trial_error.as_mut_slice(),
        );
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
