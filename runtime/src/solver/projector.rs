//! [`Projector`]: Newton-Raphson projection of a configuration onto a [`ConstraintSet`].
//!
//! Iteration: `q_{k+1} = saturate(q_k ⊕ α d_k)` where `d_k` is the hierarchical
//! least-squares solution of `J_l d = -e_l` over the priority levels
//! ([`HierarchicalLeastSquares`]: each level in the null space of the levels above,
//! rank-revealing, optionally damped), scaled down to `max_step_norm`, and `α ∈ {1, 1/2, ..}`
//! is chosen by backtracking on the squared error `φ = Σ_required |e_l|²` (Armijo:
//! `φ(α) ≤ (1 - 2cα) φ(0)`; when no step satisfies it, the smallest step is taken if it
//! decreases φ at all, else the projection fails with [`FailureReason::NoDescent`]).
//!
//! Joint limits: after each step q is clamped to the model's bounds (scalar joints,
//! free-flyer and planar translations). A scalar coordinate on a bound whose step would push
//! it further out is frozen (its Jacobian column removed) and the step is solved again, so
//! the solver slides along the bound instead of stalling on it.
//!
//! Termination: success when every required level's error norm is at most its threshold;
//! failure after `max_iterations` steps, on no descent, or on a non-finite value. The set's
//! right-hand sides are used as they are (set them first, e.g. with
//! [`ConstraintSet::set_rhs_from_configuration`]). Every buffer is allocated in
//! [`Projector::new`]; a step does not allocate.

use nalgebra::{DMatrix, DVector};

use super::configuration_ops::{integrate, saturate};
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
    target: DVector<f64>,
    step: DVector<f64>,
    trial: DVector<f64>,
    trial_error: DVector<f64>,
    at_lower: Vec<bool>,
    at_upper: Vec<bool>,
    frozen: Vec<bool>,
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
        let constraint_rows = set
            .constraint_rows()
            .into_iter()
            .map(|r| (r.start, r.end))
            .collect::<Vec<_>>();
        Ok(Projector {
            set: set.clone(),
            settings,
            hls: HierarchicalLeastSquares::new(nv, &sizes),
            workspace: Workspace::new(nv),
            error: DVector::zeros(m),
            jacobian: DMatrix::zeros(m, nv),
            target: DVector::zeros(m),
            step: DVector::zeros(nv),
            trial: DVector::zeros(nq),
            trial_error: DVector::zeros(m),
            at_lower: vec![false; nv],
            at_upper: vec![false; nv],
            frozen: vec![false; nv],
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
            if worst.is_none() && !(n2.sqrt() <= threshold) {
                worst = Some(l);
            }
        }
        (phi, worst)
    }

    fn merit(&self, error: &DVector<f64>) -> f64 {
        self.level_rows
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
            saturate(model, q, &mut self.at_lower, &mut self.at_upper);
        } else {
            self.at_lower.fill(false);
            self.at_upper.fill(false);
        }
        let mut iterations = 0;
        loop {
            self.set.evaluate_with_jacobian(
                model,
                data,
                q,
                &mut self.workspace,
                self.error.as_mut_slice(),
                &mut self.jacobian,
            );
            let (phi, worst) = self.assess();
            let report = |success: bool, failure: Option<FailureReason>, iterations: usize| {
                ProjectionReport {
                    success,
                    iterations,
                    error_norm: phi.sqrt(),
                    worst_level: worst,
                    failure,
                }
            };
            if !phi.is_finite() {
                return Ok(report(false, Some(FailureReason::NonFinite), iterations));
            }
            if worst.is_none() {
                return Ok(report(true, None, iterations));
            }
            if iterations >= self.settings.max_iterations {
                return Ok(report(
                    false,
                    Some(FailureReason::MaxIterations),
                    iterations,
                ));
            }
            iterations += 1;
            self.compute_step(nv);
            // Backtracking line search.
            let mut alpha = 1.0;
            let mut accepted = false;
            for halving in 0..=self.settings.max_halvings {
                self.trial_step(model, data, q, alpha);
                let phi_trial = self.merit(&self.trial_error);
                let armijo = phi_trial <= (1.0 - 2.0 * self.settings.armijo * alpha) * phi;
                let last = halving == self.settings.max_halvings;
                if armijo || (last && phi_trial < phi) {
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                // q is left at the last accepted iterate.
                return Ok(report(false, Some(FailureReason::NoDescent), iterations));
            }
            q.copy_from_slice(self.trial.as_slice());
        }
    }

    /// The Newton direction into `self.step`, with frozen saturated coordinates.
    fn compute_step(&mut self, nv: usize) {
        for (t, e) in self.target.iter_mut().zip(self.error.iter()) {
            *t = -e;
        }
        self.frozen.fill(false);
        self.hls.solve(
            &self.jacobian,
            self.target.as_slice(),
            &self.frozen,
            &self.settings.rank,
            self.step.as_mut_slice(),
        );
        let mut refreeze = false;
        for k in 0..nv {
            if (self.at_lower[k] && self.step[k] < 0.0) || (self.at_upper[k] && self.step[k] > 0.0)
            {
                self.frozen[k] = true;
                refreeze = true;
            }
        }
        if refreeze {
            self.hls.solve(
                &self.jacobian,
                self.target.as_slice(),
                &self.frozen,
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
            saturate(
                model,
                self.trial.as_mut_slice(),
                &mut self.at_lower,
                &mut self.at_upper,
            );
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
    if !(s.max_step_norm > 0.0) {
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
