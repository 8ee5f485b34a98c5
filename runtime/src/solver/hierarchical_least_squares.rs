//! [`HierarchicalLeastSquares`]: the Newton step of a prioritised set of linearised
//! constraints, by nested rank-revealing QR decompositions (allocation-free once built).
//!
//! Problem: given levels `l = 0, 1, ..` (0 = highest priority) with Jacobians `J_l` (`m_l ×
//! nv`) and targets `b_l` (`m_l`), find `v ∈ ℝ^nv` that solves `J_0 v = b_0` in the
//! least-squares sense, then `J_1 v = b_1` in the least-squares sense among the solutions
//! of level 0 (i.e. in its null space), and so on; the remaining freedom is used to make
//! `|v|` minimal.
//!
//! # Method
//!
//! A hierarchical complete orthogonal decomposition. Level 0's transposed Jacobian `J_0ᵀ`
//! is factored by Householder QR with column pivoting, `J_0ᵀ P_0 = Q_0 [R_0; 0]`, stopping
//! at its numerical rank `r_0` (a pivot `|R_kk| ≤ rank_tolerance · max(1, |R_00|)` ends the
//! factorisation; the pivot is, among the columns whose trailing norm is within a factor 10
//! of the largest, the one whose last nonzero row comes first, so sparse rows such as a
//! foot's are factored while the reflections still touch few rows). In the coordinates `z =
//! Q_0ᵀ v`, the first `r_0` coordinates span the row space of `J_0`, found by a forward
//! substitution with `R_0ᵀ`, and the other `nv - r_0` coordinates span its null space. The
//! lower levels' transposed Jacobians are transformed by the same reflections, their
//! targets are reduced by what the higher levels already produce, and level 1 is factored
//! on the null-space rows only, and so on. At the end the unused coordinates are zero and
//! `v` is rebuilt by applying the reflections in reverse order. A level with more rows than
//! its rank (redundant or conflicting rows) is solved in the least-squares sense on its
//! triangular factor: the `k` equations past the rank enter through a `k × k` system
//! (Woodbury), so a level with one or two dependent rows (a contact offset outside one edge
//! of its polygon) costs little more than a square one.
//!
//! Optional damping `λ ≥ 0` gives the damped least-squares solution `min |R_lᵀ y - c|² + λ
//! |y|²` of every level, which bounds the step near singularities.
//!
//! A set of *frozen* velocity coordinates (joint-limit saturation) may be given: their
//! columns are removed from every Jacobian, so the step leaves them at zero. After a
//! single-level solve, [`HierarchicalLeastSquares::freeze`] gives the same result for a few
//! coordinates without factoring again (a correction within the null space of the rows).
//!
//! Cost: `O(nv · m²)` flops for `m` constraint rows in total, less when Jacobian rows end
//! early (a reflector acts only on the rows its vector can be nonzero on: up to the last
//! nonzero row of the pivots so far); no heap allocation in
//! [`HierarchicalLeastSquares::solve`].

use std::ops::Range;

use nalgebra::{DMatrix, DVector};

use crate::math::dense::{self, axpy, dot, transpose, Definite};

/// Fraction of a column's squared norm below which its downdated norm is recomputed
/// (the downdate `|x|² - r²` loses all precision once it cancels to this level).
const DOWNDATE_RECOMPUTE: f64 = 1e-4;

/// A column whose trailing norm is at least this fraction of the largest one may be chosen
/// as the pivot when it ends earlier (fewer rows to reflect); the largest column still
/// decides the rank.
const SPARSE_PIVOT_RATIO: f64 = 0.1;

/// Settings of the rank decision and damping of [`HierarchicalLeastSquares`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RankSettings {
    /// Relative pivot threshold: a pivot `|R_kk| ≤ rank_tolerance · max(1, |R_00|)` ends the
    /// factorisation of a level (unitless).
    pub rank_tolerance: f64,
    /// Damping `λ` of the triangular solves (in squared units of the Jacobian); 0 disables it.
    pub damping: f64,
}

impl Default for RankSettings {
    fn default() -> Self {
        RankSettings {
            rank_tolerance: 1e-10,
            damping: 0.0,
        }
    }
}

/// Preallocated workspace of the hierarchical least-squares step; see the module doc.
#[derive(Clone, Debug)]
pub struct HierarchicalLeastSquares {
    nv: usize,
    /// Column offset of every level in `bt`, plus the total at the end.
    offsets: Vec<usize>,
    /// Transposed Jacobians of all levels, side by side (`nv × m`); overwritten by the
    /// factorisation (Householder vectors below the diagonal of each level's block).
    bt: DMatrix<f64>,
    /// Targets of all levels (`m`); overwritten.
    b: DVector<f64>,
    /// Householder coefficients, one per column of `bt`.
    tau: Vec<f64>,
    /// Per column of `bt`: one past its last row that may be nonzero (during a level's
    /// factorisation), then one past the last nonzero row of its Householder vector.
    /// Reflections act on rows up to it only: the rows below are zero in the vector.
    extent: Vec<usize>,
    /// Column permutation of every level (indices local to the level).
    perm: Vec<usize>,
    /// Squared norms of the trailing parts of the columns (pivoting), downdated step by step.
    norms: Vec<f64>,
    /// The squared norm of every column when it was last computed in full (the downdate
    /// cancels: it is recomputed once it falls below `DOWNDATE_RECOMPUTE` of this).
    norms_computed: Vec<f64>,
    /// Numerical rank of every level.
    ranks: Vec<usize>,
    /// First free coordinate of every level.
    starts: Vec<usize>,
    /// Transformed unknowns `z`.
    z: DVector<f64>,
    /// Damped solve scratch (`m_max × m_max`) and right-hand side.
    gram: DMatrix<f64>,
    rhs: DVector<f64>,
    /// The extra equations of an overdetermined level, `R_11⁻¹ r_j` (`m_max²` entries).
    extra: DVector<f64>,
    /// `P e_i` of the coordinates [`Self::freeze`] holds (`nv × MAX_FROZEN_UPDATE`).
    null_images: DMatrix<f64>,
}

/// Largest number of coordinates [`HierarchicalLeastSquares::freeze`] holds by its update
/// (more are left to a new solve).
const MAX_FROZEN_UPDATE: usize = 4;

/// Smallest `|P e_i|²` (the share of coordinate `i` in the null space, in [0, 1]) for which
/// [`HierarchicalLeastSquares::freeze`] updates the solution (below, holding the coordinate
/// would change the residual: a new solve decides).
const FROZEN_UPDATE_PIVOT: f64 = 1e-6;

impl HierarchicalLeastSquares {
    /// A workspace for `nv` unknowns and levels of `level_sizes[l]` rows each.
    pub fn new(nv: usize, level_sizes: &[usize]) -> Self {
        let mut offsets = Vec::with_capacity(level_sizes.len() + 1);
        let mut total = 0;
        for &m in level_sizes {
            offsets.push(total);
            total += m;
        }
        offsets.push(total);
        let m_max = level_sizes.iter().copied().max().unwrap_or(0);
        HierarchicalLeastSquares {
            nv,
            offsets,
            bt: DMatrix::zeros(nv, total),
            b: DVector::zeros(total),
            tau: vec![0.0; total],
            extent: vec![0; total],
            perm: vec![0; total],
            norms: vec![0.0; total],
            norms_computed: vec![0.0; total],
            ranks: vec![0; level_sizes.len()],
            starts: vec![0; level_sizes.len()],
            z: DVector::zeros(nv),
            gram: DMatrix::zeros(m_max, m_max),
            rhs: DVector::zeros(m_max),
            extra: DVector::zeros(m_max * m_max),
            null_images: DMatrix::zeros(nv, MAX_FROZEN_UPDATE),
        }
    }

    /// Number of unknowns.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Total number of rows of all levels.
    pub fn rows(&self) -> usize {
        self.offsets[self.offsets.len() - 1]
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.ranks.len()
    }

    /// Numerical rank of every level found by the last [`Self::solve`] (rank within the null
    /// space of the levels above).
    pub fn ranks(&self) -> &[usize] {
        &self.ranks
    }

    /// Solves the hierarchy for the stacked Jacobian `jacobian` (`m × nv`, the levels' rows in
    /// order) and stacked target `target` (`m`), with the velocity coordinates `k` where
    /// `frozen[k]` is true kept at zero. Writes `v` (`nv`).
    ///
    /// Dimensions must match the workspace (checked with debug assertions only: this is the
    /// inner loop of the projector, whose constructor checks them).
    pub fn solve(
        &mut self,
        jacobian: &DMatrix<f64>,
        target: &[f64],
        frozen: &[bool],
        settings: &RankSettings,
        v: &mut [f64],
    ) {
        let nv = self.nv;
        let m = self.rows();
        debug_assert_eq!(jacobian.nrows(), m);
        debug_assert_eq!(jacobian.ncols(), nv);
        transpose(self.bt.as_mut_slice(), jacobian.as_slice(), m, nv);
        self.solve_bt(target, frozen, settings, v);
    }

    /// [`Self::solve`] given the transposed Jacobian `jacobian_t` (`nv × m` column-major:
    /// column r is row r of the Jacobian), which saves the transposition.
    pub fn solve_transposed(
        &mut self,
        jacobian_t: &[f64],
        target: &[f64],
        frozen: &[bool],
        settings: &RankSettings,
        v: &mut [f64],
    ) {
        debug_assert_eq!(jacobian_t.len(), self.nv * self.rows());
        self.bt.as_mut_slice().copy_from_slice(jacobian_t);
        self.solve_bt(target, frozen, settings, v);
    }

    /// The solve on `bt` (the transposed Jacobian, already in place).
    fn solve_bt(
        &mut self,
        target: &[f64],
        frozen: &[bool],
        settings: &RankSettings,
        v: &mut [f64],
    ) {
        let nv = self.nv;
        let m = self.rows();
        debug_assert_eq!(target.len(), m);
        debug_assert_eq!(v.len(), nv);
        for (k, _) in frozen.iter().take(nv).enumerate().filter(|(_, &f)| f) {
            for j in 0..m {
                self.bt[(k, j)] = 0.0;
            }
        }
        self.b.copy_from_slice(target);
        self.z.fill(0.0);
        let mut start = 0;
        for level in 0..self.levels() {
            let (c0, c1) = (self.offsets[level], self.offsets[level + 1]);
            self.starts[level] = start;
            // Reduce the targets by what the levels above already produce: b -= Bᵀ[0..start] z.
            for j in c0..c1 {
                let column = &self.bt.as_slice()[j * nv..j * nv + start];
                self.b[j] -= dot(column, &self.z.as_slice()[..start]);
            }
            let rank = self.factor_level(level, start, settings.rank_tolerance);
            self.ranks[level] = rank;
            self.solve_level(level, start, rank, settings.damping);
            // Transform the lower levels by this level's reflections.
            for k in 0..rank {
                let col = c0 + k;
                let tau = self.tau[col];
                if tau == 0.0 {
                    continue;
                }
                let end = self.extent[col];
                apply_reflection(&mut self.bt, col, c1..m, start + k, end, tau);
            }
            start += rank;
        }
        // Rebuild v = Q_0 (Q_1 (...) z): reflections in reverse order.
        for level in (0..self.levels()).rev() {
            let c0 = self.offsets[level];
            let s0 = self.starts[level];
            for k in (0..self.ranks[level]).rev() {
                let col = c0 + k;
                let tau = self.tau[col];
                if tau == 0.0 {
                    continue;
                }
                let row0 = s0 + k;
                let end = self.extent[col];
                let u = &self.bt.as_slice()[col * nv + row0 + 1..col * nv + end];
                dense::reflect(u, tau, &mut self.z.as_mut_slice()[row0..end]);
            }
        }
        v.copy_from_slice(self.z.as_slice());
    }

    /// After a [`Self::solve`] of a single level without frozen coordinates that gave `v`,
    /// updates `v` to the solution with the coordinates `indices` frozen (held at zero), as
    /// `solve` with them frozen would give, without factoring again. Returns false (and
    /// leaves `v` as it is) when the update does not apply: more than one level, more than
    /// four coordinates, or a coordinate whose freezing changes the residual (then solve
    /// again with them frozen).
    ///
    /// Method: the solutions of the level are `v + N`, `N` the null space of `J` (the
    /// trailing columns of `Q` in `Jᵀ P = Q R`), `v` orthogonal to it. With `P` the
    /// orthogonal projector onto `N` and `E` the frozen unit vectors, the minimum-norm
    /// solution with `Eᵀ v' = 0` is `v' = v - P E (Eᵀ P E)⁻¹ Eᵀ v`, valid when `Eᵀ P E` is
    /// invertible (the frozen coordinates can be zeroed within `N`, at the same residual).
    pub fn freeze(&mut self, indices: &[usize], v: &mut [f64]) -> bool {
        let nv = self.nv;
        let k = indices.len();
        if self.levels() != 1 || k > MAX_FROZEN_UPDATE || v.len() != nv {
            return false;
        }
        if k == 0 {
            return true;
        }
        let rank = self.ranks[0];
        for (a, &i) in indices.iter().enumerate() {
            let w = &mut self.null_images.as_mut_slice()[a * nv..(a + 1) * nv];
            w.fill(0.0);
            w[i] = 1.0;
            // Qᵀ e_i, then keep its null-space part and map it back: P e_i = Q [0; y₂].
            for c in 0..rank {
                reflect(&self.bt, c, c, self.extent[c], self.tau[c], w);
            }
            w[..rank].fill(0.0);
            for c in (0..rank).rev() {
                reflect(&self.bt, c, c, self.extent[c], self.tau[c], w);
            }
        }
        // G = Eᵀ P E (symmetric positive semi-definite), by Cholesky.
        let mut g = [[0.0; MAX_FROZEN_UPDATE]; MAX_FROZEN_UPDATE];
        let images = self.null_images.as_slice();
        for a in 0..k {
            for b in 0..=a {
                g[a][b] = images[b * nv + indices[a]];
            }
        }
        for j in 0..k {
            let d = g[j][j] - g[j][..j].iter().map(|x| x * x).sum::<f64>();
            if d.is_nan() || d < FROZEN_UPDATE_PIVOT {
                return false;
            }
            let d = d.sqrt();
            g[j][j] = d;
            for i in j + 1..k {
                let x = g[i][j] - dot(&g[i][..j], &g[j][..j]);
                g[i][j] = x / d;
            }
        }
        let mut c = [0.0; MAX_FROZEN_UPDATE];
        for i in 0..k {
            let mut x = v[indices[i]];
            for l in 0..i {
                x -= g[i][l] * c[l];
            }
            c[i] = x / g[i][i];
        }
        for i in (0..k).rev() {
            let mut x = c[i];
            for l in i + 1..k {
                x -= g[l][i] * c[l];
            }
            c[i] = x / g[i][i];
        }
        for (b, &cb) in c.iter().enumerate().take(k) {
            axpy(-cb, &images[b * nv..(b + 1) * nv], v);
        }
        for &i in indices {
            v[i] = 0.0;
        }
        true
    }

    /// Householder QR with column pivoting of the level's block on rows `start..nv`; returns
    /// its numerical rank. Columns of the block (and their targets) are permuted in place.
    fn factor_level(&mut self, level: usize, start: usize, tolerance: f64) -> usize {
        let nv = self.nv;
        let (c0, c1) = (self.offsets[level], self.offsets[level + 1]);
        let width = c1 - c0;
        let height = nv - start;
        for j in 0..width {
            self.perm[c0 + j] = j;
            self.norms[c0 + j] = tail_norm2(&self.bt, c0 + j, start);
            self.norms_computed[c0 + j] = self.norms[c0 + j];
            let column = &self.bt.as_slice()[(c0 + j) * nv..(c0 + j + 1) * nv];
            self.extent[c0 + j] = column[start..]
                .iter()
                .rposition(|&x| x != 0.0)
                .map_or(start, |i| start + i + 1);
        }
        // Rows below `reach` may be nonzero in the Householder vectors so far and in the
        // columns they were applied to (sparse Jacobians: feet rows end at the leg
        // coordinates, so the first reflections of a balance level touch few rows).
        let mut reach = start;
        let steps = width.min(height);
        let mut first_pivot: f64 = 0.0;
        let mut rank = 0;
        for k in 0..steps {
            // The trailing column of largest norm decides the rank.
            let mut largest = k;
            for j in k + 1..width {
                if self.norms[c0 + j] > self.norms[c0 + largest] {
                    largest = j;
                }
            }
            let largest_norm2 = self.norms[c0 + largest];
            let threshold = if k == 0 {
                tolerance
            } else {
                tolerance * first_pivot.max(1.0)
            };
            if largest_norm2.sqrt() <= threshold {
                break;
            }
            if k == 0 {
                first_pivot = largest_norm2.sqrt();
            }
            // Pivot: among the columns within `SPARSE_PIVOT_RATIO` of the largest, the one
            // ending first (then the largest), so the reach grows as late as it can.
            let floor = largest_norm2 * SPARSE_PIVOT_RATIO * SPARSE_PIVOT_RATIO;
            let mut best = largest;
            for j in k..width {
                let (n2, e) = (self.norms[c0 + j], self.extent[c0 + j]);
                let (best_n2, best_e) = (self.norms[c0 + best], self.extent[c0 + best]);
                if n2 >= floor && (e < best_e || (e == best_e && n2 > best_n2)) {
                    best = j;
                }
            }
            if best != k {
                // Slice swaps (nalgebra's swap_columns goes entry by entry).
                let (left, right) = self.bt.as_mut_slice().split_at_mut((c0 + best) * nv);
                left[(c0 + k) * nv..(c0 + k + 1) * nv].swap_with_slice(&mut right[..nv]);
                self.b.as_mut_slice().swap(c0 + k, c0 + best);
                self.perm.swap(c0 + k, c0 + best);
                self.norms.swap(c0 + k, c0 + best);
                self.norms_computed.swap(c0 + k, c0 + best);
                self.extent.swap(c0 + k, c0 + best);
            }
            let col = c0 + k;
            let row0 = start + k;
            reach = reach.max(self.extent[col]).max(row0 + 1);
            self.extent[col] = reach;
            let alpha = self.bt[(row0, col)];
            let tail: f64 = {
                let x = &self.bt.as_slice()[col * nv + row0 + 1..col * nv + reach];
                dot(x, x)
            };
            let tau = if tail == 0.0 {
                0.0
            } else {
                let beta = -alpha.signum() * (alpha * alpha + tail).sqrt();
                let beta = if alpha == 0.0 { -beta.abs() } else { beta };
                let scale = 1.0 / (alpha - beta);
                for i in row0 + 1..reach {
                    self.bt[(i, col)] *= scale;
                }
                self.bt[(row0, col)] = beta;
                (beta - alpha) / beta
            };
            self.tau[col] = tau;
            // Apply to the remaining columns of the level and update their norms.
            if tau != 0.0 {
                apply_reflection(&mut self.bt, col, col + 1..c1, row0, reach, tau);
                for e in &mut self.extent[col + 1..c1] {
                    *e = (*e).max(reach);
                }
            }
            // The tail loses its first entry (now in R): downdate, recompute on cancellation.
            for j in col + 1..c1 {
                let r = self.bt[(row0, j)];
                let n2 = self.norms[j] - r * r;
                if n2 <= DOWNDATE_RECOMPUTE * self.norms_computed[j] {
                    self.norms[j] = tail_norm2(&self.bt, j, row0 + 1);
                    self.norms_computed[j] = self.norms[j];
                } else {
                    self.norms[j] = n2;
                }
            }
            rank = k + 1;
        }
        height.min(rank)
    }

    /// Solves for the level's `rank` coordinates `y = z[start..start+rank]`: with `R_r` the
    /// first `rank` rows of the level's triangular factor (`rank × m_l`, upper trapezoidal),
    /// `min |R_rᵀ y - c|² + λ |y|²`. Undamped: forward substitution when square, else
    /// [`Self::solve_level_overdetermined`]; damped: the normal equations
    /// `(R_r R_rᵀ + λ I) y = R_r c` by Cholesky.
    fn solve_level(&mut self, level: usize, start: usize, rank: usize, damping: f64) {
        let (c0, c1) = (self.offsets[level], self.offsets[level + 1]);
        let width = c1 - c0;
        if rank == 0 {
            return;
        }
        // R[i][j] = bt[(start + i, c0 + j)] for j ≥ i. Columns past the rank that are zero
        // on the rank rows (rows of the level that were zero, e.g. a contact offset inside
        // its polygon) add a constant to the residual: the square part decides.
        let nv = self.nv;
        let square = rank == width
            || (c0 + rank..c1).all(|j| {
                self.bt.as_slice()[j * nv + start..j * nv + start + rank]
                    .iter()
                    .all(|&x| x == 0.0)
            });
        if damping <= 0.0 {
            if square {
                // Forward substitution with the lower-triangular R_11ᵀ.
                self.b_to_z(c0, start, rank);
            } else {
                self.solve_level_overdetermined(c0, start, rank, width);
            }
            return;
        }
        for i in 0..rank {
            for j in 0..=i {
                let mut s = 0.0;
                for col in i..width {
                    s += self.bt[(start + i, c0 + col)] * self.bt[(start + j, c0 + col)];
                }
                if i == j {
                    s += damping;
                }
                self.gram[(i, j)] = s;
            }
            let mut r = 0.0;
            for col in i..width {
                r += self.bt[(start + i, c0 + col)] * self.b[c0 + col];
            }
            self.rhs[i] = r;
        }
        cholesky_solve(&mut self.gram, rank, self.rhs.as_mut_slice());
        for i in 0..rank {
            self.z[start + i] = self.rhs[i];
        }
    }

    /// `z[start..start + rank] = R_11⁻ᵀ w` by forward substitution, with `w` the level's
    /// first `rank` targets `b[c0..c0 + rank]` (`R_11ᵀ[i][l] = R_11[l][i]`, column `c0 + i`
    /// of `bt` on rows `start..`).
    fn b_to_z(&mut self, c0: usize, start: usize, rank: usize) {
        let nv = self.nv;
        for i in 0..rank {
            let column = &self.bt.as_slice()[(c0 + i) * nv + start..];
            let s = self.b[c0 + i] - dot(&column[..i], &self.z.as_slice()[start..start + i]);
            self.z[start + i] = s / column[i];
        }
    }

    /// The undamped least-squares solve of a level with more equations than its rank:
    /// `min |R_11ᵀ y − c_1|² + |R_12ᵀ y − c_2|²` with `R_11` (rank × rank) invertible and
    /// `R_12` the `k = width − rank` columns past the rank. With `w = R_11ᵀ y` and
    /// `B = R_12ᵀ R_11⁻ᵀ` (`k × rank`, its row j is `R_11⁻¹ r_j`): `w = g − Bᵀ (I + B Bᵀ)⁻¹ B g`,
    /// `g = c_1 + Bᵀ c_2` (Woodbury on the k extra equations), then `y = R_11⁻ᵀ w`. Costs
    /// `O(k · rank²)` instead of the normal equations' `O(width · rank²)`.
    fn solve_level_overdetermined(&mut self, c0: usize, start: usize, rank: usize, width: usize) {
        let nv = self.nv;
        let k = width - rank;
        let bt = self.bt.as_slice();
        let extra = &mut self.extra.as_mut_slice()[..rank * k];
        for (j, row) in extra.chunks_exact_mut(rank).enumerate() {
            // R_11 x = r_j by back substitution, column by column of R_11.
            let c = (c0 + rank + j) * nv + start;
            row.copy_from_slice(&bt[c..c + rank]);
            for l in (0..rank).rev() {
                let column = &bt[(c0 + l) * nv + start..(c0 + l) * nv + start + l + 1];
                row[l] /= column[l];
                let x = row[l];
                axpy(-x, &column[..l], &mut row[..l]);
            }
        }
        // g = c_1 + Bᵀ c_2, written over c_1 (the targets of the rank equations).
        for (j, row) in extra.chunks_exact(rank).enumerate() {
            let c2 = self.b[c0 + rank + j];
            axpy(c2, row, &mut self.b.as_mut_slice()[c0..c0 + rank]);
        }
        // s = (I + B Bᵀ)⁻¹ B g, then w = g − Bᵀ s.
        let g = &self.b.as_slice()[c0..c0 + rank];
        for (i, bi) in extra.chunks_exact(rank).enumerate() {
            for (j, bj) in extra.chunks_exact(rank).enumerate().take(i + 1) {
                self.gram[(i, j)] = dot(bi, bj) + if i == j { 1.0 } else { 0.0 };
            }
            self.rhs[i] = dot(bi, g);
        }
        cholesky_solve(&mut self.gram, k, self.rhs.as_mut_slice());
        for (j, row) in extra.chunks_exact(rank).enumerate() {
            let sj = self.rhs[j];
            axpy(-sj, row, &mut self.b.as_mut_slice()[c0..c0 + rank]);
        }
        self.b_to_z(c0, start, rank);
    }
}

/// Solves `G x = r` in place (`r` of length `n`) through the Cholesky factor of the
/// leading `n × n` block of `gram` (lower triangle read, replaced by the factor); a
/// non-positive pivot is floored ([`Definite::Floor`]).
fn cholesky_solve(gram: &mut DMatrix<f64>, n: usize, r: &mut [f64]) {
    let ld = gram.nrows();
    dense::cholesky(gram.as_mut_slice(), n, ld, Definite::Floor);
    dense::cholesky_solve(gram.as_slice(), n, ld, r);
}

/// Applies `I - τ u uᵀ` (u stored in column `col` on rows `row0 + 1..end`, `u[row0] = 1`,
/// zero below `end`) to the rows `row0..end` of the columns `columns` (all after `col`) of
/// `m`.
#[inline]
fn apply_reflection(
    m: &mut DMatrix<f64>,
    col: usize,
    columns: Range<usize>,
    row0: usize,
    end: usize,
    tau: f64,
) {
    let n = m.nrows();
    debug_assert!(columns.start > col && row0 < end && end <= n && columns.end <= m.ncols());
    let (left, right) = m.as_mut_slice().split_at_mut(columns.start * n);
    let u = &left[col * n + row0 + 1..col * n + end];
    for x in right[..columns.len() * n].chunks_exact_mut(n) {
        dense::reflect(u, tau, &mut x[row0..end]);
    }
}

/// Applies the reflector stored in column `col` of `m` (`u[row0] = 1`, `u` on rows
/// `row0 + 1..end`, zero below) to the vector `w` (length `m.nrows()`).
#[inline]
fn reflect(m: &DMatrix<f64>, col: usize, row0: usize, end: usize, tau: f64, w: &mut [f64]) {
    if tau == 0.0 {
        return;
    }
    let n = m.nrows();
    let u = &m.as_slice()[col * n + row0 + 1..col * n + end];
    dense::reflect(u, tau, &mut w[row0..end]);
}

/// Squared norm of rows `row0..` of column `j` of `m`.
#[inline]
fn tail_norm2(m: &DMatrix<f64>, j: usize, row0: usize) -> f64 {
    let n = m.nrows();
    let x = &m.as_slice()[j * n + row0..(j + 1) * n];
    dot(x, x)
}

#[cfg(test)]
mod tests;
