//! [`ExplicitNullSpaceSolver`]: the classic formulation of the Stack of Tasks with explicit
//! null-space projector matrices `P_i`, eq. (2a)/(2b) of the Agimus paper, kept as a
//! baseline for [`super::HierarchicalSolver`].
//!
//! Conventions: as [`super::HierarchicalSolver`]; no allocation in
//! [`ExplicitNullSpaceSolver::solve`].
//!
//! # Method
//!
//! Level by level (highest priority first):
//!
//! ```text
//! q̇_{i+1} = q̇_i + (J_i P_i)⁺ (ė*_i − J_i q̇_i)       (2a)
//! P_{i+1} = P_i − (J_i P_i)⁺ (J_i P_i)               (2b)
//! ```
//!
//! with `P_0` the diagonal selection of the free coordinates (see `clamping.rs`). Every
//! level works on the full `nv × nv` projector, which is what makes it slower than eq. (5).
//! (2a) uses the same damped rank-revealing pseudo-inverse as eq. (5); (2b) uses the
//! undamped one with the same rank, `P_{i+1} = P_i − V_range V_rangeᵀ`, so that `P_i` stays
//! an orthogonal projector (a damped `(J P)⁺ (J P)` is not one) and both formulations give
//! the same velocity with and without damping.

use nalgebra::DVector;

use super::clamping::{BoundClamping, SolveReport};
use super::decomposition::LevelDecomposition;
use super::{ControlError, StackProblem, StackSolverSettings};
use crate::math::dense::{axpy, dot, gemm_nn, transpose};

/// Hierarchical solver with explicit projectors (eq. 2), set up for fixed level dimensions.
#[derive(Clone, Debug)]
pub struct ExplicitNullSpaceSolver {
    settings: StackSolverSettings,
    workspace: ExplicitWorkspace,
    clamping: BoundClamping,
}

#[derive(Clone, Debug)]
struct ExplicitWorkspace {
    nv: usize,
    dims: Vec<usize>,
    decomposition: LevelDecomposition,
    p: Vec<f64>,
    jt: Vec<f64>,
    y: Vec<f64>,
    u: Vec<f64>,
    range: Vec<f64>,
}

impl ExplicitNullSpaceSolver {
    /// A solver for levels of the given dimensions over `nv` velocity coordinates.
    pub fn new(level_dims: &[usize], nv: usize, settings: StackSolverSettings) -> Self {
        let max_m = level_dims.iter().copied().max().unwrap_or(0);
        ExplicitNullSpaceSolver {
            settings,
            workspace: ExplicitWorkspace {
                nv,
                dims: level_dims.to_vec(),
                decomposition: LevelDecomposition::new(max_m, nv),
                p: vec![0.0; nv * nv],
                jt: vec![0.0; nv * max_m],
                y: vec![0.0; max_m],
                u: vec![0.0; nv],
                range: vec![0.0; nv * max_m.min(nv)],
            },
            clamping: BoundClamping::new(nv),
        }
    }

    /// Solves `problem` and writes the velocity into `qdot` (length `nv`).
    pub fn solve(
        &mut self,
        problem: &StackProblem,
        qdot: &mut DVector<f64>,
    ) -> Result<SolveReport, ControlError> {
        let nv = self.workspace.nv;
        problem.validate_solve(&self.workspace.dims, nv, qdot)?;
        let settings = self.settings;
        let workspace = &mut self.workspace;
        Ok(self.clamping.run(
            &problem.bounds,
            &settings,
            qdot.as_mut_slice(),
            |free, base, out| workspace.pass(problem, &settings, free, base, out),
        ))
    }
}

impl ExplicitWorkspace {
    fn pass(
        &mut self,
        problem: &StackProblem,
        settings: &StackSolverSettings,
        free: &[usize],
        base: &[f64],
        qdot: &mut [f64],
    ) {
        let nv = self.nv;
        qdot.copy_from_slice(base);
        self.p.fill(0.0);
        for &j in free {
            self.p[j + j * nv] = 1.0;
        }
        let n_levels = problem.levels.len();
        for (i, level) in problem.levels.iter().enumerate() {
            let m = level.dim();
            if m == 0 {
                continue;
            }
            transpose(&mut self.jt, level.jacobian.as_slice(), m, nv);
            for row in 0..m {
                let jrow = &self.jt[row * nv..(row + 1) * nv];
                self.y[row] = level.desired[row] - dot(jrow, qdot);
            }
            // (J P)ᵀ = P Jᵀ, P symmetric.
            let a = self.decomposition.transposed_input(m, nv);
            gemm_nn(a, &self.p, &self.jt[..nv * m], nv, nv, m);
            self.decomposition.factor(settings);
            self.decomposition.solve(&self.y[..m], &mut self.u);
            for (q, u) in qdot.iter_mut().zip(&self.u) {
                *q += u;
            }
            if i + 1 < n_levels {
                let rank = self.decomposition.rank();
                self.decomposition.range_basis(&mut self.range[..nv * rank]);
                for k in 0..rank {
                    let v = &self.range[k * nv..(k + 1) * nv];
                    for c in 0..nv {
                        axpy(-v[c], v, &mut self.p[c * nv..(c + 1) * nv]);
                    }
                }
            }
        }
    }
}
