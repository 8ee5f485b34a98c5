//! [`BoundClamping`]: velocity bounds as inequalities on top of an equality hierarchy, by
//! an active-set clamping loop.
//!
//! Coordinates the stack does not actuate (objects, fingers driven by the gripper) are
//! *fixed*: clamped at zero velocity from the first pass on.
//!
//! Guarantees:
//! - every bound holds on return: clamped coordinates are exactly on their bound, free ones
//!   within `bound_tolerance` of their interval;
//! - the result is the solution of the clamped problem: the equality levels with strict
//!   priority on the free coordinates, the clamped ones fixed (so a level is met as well as
//!   the bounds and the levels above allow it).
//!
//! Conventions: bounds and velocities in the units of `q̇` (m/s, rad/s).
//!
//! # Method
//!
//! Solve the hierarchy with the set `C` of clamped coordinates fixed at their bound (they
//! form an implicit top level `q̇_C = bound_C`, and the hierarchy acts only on the free
//! coordinates, i.e. its first null-space basis `K_0` selects them). If a free coordinate
//! violates its bound by more than `bound_tolerance`, clamp the worst one at the bound it
//! crossed and solve again. At most `nv` coordinates can be clamped, so the loop ends after
//! at most `nv + 1` passes.
//!
//! The active set only grows within a tick (a coordinate is never released), so the
//! solution is the one of the saturation-in-null-space family, not the exact hierarchical
//! QP optimum; when no bound is active it is the plain equality hierarchy, which is the
//! case away from the limits.
//!
//! Cost: the loop only decides the active set; how a pass is computed is the solver's. The
//! explicit null-space solver refactorises the whole hierarchy every pass. The null-space
//! solver (`hierarchical.rs`) does so on the first pass, and on later passes updates the
//! factorisations of its last full pass for the coordinates clamped since: exactly the same
//! clamped problem, solved in a fraction of a pass; it refactorises instead whenever the
//! update would not be exact (a level near a singularity, or that changes shape).

use super::{StackSolverSettings, VelocityBounds};

/// The active set and clamped values of the loop; preallocated for `nv` coordinates.
#[derive(Clone, Debug)]
pub(crate) struct BoundClamping {
    /// Coordinates held at zero velocity in every pass (not actuated by the stack).
    fixed: Vec<bool>,
    clamped: Vec<bool>,
    /// Velocity of every coordinate before the hierarchy acts: the bound for clamped
    /// coordinates, zero for free ones.
    base: Vec<f64>,
    free: Vec<usize>,
    n_clamped: usize,
}

/// What the clamping loop did during one solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolveReport {
    /// Number of velocity coordinates held on a bound (the fixed ones not counted).
    pub clamped: usize,
    /// Number of passes through the hierarchy (1 when no bound is active).
    pub passes: usize,
}

impl BoundClamping {
    pub(crate) fn new(nv: usize) -> Self {
        BoundClamping {
            fixed: vec![false; nv],
            clamped: vec![false; nv],
            base: vec![0.0; nv],
            free: Vec::with_capacity(nv),
            n_clamped: 0,
        }
    }

    /// Holds the coordinates where `fixed` is true at zero velocity in every later solve
    /// (length nv): they start clamped at 0 and are never free.
    pub(crate) fn set_fixed(&mut self, fixed: &[bool]) {
        self.fixed.copy_from_slice(fixed);
    }

    /// The coordinates held at zero velocity.
    pub(crate) fn fixed(&self) -> &[bool] {
        &self.fixed
    }

    /// Runs the loop: `pass(free, base, qdot)` must write into `qdot` the hierarchy's solution
    /// with the coordinates not in `free` fixed to `base`.
    pub(crate) fn run<F>(
        &mut self,
        bounds: &VelocityBounds,
        settings: &StackSolverSettings,
        qdot: &mut [f64],
        mut pass: F,
    ) -> SolveReport
    where
        F: FnMut(&[usize], &[f64], &mut [f64]),
    {
        let nv = self.clamped.len();
        self.clamped.copy_from_slice(&self.fixed);
        self.base.fill(0.0);
        let n_fixed = self.fixed.iter().filter(|&&f| f).count();
        self.n_clamped = n_fixed;
        let mut passes = 0;
        loop {
            self.free.clear();
            self.free.extend((0..nv).filter(|&j| !self.clamped[j]));
            pass(&self.free, &self.base, qdot);
            passes += 1;
            if self.n_clamped == nv {
                break;
            }
            let mut worst = None;
            let mut worst_violation = settings.bound_tolerance;
            for &j in &self.free {
                let over = qdot[j] - bounds.upper[j];
                let under = bounds.lower[j] - qdot[j];
                if over > worst_violation {
                    worst_violation = over;
                    worst = Some((j, bounds.upper[j]));
                }
                if under > worst_violation {
                    worst_violation = under;
                    worst = Some((j, bounds.lower[j]));
                }
            }
            match worst {
                None => break,
                Some((j, value)) => {
                    self.clamped[j] = true;
                    self.base[j] = value;
                    self.n_clamped += 1;
                }
            }
        }
        SolveReport {
            clamped: self.n_clamped - n_fixed,
            passes,
        }
    }
}
