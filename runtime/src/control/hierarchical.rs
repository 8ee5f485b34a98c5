//! [`HierarchicalSolver`]: strict-priority least squares in nested null-space bases, eq.
//! (5) of the Agimus paper (after Escande, Mansard and Wieber's formulation).
//!
//! Conventions: velocities in the tangent space (`nv`), units of the model (m/s, rad/s).
//! All workspaces are allocated by [`HierarchicalSolver::new`];
//! [`HierarchicalSolver::solve`] does not allocate.
//!
//! # Method
//!
//! For levels `i = 0, 1, …` (highest priority first), with `q̇_0` given by the clamped
//! bounds and `K_0` the selection of the free coordinates:
//!
//! ```text
//! q̇_{i+1} = q̇_i + K_i (J_i K_i)⁺ (ė*_i − J_i q̇_i)        (5a)
//! K_{i+1} = K_i Z_i,  Z_i an orthonormal basis of ker(J_i K_i)   (5b)
//! ```
//!
//! `(J_i K_i)⁺` is the damped, rank-revealing pseudo-inverse of
//! [`super::StackSolverSettings`]; the decomposition is a pivoted Householder QR followed,
//! near a singularity, by a one-sided Jacobi SVD (well-conditioned tall or sparse-profile
//! levels use a plain QR instead, and a level whose Jacobian selects coordinates — a
//! posture level — under an explicit basis `K_i`, tall or square, is solved through `(J_i
//! K_i)ᵀ J_i K_i = I − FᵀF`, `F` the rows of `K_i` it does not select, when well
//! conditioned; see `decomposition.rs`). `K_i` has orthonormal columns and shrinks by the
//! rank of each level, so lower levels work on ever smaller matrices. Velocity bounds are
//! inequalities above every level, handled by the clamping loop of `clamping.rs`.
//!
//! Passes after the first of a solve (more clamped coordinates `D`) keep the bases `K_i`
//! and the decompositions of the last full pass: when every level above `i` has full rank
//! in both problems, the null space the clamped problem gives level `i` is `range(K_i) ∩
//! {q̇_D = 0}`, so level `i` solves `J_i K_i u = ė*_i − J_i q̇` on `{u : K_i[D, :] u = 0}`,
//! from its existing factorisation (`LevelDecomposition::constrained_solve`). That update
//! is used only where it is exactly the undamped full-rank solve a refactorisation would
//! make (guaranteed singular-value bounds); otherwise the pass is computed from scratch.
//!
//! The basis after the first level, `K_1 = K_0 Q_0 [0; I]` (`Q_0` the orthogonal factor of
//! the first level's decomposition, on its fast path), is not formed: the next level reads
//! it through `Q_0`'s reflectors (`J K_1`, `K_1 u`, and in updates the rows `K_1[D, :]`),
//! and builds its own successor directly as `K_0 Q_0 [0; Q_1 [0; I]]`; it is formed only
//! when that level is not on its fast path and has levels after it.

use nalgebra::DVector;

use super::clamping::{BoundClamping, SolveReport};
use super::decomposition::{orthonormal_columns, ConstraintScratch, LevelDecomposition};
use super::{ControlError, StackProblem, StackSolverSettings};
use crate::math::dense::{axpy, gemv_n_acc, transpose};

/// Hierarchical solver in null-space bases (eq. 5), set up for fixed level dimensions.
#[derive(Clone, Debug)]
pub struct HierarchicalSolver {
    settings: StackSolverSettings,
    workspace: NullSpaceWorkspace,
    clamping: BoundClamping,
}

#[derive(Clone, Debug)]
struct NullSpaceWorkspace {
    nv: usize,
    dims: Vec<usize>,
    /// One decomposition per level, kept after a full pass for the updates.
    decompositions: Vec<LevelDecomposition>,
    /// `n_levels` slots of `nv × nv`: slot `s` holds a basis `K` (`nv × cols`), column-major.
    bases: Vec<f64>,
    /// Per level, in the last full pass: the slot of its `K_i`, and its number of columns.
    level_slot: Vec<usize>,
    level_cols: Vec<usize>,
    /// Per level, in the last full pass: `Some(l)` when its `K_i` is not in its slot but
    /// implicit, `K_i = S Q_l [0; I]` (`S` the selection `K_0`, `Q_l` the reflectors of level
    /// `l`, the first level, on its fast path): see `full_pass`.
    level_implicit: Vec<Option<usize>>,
    kt: Vec<f64>,
    tq: Vec<f64>,
    y: Vec<f64>,
    u: Vec<f64>,
    scratch: Vec<f64>,
    ranks: Vec<usize>,
    null_dims: Vec<usize>,
    /// The free coordinates of the last full pass, and whether it belongs to this solve.
    reference_free: Vec<bool>,
    /// The same free coordinates, increasing: the columns of the selection `K_0`.
    reference_free_list: Vec<usize>,
    reference_valid: bool,
    /// Update scratch: the current free set as a mask, the coordinates clamped since the full
    /// pass, `K_i[D, :]ᵀ` and its orthonormal basis `Y_i` (`r × c`).
    in_free: Vec<bool>,
    added: Vec<usize>,
    g: Vec<f64>,
    yc: Vec<f64>,
    constraint: ConstraintScratch,
    updated_passes: usize,
    /// Per level and column `j` (at `i nv + j`): the rows `lo..hi` of `J_i[:, j]` outside
    /// which it is zero, found once per solve (the Jacobians do not change between passes).
    nonzero_rows: Vec<[usize; 2]>,
    /// Per level, found with `nonzero_rows`: whether `J_i` selects coordinates (every row a
    /// single 1 in a column of its own, every other entry 0), as a posture level does.
    selection: Vec<bool>,
    row_seen: Vec<bool>,
}

impl HierarchicalSolver {
    /// A solver for levels of the given dimensions (rows) over `nv` velocity coordinates.
    pub fn new(level_dims: &[usize], nv: usize, settings: StackSolverSettings) -> Self {
        let max_m = level_dims.iter().copied().max().unwrap_or(0);
        let n_levels = level_dims.len();
        HierarchicalSolver {
            settings,
            workspace: NullSpaceWorkspace {
                nv,
                dims: level_dims.to_vec(),
                decompositions: level_dims
                    .iter()
                    .map(|&m| LevelDecomposition::new(m, nv))
                    .collect(),
                bases: vec![0.0; n_levels.max(1) * nv * nv],
                level_slot: vec![0; n_levels],
                level_cols: vec![0; n_levels],
                level_implicit: vec![None; n_levels],
                kt: vec![0.0; nv * nv],
                tq: vec![0.0; nv * nv],
                y: vec![0.0; max_m],
                u: vec![0.0; nv],
                scratch: vec![0.0; nv],
                ranks: vec![0; n_levels],
                null_dims: vec![0; n_levels],
                reference_free: vec![false; nv],
                reference_free_list: Vec::with_capacity(nv),
                reference_valid: false,
                in_free: vec![false; nv],
                added: Vec::with_capacity(nv),
                g: vec![0.0; nv * nv],
                yc: vec![0.0; nv * nv],
                constraint: ConstraintScratch::new(max_m, nv),
                updated_passes: 0,
                nonzero_rows: vec![[0, 0]; n_levels * nv],
                selection: vec![false; n_levels],
                row_seen: vec![false; max_m],
            },
            clamping: BoundClamping::new(nv),
        }
    }

    /// Settings in use.
    pub fn settings(&self) -> &StackSolverSettings {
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

    /// Holds the coordinates where `fixed` is true (length nv) at zero velocity in every later
    /// solve: the levels act on the other coordinates only (`K_0` selects them).
    pub fn set_fixed_coordinates(&mut self, fixed: &[bool]) -> Result<(), ControlError> {
        if fixed.len() != self.workspace.nv {
            return Err(ControlError::VectorSize {
                what: "fixed coordinates",
                found: fixed.len(),
                expected: self.workspace.nv,
            });
        }
        self.clamping.set_fixed(fixed);
        Ok(())
    }

    /// The coordinates held at zero velocity (see [`Self::set_fixed_coordinates`]).
    pub fn fixed_coordinates(&self) -> &[bool] {
        self.clamping.fixed()
    }

    /// Rank of level `level` in the last solve (its `J_i K_i`).
    pub fn level_rank(&self, level: usize) -> usize {
        self.workspace.ranks[level]
    }

    /// Dimension of the null space left after level `level` in the last solve.
    pub fn null_space_dim_after(&self, level: usize) -> usize {
        self.workspace.null_dims[level]
    }

    /// Number of passes of the last solve that updated the factorisation of its first pass
    /// instead of refactorising every level (see `clamping.rs`); at most `passes − 1`.
    pub fn updated_passes(&self) -> usize {
        self.workspace.updated_passes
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
        workspace.reference_valid = false;
        workspace.updated_passes = 0;
        workspace.find_nonzero_rows(problem);
        Ok(self.clamping.run(
            &problem.bounds,
            &settings,
            qdot.as_mut_slice(),
            |free, base, out| workspace.pass(problem, &settings, free, base, out),
        ))
    }
}

impl NullSpaceWorkspace {
    /// Fills `nonzero_rows` and `selection` from the Jacobians of `problem`.
    fn find_nonzero_rows(&mut self, problem: &StackProblem) {
        let nv = self.nv;
        for (i, level) in problem.levels.iter().enumerate() {
            let m = level.dim();
            let ranges = &mut self.nonzero_rows[i * nv..(i + 1) * nv];
            if m == 0 {
                ranges.fill([0, 0]);
                self.selection[i] = false;
                continue;
            }
            for (range, col) in ranges
                .iter_mut()
                .zip(level.jacobian.as_slice().chunks_exact(m))
            {
                *range = match col.iter().position(|&x| x != 0.0) {
                    None => [0, 0],
                    Some(lo) => [
                        lo,
                        m - col.iter().rev().position(|&x| x != 0.0).unwrap_or(0),
                    ],
                };
            }
            // A selection: each column empty or a single 1, each row hit exactly once.
            let seen = &mut self.row_seen[..m];
            seen.fill(false);
            let mut hits = 0;
            let mut selection = true;
            for (col, &[lo, hi]) in level.jacobian.as_slice().chunks_exact(m).zip(&*ranges) {
                if lo == hi {
                    continue;
                }
                if hi != lo + 1 || col[lo] != 1.0 || seen[lo] {
                    selection = false;
                    break;
                }
                seen[lo] = true;
                hits += 1;
            }
            self.selection[i] = selection && hits == m;
        }
    }

    /// One pass of eq. (5) with the coordinates outside `free` fixed to `base`: an update of
    /// the last full pass of this solve when it applies exactly, a full pass otherwise.
    fn pass(
        &mut self,
        problem: &StackProblem,
        settings: &StackSolverSettings,
        free: &[usize],
        base: &[f64],
        qdot: &mut [f64],
    ) {
        if self.update_pass(problem, settings, free, base, qdot) {
            self.updated_passes += 1;
        } else {
            self.full_pass(problem, settings, free, base, qdot);
        }
    }

    /// The pass with the coordinates `D` clamped since the last full pass, from that pass's
    /// factorisations: the levels keep their bases `K_i` and solve on the subspace
    /// `{u : K_i[D, :] u = 0}` (`LevelDecomposition::constrained_solve`). With every level above
    /// of full rank in both problems, `range(K_i) ∩ {q̇_D = 0}` is exactly the null space the
    /// full pass would hand to level `i`, so the result is the same. Returns `false` (with
    /// `qdot` unspecified) when some level does not allow an exact update.
    fn update_pass(
        &mut self,
        problem: &StackProblem,
        settings: &StackSolverSettings,
        free: &[usize],
        base: &[f64],
        qdot: &mut [f64],
    ) -> bool {
        if !self.reference_valid {
            return false;
        }
        let nv = self.nv;
        self.in_free.fill(false);
        for &j in free {
            if !self.reference_free[j] {
                return false;
            }
            self.in_free[j] = true;
        }
        self.added.clear();
        for j in 0..nv {
            if self.reference_free[j] && !self.in_free[j] {
                self.added.push(j);
            }
        }
        let c = self.added.len();
        if c == 0 {
            return false;
        }
        qdot.copy_from_slice(base);
        for (i, level) in problem.levels.iter().enumerate() {
            let m = level.dim();
            let r = self.level_cols[i];
            if m == 0 || r == 0 {
                self.ranks[i] = 0;
                self.null_dims[i] = r.saturating_sub(c);
                continue;
            }
            let k = &self.bases[self.level_slot[i] * nv * nv..][..nv * r];
            let implicit = self.level_implicit[i].map(|l| &self.decompositions[l]);
            // G = K_i[D, :]ᵀ (r × c), then Y_i (r × c_i) spanning it: c_i < c when levels
            // above already fix some clamped directions.
            let g = &mut self.g[..r * c];
            for (d, &j) in self.added.iter().enumerate() {
                if let Some(dl) = implicit {
                    // K_i[j, :]ᵀ = (Q_lᵀ e_pos)[p_l..], pos the place of j among the free.
                    let pos = self.reference_free_list.binary_search(&j).unwrap_or(0);
                    let x = &mut self.scratch[..self.reference_free_list.len()];
                    x.fill(0.0);
                    x[pos] = 1.0;
                    dl.apply_qt(x);
                    g[d * r..(d + 1) * r].copy_from_slice(&x[x.len() - r..]);
                } else {
                    for a in 0..r {
                        g[a + d * r] = k[j + a * nv];
                    }
                }
            }
            let Some(ci) = orthonormal_columns(g, r, c, &mut self.constraint, &mut self.yc) else {
                return false;
            };
            // rhs = ė* − J q̇ (column-major J, skipping the zero velocities and the zero rows
            // at either end of each column).
            let rhs = &mut self.y[..m];
            rhs.copy_from_slice(level.desired.as_slice());
            subtract_jacobian_times(
                rhs,
                level.jacobian.as_slice(),
                &self.nonzero_rows[i * nv..(i + 1) * nv],
                qdot,
            );
            let Some(rank) = self.decompositions[i].constrained_solve(
                rhs,
                &self.yc[..r * ci],
                ci,
                settings,
                &mut self.constraint,
                &mut self.u[..r],
            ) else {
                return false;
            };
            if let Some(l) = self.level_implicit[i] {
                add_implicit(
                    &self.decompositions[l],
                    &self.reference_free_list,
                    &self.u[..r],
                    &mut self.scratch,
                    qdot,
                );
            } else if self.level_slot[i] == 0 {
                // K_i is still the selection K_0 of the reference's free coordinates.
                for (&j, &uc) in self.reference_free_list.iter().zip(&self.u[..r]) {
                    qdot[j] += uc;
                }
            } else {
                gemv_n_acc(qdot, k, &self.u[..r], nv, r);
            }
            self.ranks[i] = rank;
            self.null_dims[i] = r - ci - rank;
        }
        // K_i[D, :] u = 0 holds to rounding only: put the clamped coordinates exactly on
        // their bound.
        for (q, (&b, &f)) in qdot.iter_mut().zip(base.iter().zip(&self.in_free)) {
            if !f {
                *q = b;
            }
        }
        true
    }

    /// One pass of eq. (5) from scratch; it becomes the reference of later updates.
    fn full_pass(
        &mut self,
        problem: &StackProblem,
        settings: &StackSolverSettings,
        free: &[usize],
        base: &[f64],
        qdot: &mut [f64],
    ) {
        let nv = self.nv;
        let slot_len = nv * nv;
        qdot.copy_from_slice(base);
        let mut r = free.len();
        // K_0: selection of the free coordinates, in slot 0; `kt` holds the transpose of the
        // current K (nv × r) once it is no longer the selection.
        {
            let k0 = &mut self.bases[..nv * r];
            k0.fill(0.0);
            for (c, &j) in free.iter().enumerate() {
                k0[j + c * nv] = 1.0;
            }
        }
        let mut slot = 0;
        let n_levels = problem.levels.len();
        let mut first = true;
        // `Some(l)`: the current K is implicit, `S Q_l [0; I]` (not in its slot).
        let mut implicit: Option<usize> = None;
        for (i, level) in problem.levels.iter().enumerate() {
            self.level_slot[i] = slot;
            self.level_cols[i] = r;
            self.level_implicit[i] = implicit;
            let m = level.dim();
            if m == 0 || r == 0 {
                self.ranks[i] = 0;
                self.null_dims[i] = r;
                continue;
            }
            let (above, rest) = self.decompositions.split_at_mut(i);
            let decomposition = &mut rest[0];
            // J is column-major (m × nv): J[row, j] = jac[row + j m].
            let jac = level.jacobian.as_slice();
            // y = ė* − J q̇_i, by columns, skipping the zero velocities and the zero rows at
            // either end of each column.
            let nonzero_rows = &self.nonzero_rows[i * nv..(i + 1) * nv];
            let y = &mut self.y[..m];
            y.copy_from_slice(level.desired.as_slice());
            subtract_jacobian_times(y, jac, nonzero_rows, qdot);
            // A = (J K)ᵀ (r × m): a gather while K is the selection, then
            // A[:, row] = Σ_j J[row, j] Kᵀ[:, j] (j increasing), skipping the zeros of sparse
            // Jacobians; J is read by columns (contiguous), each A column receiving its terms
            // in the same order as a row-by-row loop would.
            let a = decomposition.transposed_input(m, r);
            if first {
                for row in 0..m {
                    for (c, &j) in free.iter().enumerate() {
                        a[c + row * r] = jac[row + j * m];
                    }
                }
            } else if let Some(l) = implicit {
                // A[:, row] = K_iᵀ J[row, :]ᵀ = (Q_lᵀ S ᵀ J[row, :]ᵀ)[p_l..].
                let dl = &above[l];
                let x = &mut self.scratch[..free.len()];
                for (row, col) in a.chunks_exact_mut(r).enumerate() {
                    for (xc, &j) in x.iter_mut().zip(free) {
                        *xc = jac[row + j * m];
                    }
                    dl.apply_qt(x);
                    col.copy_from_slice(&x[free.len() - r..]);
                }
            } else {
                a.fill(0.0);
                for (j, (jcol, &[lo, hi])) in jac.chunks_exact(m).zip(nonzero_rows).enumerate() {
                    let ktj = &self.kt[j * r..(j + 1) * r];
                    for (col, &x) in a[lo * r..hi * r].chunks_exact_mut(r).zip(&jcol[lo..hi]) {
                        if x != 0.0 {
                            axpy(x, ktj, col);
                        }
                    }
                }
            }
            // A selection level under an explicit basis (`J K = K[S, :]`, `kt` holding `Kᵀ`):
            // the complement route, with `Fᵀ` the columns of `Kᵀ` of the coordinates `J` does
            // not select (the zero columns of `J`); the QR route when it declines.
            let complement = !first && implicit.is_none() && self.selection[i] && m >= r && {
                let nf = nonzero_rows.iter().filter(|&&[lo, hi]| lo == hi).count();
                let ft = decomposition.complement_input(nf);
                let cols = nonzero_rows
                    .iter()
                    .enumerate()
                    .filter(|(_, &[lo, hi])| lo == hi);
                for (out, (j, _)) in ft.chunks_exact_mut(r).zip(cols) {
                    out.copy_from_slice(&self.kt[j * r..(j + 1) * r]);
                }
                decomposition.factor_complement(settings)
            };
            if !complement {
                decomposition.factor(settings);
            }
            decomposition.solve(&self.y[..m], &mut self.u[..r]);
            let rank = decomposition.rank();
            let (head, tail) = self.bases.split_at_mut((slot + 1) * slot_len);
            let k = &mut head[slot * slot_len..slot * slot_len + nv * r];
            if first {
                for (c, &j) in free.iter().enumerate() {
                    qdot[j] += self.u[c];
                }
            } else if let Some(l) = implicit {
                add_implicit(&above[l], free, &self.u[..r], &mut self.scratch, qdot);
            } else {
                gemv_n_acc(qdot, k, &self.u[..r], nv, r);
            }
            self.ranks[i] = rank;
            let next_r = r - rank;
            self.null_dims[i] = next_r;
            if i + 1 < n_levels && next_r > 0 && first && decomposition.is_fast() {
                // K_{i+1} = S Q_i [0; I] stays implicit: the next level forms J K from the
                // reflectors (cheaper than the nv × next_r product), and builds its own next
                // basis as S Q_i [0; Q_{i+1} [0; I]], without K_{i+1} Q_{i+1} in nv rows.
                implicit = Some(i);
                slot = i + 1;
                first = false;
                r = next_r;
                continue;
            }
            if let (Some(l), true) = (implicit, i + 1 < n_levels && next_r > 0) {
                let dl = &above[l];
                let r0 = free.len();
                if decomposition.is_fast() {
                    // K_{i+1} = S Q_l [0; Q_i [0; I]], into slot i + 1.
                    let next = &mut tail[(i - slot) * slot_len..][..nv * next_r];
                    let qt = &mut self.tq[..r * next_r];
                    decomposition.q_tail(qt);
                    let cols = &mut self.g[..r0 * next_r];
                    for (col, q) in cols.chunks_exact_mut(r0).zip(qt.chunks_exact(r)) {
                        col[..r0 - r].fill(0.0);
                        col[r0 - r..].copy_from_slice(q);
                    }
                    dl.apply_q_columns(cols);
                    next.fill(0.0);
                    for (out, col) in next.chunks_exact_mut(nv).zip(cols.chunks_exact(r0)) {
                        for (&j, &x) in free.iter().zip(col) {
                            out[j] = x;
                        }
                    }
                    transpose(&mut self.kt, next, nv, next_r);
                    slot = i + 1;
                    implicit = None;
                    r = next_r;
                    continue;
                }
                // Otherwise K_i itself, S Q_l [0; I], into its slot, for the general path
                // below. (A last level keeps its K_i implicit: the updates handle both.)
                let qt = &mut self.tq[..r0 * r];
                dl.q_tail(qt);
                k.fill(0.0);
                for (out, col) in k.chunks_exact_mut(nv).zip(qt.chunks_exact(r0)) {
                    for (&j, &x) in free.iter().zip(col) {
                        out[j] = x;
                    }
                }
                self.level_implicit[i] = None;
                implicit = None;
            }
            let k = &*k;
            if i + 1 < n_levels && next_r > 0 {
                // K_{i+1} goes to slot i + 1 (> slot: the slots in use are never overwritten).
                let next_slot = i + 1;
                let next = &mut tail[(next_slot - slot - 1) * slot_len..][..nv * next_r];
                if first && decomposition.is_fast() {
                    // K_1 = K_0 Q[:, p..r]: the rows of Q's tail scattered to the free
                    // coordinates.
                    let qt = &mut self.tq[..r * next_r];
                    decomposition.q_tail(qt);
                    next.fill(0.0);
                    for c in 0..next_r {
                        for (a, &j) in free.iter().enumerate() {
                            next[j + c * nv] = qt[a + c * r];
                        }
                    }
                } else {
                    let tq = &mut self.tq[..nv * r];
                    tq.copy_from_slice(k);
                    decomposition.apply_q_right(tq, nv, &mut self.scratch);
                    decomposition.null_basis(tq, nv, next);
                }
                transpose(&mut self.kt, next, nv, next_r);
                slot = next_slot;
                first = false;
            }
            r = next_r;
        }
        self.reference_free.fill(false);
        for &j in free {
            self.reference_free[j] = true;
        }
        self.reference_free_list.clear();
        self.reference_free_list.extend_from_slice(free);
        self.reference_valid = true;
    }
}

/// `y −= J q̇` for a column-major `J` (`y.len()` rows) whose column `j` is zero outside the rows
/// `nonzero_rows[j]`, skipping the zero velocities: per entry the same operations, in the same
/// order, as subtracting every column (the skipped terms are exact zeros).
fn subtract_jacobian_times(y: &mut [f64], jac: &[f64], nonzero_rows: &[[usize; 2]], qdot: &[f64]) {
    let m = y.len();
    for ((jcol, &[lo, hi]), &qj) in jac.chunks_exact(m).zip(nonzero_rows).zip(qdot) {
        if qj != 0.0 {
            axpy(-qj, &jcol[lo..hi], &mut y[lo..hi]);
        }
    }
}

/// `qdot += K u` for an implicit `K = S Q_l [0; I]` (`dl` the decomposition of level `l`,
/// `free` the coordinates `S` selects): `Q_l [0; u]` scattered to `free`; `scratch` of length
/// at least `free.len()`.
fn add_implicit(
    dl: &LevelDecomposition,
    free: &[usize],
    u: &[f64],
    scratch: &mut [f64],
    qdot: &mut [f64],
) {
    let r0 = free.len();
    let x = &mut scratch[..r0];
    x[..r0 - u.len()].fill(0.0);
    x[r0 - u.len()..].copy_from_slice(u);
    dl.apply_q(x);
    for (&j, &xj) in free.iter().zip(x.iter()) {
        qdot[j] += xj;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ExplicitNullSpaceSolver;
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// SoT_6-like sizes (nv 38): a dense balance level, a grasp, one coordinate, then a
    /// posture level selecting the 32 coordinates after the first 6; `spoil` 1 moves the 1 of
    /// row 1 into row 0 (a row with two ones, a zero row), 2 puts a 2 instead of a 1, 3 adds a
    /// second nonzero to the column of row 0 (none of them is a selection).
    fn problem(rng: &mut ChaCha8Rng, spoil: usize) -> StackProblem {
        let (nv, dims) = (38, [14, 6, 1, 32]);
        let mut p = StackProblem::new(&dims, nv);
        for level in &mut p.levels {
            level.jacobian = DMatrix::from_fn(level.dim(), nv, |_, _| rng.random_range(-1.0..1.0));
            level.desired = DVector::from_fn(level.dim(), |_, _| rng.random_range(-1.0..1.0));
        }
        p.levels[2].jacobian.fill(0.0);
        p.levels[2].jacobian[(0, 27)] = 1.0;
        let post = &mut p.levels[3].jacobian;
        post.fill(0.0);
        for k in 0..32 {
            post[(k, 6 + k)] = 1.0;
        }
        match spoil {
            1 => {
                post[(1, 7)] = 0.0;
                post[(0, 7)] = 1.0;
            }
            2 => post[(5, 11)] = 2.0,
            3 => post[(1, 6)] = 0.5,
            _ => {}
        }
        p
    }

    #[test]
    fn selection_level_takes_the_complement_route_and_matches_the_projector() {
        let mut rng = ChaCha8Rng::seed_from_u64(909);
        let (nv, dims) = (38, [14, 6, 1, 32]);
        let mut updated = 0;
        for case in 0..24 {
            let spoil = case % 4;
            let mut p = problem(&mut rng, spoil);
            let settings = if case % 2 == 0 {
                StackSolverSettings::undamped()
            } else {
                StackSolverSettings::default()
            };
            let mut s = HierarchicalSolver::new(&dims, nv, settings);
            let mut b = ExplicitNullSpaceSolver::new(&dims, nv, settings);
            let (mut q, mut qb) = (DVector::zeros(nv), DVector::zeros(nv));
            let _ = s.solve(&p, &mut q).unwrap();
            let _ = b.solve(&p, &mut qb).unwrap();
            assert_eq!(
                s.workspace.decompositions[3].is_complement(),
                spoil == 0,
                "case {case}"
            );
            assert!(
                (&q - &qb).amax() < 1e-10,
                "case {case}: {}",
                (&q - &qb).amax()
            );
            // Clamped coordinates: the updates of the complement route.
            let loose = q.amax() + 1.0;
            p.bounds.lower.fill(-loose);
            p.bounds.upper.fill(loose);
            for _ in 0..1 + case % 4 {
                let j = rng.random_range(0..nv);
                let v = q[j] * rng.random_range(0.2..0.8);
                if q[j] > 0.0 {
                    p.bounds.upper[j] = v;
                } else {
                    p.bounds.lower[j] = v;
                }
            }
            let report = s.solve(&p, &mut q).unwrap();
            if spoil == 0 && s.updated_passes() > 0 {
                updated += s.updated_passes();
                assert!(s.workspace.decompositions[3].is_complement(), "case {case}");
            }
            let rb = b.solve(&p, &mut qb).unwrap();
            assert_eq!(report, rb, "case {case}");
            assert!(
                (&q - &qb).amax() < 1e-10,
                "case {case}: {}",
                (&q - &qb).amax()
            );
        }
        assert!(
            updated >= 5,
            "only {updated} updated passes on the complement route"
        );
    }
}
