//! The clamped-coordinate update (step 4 of the module documentation): the level restricted
//! to `{u : Yᵀ u = 0}` solved from the existing factorisation by a small Woodbury /
//! constrained least-squares correction, when guaranteed singular-value bounds show that a
//! refactorisation would find the same rank and no damping; otherwise it declines (`None`)
//! and the caller refactorises.

use super::{
    apply_reflector, undamped_full_rank, LevelDecomposition, Route, CONSTRAINT_CONDITION_FLOOR,
    CONSTRAINT_ZERO,
};
use crate::control::StackSolverSettings;
use crate::math::dense::{
    axpy, cholesky, cholesky_solve, dot, gemv_n, householder_qr, lower_inverse_frobenius2,
    upper_inverse_frobenius2, Definite,
};

/// Scratch of [`LevelDecomposition::constrained_solve`] and [`orthonormal_columns`] for
/// levels of at most `max_m` rows and `max_r` columns (and at most `max_r` constraints);
/// allocated once.
#[derive(Clone, Debug)]
pub(crate) struct ConstraintScratch {
    /// `r × c`: `W = Qᵀ Y`.
    pub(super) w: Vec<f64>,
    /// `r × c`: `W'` (range case) or `B = C⁻ᵀ W` (column case).
    pub(super) b: Vec<f64>,
    /// `r × c`: the components of `Qᵀ Y` on the dropped singular directions.
    pub(super) nw: Vec<f64>,
    /// `c × c`: a Gram matrix, then its Cholesky factor.
    pub(super) gram: Vec<f64>,
    /// `m`: the permuted (and, tall, rotated) right-hand side.
    pub(super) rhs: Vec<f64>,
    /// `r`: `x = C⁻¹ t`.
    pub(super) x: Vec<f64>,
    /// `c`: multipliers.
    pub(super) z: Vec<f64>,
    /// `max(r, c)`: one column of a triangular inverse, or `B z`.
    pub(super) col: Vec<f64>,
    /// `c`: Householder coefficients, permutation and column norms of
    /// [`orthonormal_columns`].
    pub(super) tau: Vec<f64>,
    pub(super) perm: Vec<usize>,
    pub(super) norms: Vec<f64>,
}

impl ConstraintScratch {
    /// Scratch for levels of at most `max_m` rows and `max_r` columns.
    pub(crate) fn new(max_m: usize, max_r: usize) -> Self {
        ConstraintScratch {
            rhs: vec![0.0; max_m],
            w: vec![0.0; max_r * max_r],
            b: vec![0.0; max_r * max_r],
            nw: vec![0.0; max_r * max_r],
            gram: vec![0.0; max_r * max_r],
            x: vec![0.0; max_r],
            z: vec![0.0; max_r],
            col: vec![0.0; max_r],
            tau: vec![0.0; max_r],
            perm: vec![0; max_r],
            norms: vec![0.0; 2 * max_r],
        }
    }
}

impl LevelDecomposition {
    /// Solves the level restricted to the subspace `{u : Yᵀ u = 0}` of its `r` columns, where
    /// `Y` (`r × c`, orthonormal columns) spans the removed directions, by updating the last
    /// factorisation instead of refactorising `M Z` (`Z`: an orthonormal basis of that
    /// subspace). Writes `u = Z (M Z)⁺ rhs` (length `r`) and returns the rank of `M Z`, or
    /// `None` (and leaves `u` unspecified) when the update would not be exact.
    ///
    /// `M` is taken as the factorisation decided it: `M = U Σ Vᵀ` over its `rank` counted
    /// singular values (`V = Q [W_k; 0]`, `W_k` the first `rank` columns of `W`; on the fast
    /// path `U Σ = Π C`, or `Π Q_b C`, and `V = Q₁`), the others being exact zeros. The update
    /// applies only when `(M Z)⁺` is then the undamped pseudo-inverse of a matrix of the same
    /// rank, with every singular value passing the tests a refactorisation would make:
    /// - range case (`rank + c ≤ r`; `M Z` must keep rank `rank`): with `W' = Vᵀ Y` and
    ///   `T = I − W'ᵀW'` (computed as the Gram of the components of `Qᵀ Y` outside the range,
    ///   no cancellation), `M Z Zᵀ Mᵀ = U Σ (I − W' W'ᵀ) Σ Uᵀ`, so the counted singular values
    ///   of `M Z` are at least `σ_min · √λ_min(T)` and at most `σ_max`; `λ_min(T)` is bounded
    ///   below by `1/‖L⁻¹‖_F²` (`T = L Lᵀ`), and must be at least
    ///   [`CONSTRAINT_CONDITION_FLOOR`]². Then with `x = Σ⁻¹ Uᵀ rhs` (what [`Self::solve`]
    ///   computes undamped) and `T z = W'ᵀ x`: `u = V (x + W' z) − Y z` (Woodbury on
    ///   `(I − W' W'ᵀ)⁻¹`).
    /// - column case (fast path, `M` tall or square of full column rank `r`): `M Z` keeps full
    ///   column rank and `σ_min(M Z) ≥ σ_min(M)`, so the fast-path test of `M` still holds. It
    ///   is `min ‖C v − t‖` under `Wᵀ v = 0` (`v = Qᵀ u`, `W = Qᵀ Y`, `t` the rotated `rhs`):
    ///   with `x = C⁻¹ t`, `B = C⁻ᵀ W` and `(BᵀB) z = Wᵀ x`, `u = Q (x − C⁻¹ B z)`.
    pub(crate) fn constrained_solve(
        &self,
        rhs: &[f64],
        y: &[f64],
        c: usize,
        settings: &StackSolverSettings,
        s: &mut ConstraintScratch,
        u: &mut [f64],
    ) -> Option<usize> {
        let (m, r, p, rank) = (self.m, self.r, self.p, self.rank);
        if c > r {
            return None;
        }
        let u = &mut u[..r];
        if self.route == Route::Complement {
            return self.complement_constrained_solve(rhs, y, c, s, u);
        }
        let range_case = rank + c <= r;
        let column_case = self.is_fast() && p == r;
        if !range_case && !column_case {
            return None;
        }
        if rank == 0 {
            // Every singular value is under the floor, hence those of M Z too.
            u.fill(0.0);
            return Some(0);
        }
        // On the Jacobi path: the counted singular values must be undamped, and the largest
        // dropped one must stay a zero for M Z (checked with its cut below).
        let (sigma_low, sigma_high, dropped) = if self.is_fast() {
            (self.sigma_lower, self.frob, 0.0)
        } else {
            let dropped = if rank < p { self.sigma[rank] } else { 0.0 };
            (self.sigma[rank - 1], self.sigma[0], dropped)
        };
        let undamped = undamped_full_rank(sigma_low, sigma_high, settings);
        if column_case && !range_case && !undamped {
            return None;
        }
        // Wq = Qᵀ Y (r × c): Qᵀ = H_{p−1} … H_0, H_0 applied first.
        let wq = &mut s.w[..r * c];
        wq.copy_from_slice(&y[..r * c]);
        for d in 0..c {
            let col = &mut wq[d * r..(d + 1) * r];
            for j in 0..p {
                self.reflect(j, col);
            }
        }
        // t = Q_bᵀ Πᵀ rhs (tall) or Πᵀ rhs.
        let tm = &mut s.rhs[..m];
        for j in 0..m {
            tm[j] = rhs[self.perm[j]];
        }
        if self.is_tall() {
            for j in 0..p {
                apply_reflector(&self.bq[..m * p], m, j, self.tau_b[j], tm);
            }
        }
        let t = &tm[..p];
        let z = &mut s.z[..c];
        let gram = &mut s.gram[..c * c];
        if range_case {
            // x = Σ⁻¹ Uᵀ rhs, W' = W_kᵀ Wq[..p] (rank × c, in `b`), and the components
            // outside the range: W_nᵀ Wq[..p] ((p − rank) × c, in `nw`) and Wq[p..].
            let x = &mut s.x[..rank];
            let wp = &mut s.b[..rank * c];
            let nr = p - rank;
            let nw = &mut s.nw[..nr * c];
            if self.is_fast() {
                gemv_n(x, &self.c_inv[..p * p], t, p, p);
                for d in 0..c {
                    wp[d * p..(d + 1) * p].copy_from_slice(&wq[d * r..d * r + p]);
                }
            } else {
                for (k, xk) in x.iter_mut().enumerate() {
                    *xk = self.gain[k] * dot(&self.c[k * p..(k + 1) * p], t);
                }
                for d in 0..c {
                    let wd = &wq[d * r..d * r + p];
                    for k in 0..rank {
                        wp[k + d * rank] = dot(&self.w[k * p..(k + 1) * p], wd);
                    }
                    for k in rank..p {
                        nw[k - rank + d * nr] = dot(&self.w[k * p..(k + 1) * p], wd);
                    }
                }
            }
            for a in 0..c {
                for e in 0..=a {
                    let g = dot(&wq[a * r + p..(a + 1) * r], &wq[e * r + p..(e + 1) * r])
                        + dot(&nw[a * nr..(a + 1) * nr], &nw[e * nr..(e + 1) * nr]);
                    gram[a + e * c] = g;
                    gram[e + a * c] = g;
                }
            }
            let lambda_lower = if cholesky(gram, c, c, Definite::Fail) {
                let inv2 = lower_inverse_frobenius2(gram, c, &mut s.col[..c]);
                if c == 0 {
                    1.0
                } else if inv2.is_finite() && inv2 > 0.0 {
                    (1.0 / inv2).min(1.0)
                } else {
                    0.0
                }
            } else {
                0.0
            };
            // (`lambda_lower` is never NaN: 0 when the Cholesky factorisation fails.)
            if lambda_lower < CONSTRAINT_CONDITION_FLOOR * CONSTRAINT_CONDITION_FLOOR {
                // Some of the range lies in span(Y). Only the whole of it is handled: then
                // M Z = (M − M_eff) Z, whose norm is at most ‖Zᵀ V‖ σ_max + dropped, and
                // Zᵀ V = 0 ⟺ E = Qᵀ (V − Y W'ᵀ) = [W_k; 0] − Wq W'ᵀ = 0 (no cancellation in
                // ‖E‖_F). Under the floor, M Z has rank 0, as a refactorisation would find.
                if rank > c {
                    return None;
                }
                let mut e2 = 0.0;
                for k in 0..rank {
                    for a in 0..r {
                        let mut v = if a >= p {
                            0.0
                        } else if self.is_fast() {
                            if a == k {
                                1.0
                            } else {
                                0.0
                            }
                        } else {
                            self.w[a + k * p]
                        };
                        for d in 0..c {
                            v -= wq[a + d * r] * wp[k + d * rank];
                        }
                        e2 += v * v;
                    }
                }
                if e2.sqrt() * sigma_high + dropped <= settings.singular_value_floor {
                    u.fill(0.0);
                    return Some(0);
                }
                return None;
            }
            let low = sigma_low * lambda_lower.sqrt();
            if !undamped
                || !undamped_full_rank(low, sigma_high, settings)
                || dropped > (settings.rank_tolerance * low).max(settings.singular_value_floor)
            {
                return None;
            }
            for d in 0..c {
                z[d] = dot(&wp[d * rank..(d + 1) * rank], x);
            }
            cholesky_solve(gram, c, c, z);
            for d in 0..c {
                axpy(z[d], &wp[d * rank..(d + 1) * rank], x);
            }
            u.fill(0.0);
            if self.is_fast() {
                u[..p].copy_from_slice(x);
            } else {
                gemv_n(&mut u[..p], &self.w[..p * rank], x, p, rank);
            }
            for j in (0..p).rev() {
                self.reflect(j, u);
            }
            for d in 0..c {
                axpy(-z[d], &y[d * r..(d + 1) * r], u);
            }
            Some(rank)
        } else {
            // p = r = rank: x = C⁻¹ t, B = C⁻ᵀ Wq, B[k, d] = (column k of C⁻¹) · Wq[:, d].
            let x = &mut s.x[..r];
            gemv_n(x, &self.c_inv[..r * r], t, r, r);
            let b = &mut s.b[..r * c];
            for d in 0..c {
                for k in 0..r {
                    b[k + d * r] = dot(&self.c_inv[k * r..(k + 1) * r], &wq[d * r..(d + 1) * r]);
                }
            }
            for a in 0..c {
                for e in 0..=a {
                    let g = dot(&b[a * r..(a + 1) * r], &b[e * r..(e + 1) * r]);
                    gram[a + e * c] = g;
                    gram[e + a * c] = g;
                }
            }
            if !cholesky(gram, c, c, Definite::Fail) {
                return None;
            }
            for d in 0..c {
                z[d] = dot(&wq[d * r..(d + 1) * r], x);
            }
            cholesky_solve(gram, c, c, z);
            let bz = &mut s.col[..r];
            bz.fill(0.0);
            for d in 0..c {
                axpy(z[d], &b[d * r..(d + 1) * r], bz);
            }
            gemv_n(u, &self.c_inv[..r * r], bz, r, r);
            for (ui, xi) in u.iter_mut().zip(x.iter()) {
                *ui = xi - *ui;
            }
            for j in (0..p).rev() {
                self.reflect(j, u);
            }
            Some(r - c)
        }
    }
}

/// Orthonormal basis `y` (`rows × k`) of the column space of `g` (`rows × cols`, overwritten
/// by its pivoted Householder QR), and its dimension `k`. A direction counts when the pivot
/// (the largest remaining column norm) is at least [`CONSTRAINT_CONDITION_FLOOR`] and is a
/// structural zero when it is at most [`CONSTRAINT_ZERO`]; the kept block must have
/// `1 / ‖R₁₁⁻¹‖_F ≥ CONSTRAINT_CONDITION_FLOOR`. Anything in between returns `None`: the
/// column space is too ill-determined for an update.
pub(crate) fn orthonormal_columns(
    g: &mut [f64],
    rows: usize,
    cols: usize,
    s: &mut ConstraintScratch,
    y: &mut [f64],
) -> Option<usize> {
    let g = &mut g[..rows * cols];
    let kmax = rows.min(cols);
    let tau = &mut s.tau[..kmax];
    for (j, pj) in s.perm[..cols].iter_mut().enumerate() {
        *pj = j;
    }
    householder_qr(
        g,
        rows,
        cols,
        tau,
        Some((&mut s.perm[..cols], &mut s.norms[..2 * cols])),
    );
    let mut k = 0;
    while k < kmax {
        let pivot = g[k + k * rows].abs();
        if pivot <= CONSTRAINT_ZERO {
            break;
        }
        if pivot < CONSTRAINT_CONDITION_FLOOR {
            return None;
        }
        k += 1;
    }
    let inv2 = upper_inverse_frobenius2(g, k, rows, &mut s.col[..k]);
    if !inv2.is_finite() || inv2 * CONSTRAINT_CONDITION_FLOOR * CONSTRAINT_CONDITION_FLOOR > 1.0 {
        return None;
    }
    for d in 0..k {
        let col = &mut y[d * rows..(d + 1) * rows];
        col.fill(0.0);
        col[d] = 1.0;
        for j in (0..k).rev() {
            apply_reflector(g, rows, j, tau[j], col);
        }
    }
    Some(k)
}
