//! [`HierarchicalSolver`]: strict-priority least squares in nested null-space bases, eq. (5)
//! of the Agimus paper (after Escande, Mansard and Wieber's formulation).
//!
//! For levels `i = 0, 1, …` (highest priority first), with `q̇_0` given by the clamped bounds and
//! `K_0` the selection of the free coordinates:
//!
//! ```text
//! q̇_{i+1} = q̇_i + K_i (J_i K_i)⁺ (ė*_i − J_i q̇_i)        (5a)
//! K_{i+1} = K_i Z_i,  Z_i an orthonormal basis of ker(J_i K_i)   (5b)
//! ```
//!
//! `(J_i K_i)⁺` is the damped, rank-revealing pseudo-inverse of [`super::SolverSettings`]; the
//! decomposition is a pivoted Householder QR followed by a one-sided Jacobi SVD (see
//! `decomposition.rs`). `K_i` has orthonormal columns and shrinks by the rank of each level,
//! so lower levels work on ever smaller matrices. Velocity bounds are inequalities above every
//! level, handled by the clamping loop of `clamping.rs`.
//!
//! Conventions: velocities in the tangent space (`nv`), units of the model (m/s, rad/s).
//! All workspaces are allocated by [`HierarchicalSolver::new`]; [`HierarchicalSolver::solve`]
//! does not allocate.

use nalgebra::DVector;

use super::clamping::{BoundClamping, SolveReport};
use super::decomposition::LevelDecomposition;
use super::{ControlError, SolverSettings, StackProblem};
use crate::math::dense::{axpy, dot, gemv_n_acc, transpose};

/// Hierarchical solver in null-space bases (eq. 5), set up for fixed level dimensions.
#[derive(Clone, Debug)]
pub struct HierarchicalSolver {
    settings: SolverSettings,
    workspace: NullSpaceWorkspace,
    clamping: BoundClamping,
}

#[derive(Clone, Debug)]
struct NullSpaceWorkspace {
    nv: usize,
    dims: Vec<usize>,
    decomposition: LevelDecomposition,
    k: Vec<f64>,
    k_next: Vec<f64>,
    kt: Vec<f64>,
    tq: Vec<f64>,
    jt: Vec<f64>,
    y: Vec<f64>,
    u: Vec<f64>,
    scratch: Vec<f64>,
    ranks: Vec<usize>,
    null_dims: Vec<usize>,
}

impl HierarchicalSolver {
    /// A solver for levels of the given dimensions (rows) over `nv` velocity coordinates.
    pub fn new(level_dims: &[usize], nv: usize, settings: SolverSettings) -> Self {
        let max_m = level_dims.iter().copied().max().unwrap_or(0);
        HierarchicalSolver {
            settings,
            workspace: NullSpaceWorkspace {
                nv,
                dims: level_dims.to_vec(),
                decomposition: LevelDecomposition::new(max_m, nv),
                k: vec![0.0; nv * nv],
                k_next: vec![0.0; nv * nv],
                kt: vec![0.0; nv * nv],
                tq: vec![0.0; nv * nv],
                jt: vec![0.0; nv * max_m],
                y: vec![0.0; max_m],
                u: vec![0.0; nv],
                scratch: vec![0.0; nv],
                ranks: vec![0; level_dims.len()],
                null_dims: vec![0; level_dims.len()],
            },
            clamping: BoundClamping::new(nv),
        }
    }

    /// Settings in use.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// Level dimensions given at set-up.
    pub fn level_dims(&self) -> &[usize] {
        &self.workspace.dims
    }

    /// Number of velocity coordinates.
    pub fn nv(&self) -> usize {
        self.workspace.nv
    }

    /// Rank of level `level` in the last solve (its `J_i K_i`).
    pub fn level_rank(&self, level: usize) -> usize {
        self.workspace.ranks[level]
    }

    /// Dimension of the null space left after level `level` in the last solve.
    pub fn null_space_dim_after(&self, level: usize) -> usize {
        self.workspace.null_dims[level]
    }

    /// Solves `problem` and writes the velocity into `qdot` (length `nv`).
    pub fn solve(
        &mut self,
        problem: &StackProblem,
        qdot: &mut DVector<f64>,
    ) -> Result<SolveReport, ControlError> {
        let nv = self.workspace.nv;
        problem.validate(&self.workspace.dims, nv)?;
        if qdot.len() != nv {
            return Err(ControlError::VectorSize {
                what: "qdot",
                found: qdot.len(),
                expected: nv,
            });
        }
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

impl NullSpaceWorkspace {
    /// One pass of eq. (5) with the coordinates outside `free` fixed to `base`.
    fn pass(
        &mut self,
        problem: &StackProblem,
        settings: &SolverSettings,
        free: &[usize],
        base: &[f64],
        qdot: &mut [f64],
    ) {
        let nv = self.nv;
        qdot.copy_from_slice(base);
        let mut r = free.len();
        // K_0: selection of the free coordinates; `k` holds K (nv × r), `kt` its transpose.
        let n_levels = problem.levels.len();
        let mut first = true;
        for (i, level) in problem.levels.iter().enumerate() {
            let m = level.dim();
            if m == 0 || r == 0 {
                self.ranks[i] = 0;
                self.null_dims[i] = r;
                continue;
            }
            transpose(&mut self.jt, level.jacobian.as_slice(), m, nv);
            // y = ė* − J q̇_i.
            for row in 0..m {
                let jrow = &self.jt[row * nv..(row + 1) * nv];
                self.y[row] = level.desired[row] - dot(jrow, qdot);
            }
            // A = (J K)ᵀ (r × m): a gather while K is the selection, then
            // A[:, row] = Σ_j J[row, j] Kᵀ[:, j], skipping the zeros of sparse Jacobians.
            let a = self.decomposition.transposed_input(m, r);
            if first {
                for row in 0..m {
                    for (c, &j) in free.iter().enumerate() {
                        a[c + row * r] = self.jt[j + row * nv];
                    }
                }
            } else {
                for row in 0..m {
                    let col = &mut a[row * r..(row + 1) * r];
                    col.fill(0.0);
                    for j in 0..nv {
                        let x = self.jt[j + row * nv];
                        if x != 0.0 {
                            axpy(x, &self.kt[j * r..(j + 1) * r], col);
                        }
                    }
                }
            }
            self.decomposition.factor(settings);
            self.decomposition.solve(&self.y[..m], &mut self.u[..r]);
            let rank = self.decomposition.rank();
            if first {
                for (c, &j) in free.iter().enumerate() {
                    qdot[j] += self.u[c];
                }
            } else {
                gemv_n_acc(qdot, &self.k[..nv * r], &self.u[..r], nv, r);
            }
            self.ranks[i] = rank;
            let next_r = r - rank;
            self.null_dims[i] = next_r;
            if i + 1 < n_levels && next_r > 0 {
                let next = &mut self.k_next[..nv * next_r];
                if first && self.decomposition.is_fast() {
                    // K_1 = K_0 Q[:, p..r]: the rows of Q's tail scattered to the free
                    // coordinates.
                    let tail = &mut self.tq[..r * next_r];
                    self.decomposition.q_tail(tail);
                    next.fill(0.0);
                    for c in 0..next_r {
                        for (a, &j) in free.iter().enumerate() {
                            next[j + c * nv] = tail[a + c * r];
                        }
                    }
                } else {
                    let tq = &mut self.tq[..nv * r];
                    if first {
                        tq.fill(0.0);
                        for (a, &j) in free.iter().enumerate() {
                            tq[j + a * nv] = 1.0;
                        }
                    } else {
                        tq.copy_from_slice(&self.k[..nv * r]);
                    }
                    self.decomposition.apply_q_right(tq, nv, &mut self.scratch);
                    self.decomposition.null_basis(tq, nv, next);
                }
                std::mem::swap(&mut self.k, &mut self.k_next);
                transpose(&mut self.kt, &self.k[..nv * next_r], nv, next_r);
                first = false;
            }
            r = next_r;
        }
    }
}
