//! [`LevelDecomposition`]: the rank-revealing decomposition of one level's matrix
//! `M = J_i K_i` (`m × r`), computed on preallocated buffers, with its damped pseudo-inverse
//! and the orthonormal basis of its null space.
//!
//! Contract: every route ([`Route`]) gives the same result where it applies (tested: each
//! route against the pivoted one), as one form `M = Π C Q₁ᵀ` (wide) or `Π Q_b C Qᵀ` (tall)
//! with `W` the core's right rotations; nothing allocates after [`LevelDecomposition::new`].
//! The routes live one per file: `pivoted.rs` (steps 1–2, and the tall direct QR),
//! `profile.rs`, `jacobi.rs` (step 3), `clamped.rs` (step 4), `complement.rs` (step 5).
//!
//! # Method
//!
//! With `p = min(m, r)`:
//! 1. Householder QR with column pivoting of `A = Mᵀ` (`r × m`): `A Π = Q R`, so
//!    `M = Π Rᵀ Qᵀ`. When `M` is wide or square (`m ≤ r`), the core `C = Rᵀ` is `p × p` lower
//!    triangular and `M = Π C Q₁ᵀ` (`Q₁`: first `p` columns of `Q`). When it is tall
//!    (`m > r`), a second, plain Householder QR `Rᵀ = Q_b C` gives an upper-triangular core
//!    `C` (`p × p`) and `M = Π Q_b C Qᵀ`. A tall `M` first tries a single plain QR of `M`
//!    itself, `M = Q_b C` (the same form with `Π = I`, `Q = I`); it is kept only when the
//!    fast path of step 2 applies (then the rank is `r` and there is no null space), and the
//!    pivoted route above runs otherwise. Likewise a wide `M` whose rows end in zero columns
//!    (stacked foot Jacobians: free-flyer and one leg) first tries the profile route: rows
//!    ordered by where their nonzeros end (that order is `Π`) and a plain QR that works only
//!    down to each column's profile, so that every reflector is exactly zero below it and is
//!    applied on those rows only (`vend`); it too is kept only on the fast path.
//! 2. Fast path, exact when it applies: `σ_min(C) ≥ 1 / ‖C⁻¹‖_F` (a guaranteed lower bound,
//!    within a factor `√p` of the truth) and `σ_max(C) ≤ ‖C‖_F`. When the lower bound shows
//!    every singular value above the damping threshold and above the rank cut, the level has
//!    full rank `p`, no damping applies, and `M⁺ = Q₁ C⁻¹ Πᵀ` (wide) or `Q C⁻¹ Q_bᵀ Πᵀ` (tall)
//!    is the exact pseudo-inverse, with null space spanned by the columns `p..r` of `Q`.
//! 3. Otherwise (near a singularity), a one-sided (Hestenes) Jacobi SVD of `C`: plane
//!    rotations accumulated in `W` (`p × p`) until the columns of `X = C W` are orthogonal;
//!    `σ_k = ‖x_k‖`. The pivoted QR is the preconditioner of Drmač and Veselić, and Jacobi has
//!    high relative accuracy. Then `M = Σ_k (Π x_k)(Q₁ w_k)ᵀ` (tall: `(Π Q_b x_k)(Q w_k)ᵀ`):
//!    the right singular vectors `Q₁ w_k` are exactly orthonormal (products of orthogonal
//!    factors). The damped pseudo-inverse is `M⁺ y = Σ_{k<rank} Q₁ w_k g(σ_k) (x_kᵀ Πᵀ y)`
//!    with `g(σ) = 1/(σ² + μ(σ)²)` ([`super::StackSolverSettings`]): it never divides by a small
//!    `σ_k`, as `x_k` carries the factor `σ_k`. The null space is spanned by `Q₁ w_k` for
//!    `k ≥ rank` and the columns `p..r` of `Q`.
//!
//! Both paths give the same result where both apply (tested); the fast path only skips work.
//!
//! 4. Update for clamped coordinates (`constrained_solve`): the same level restricted to
//!    `{u : Yᵀ u = 0}` (`Y` orthonormal, the directions the clamped coordinates remove) is
//!    solved from the factorisation above, by a small Woodbury / constrained least-squares
//!    correction of size `c = cols(Y)`, when guaranteed singular-value bounds show that a
//!    refactorisation would find the same rank and no damping; otherwise it declines and the
//!    caller refactorises.
//!
//! 5. Complement route (`factor_complement`, tried by the caller instead of step 1), for a
//!    level whose matrix is a selection of rows of an orthonormal basis, `M = K[S, :]` (a
//!    posture level: `J` selects coordinates, `K` the basis of the levels above), tall or
//!    square: with `F = K[S̄, :]` the other rows, `MᵀM = I − FᵀF` and, by Woodbury,
//!    `(MᵀM)⁻¹ = I + Fᵀ (I − F Fᵀ)⁻¹ F`, a system of the size of `S̄` (6 for a floating base)
//!    instead of a QR of `M`. The Cholesky factor of `I − F Fᵀ` bounds `σ_min(M)` from below
//!    as the fast path's bound does; the route is kept only when that bound shows full column
//!    rank, no damping and `σ_min(M)² ≥ COMPLEMENT_FLOOR`, and then `M⁺ = (MᵀM)⁻¹ Mᵀ` is the
//!    same pseudo-inverse (to rounding); the clamped-coordinate update is the same
//!    constrained least squares through `(MᵀM)⁻¹`. The right factor is `Q = I`, `W = I`,
//!    there is no null space.
//!
//! Conventions: all buffers are column-major with leading dimension equal to the current
//! number of rows.

use super::StackSolverSettings;
use crate::math::dense::{self, axpy, dot, gemm_nn, gemv_n};

mod clamped;
mod complement;
mod jacobi;
mod pivoted;
mod profile;
#[cfg(test)]
mod tests;

pub(crate) use clamped::{orthonormal_columns, ConstraintScratch};
use complement::complement_inverse;

/// The route the last factorisation took (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Route {
    /// Pivoted QR (step 1), full rank and undamped (step 2): `W = I`.
    PivotedFast,
    /// Pivoted QR (step 1), then the Jacobi SVD of its core (step 3).
    PivotedJacobi,
    /// Tall `M`: one plain QR of `M` itself (`Π = I`, `Q = I`), full rank and undamped.
    TallDirect,
    /// Wide `M` whose rows end in zero columns: a plain QR on the row profile, full rank and
    /// undamped.
    Profile,
    /// A selection of rows of an orthonormal basis (step 5): `a` keeps `Mᵀ`, `ft` holds `Fᵀ`
    /// (`r × nf`) and `g` the Cholesky factor of `I − F Fᵀ` (`nf × nf`).
    Complement,
}

/// Which routes a factorisation may take: the product lets it choose; tests pin one to
/// compare it with another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Routes {
    /// Every route of [`LevelDecomposition::factor`].
    All,
    /// The pivoted QR, with or without the fast path (no direct or profile QR).
    #[cfg(test)]
    Pivoted,
    /// The pivoted QR and the Jacobi SVD, always.
    #[cfg(test)]
    Jacobi,
}

impl Routes {
    /// Whether the tall direct and the profile routes may be tried.
    fn allow_direct(self) -> bool {
        match self {
            Routes::All => true,
            #[cfg(test)]
            Routes::Pivoted | Routes::Jacobi => false,
        }
    }

    /// Whether the pivoted route may take the fast path.
    fn allow_fast(self) -> bool {
        match self {
            Routes::All => true,
            #[cfg(test)]
            Routes::Pivoted => true,
            #[cfg(test)]
            Routes::Jacobi => false,
        }
    }
}

/// Workspace and result of the decomposition of one level (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct LevelDecomposition {
    max_m: usize,
    max_r: usize,
    m: usize,
    r: usize,
    p: usize,
    rank: usize,
    route: Route,
    /// `r × m`: `Mᵀ` on input; after the QR, `R` on and above the diagonal and the Householder
    /// vectors (with an implicit leading 1) below it.
    a: Vec<f64>,
    tau: Vec<f64>,
    /// Per reflector `j`: the end (exclusive) of its rows in `a`; its vector is exactly zero
    /// below (`r` on the pivoted route, the column profile on the profile route).
    vend: Vec<usize>,
    /// `r × m`: a copy of the input `Mᵀ` while the profile route is tried.
    a_copy: Vec<f64>,
    perm: Vec<usize>,
    norms: Vec<f64>,
    /// `m × p`, tall case only: `Rᵀ`, then its Householder QR.
    bq: Vec<f64>,
    tau_b: Vec<f64>,
    /// `p × p`: the triangular core `C`, then `X = C W` on the Jacobi path.
    c: Vec<f64>,
    /// `p × p`: `C⁻¹` on the fast path.
    c_inv: Vec<f64>,
    /// `p × p`: accumulated rotations (identity on the fast path).
    w: Vec<f64>,
    sigma: Vec<f64>,
    gain: Vec<f64>,
    tmp_m: Vec<f64>,
    tmp_p: Vec<f64>,
    sweeps: usize,
    /// Fast path: the guaranteed lower bound `1 / ‖C⁻¹‖_F` on `σ_min(M)` and `‖C‖_F ≥ σ_max(M)`.
    sigma_lower: f64,
    frob: f64,
    nf: usize,
    ft: Vec<f64>,
    g: Vec<f64>,
    tmp_f: Vec<f64>,
}

impl LevelDecomposition {
    /// A workspace for matrices of at most `max_m` rows and `max_r` columns.
    pub(crate) fn new(max_m: usize, max_r: usize) -> Self {
        let max_p = max_m.min(max_r);
        LevelDecomposition {
            max_m,
            max_r,
            m: 0,
            r: 0,
            p: 0,
            rank: 0,
            route: Route::PivotedJacobi,
            a: vec![0.0; max_r * max_m],
            tau: vec![0.0; max_p],
            vend: vec![0; max_p],
            a_copy: vec![0.0; max_r * max_m],
            perm: vec![0; max_m],
            norms: vec![0.0; 2 * max_m.max(max_p)],
            bq: vec![0.0; max_m * max_p],
            tau_b: vec![0.0; max_p],
            c: vec![0.0; max_p * max_p],
            c_inv: vec![0.0; max_p * max_p],
            w: vec![0.0; max_p * max_p],
            sigma: vec![0.0; max_p],
            gain: vec![0.0; max_p],
            tmp_m: vec![0.0; max_m],
            tmp_p: vec![0.0; max_p],
            sweeps: 0,
            sigma_lower: 0.0,
            frob: 0.0,
            nf: 0,
            ft: vec![0.0; max_r * max_r],
            g: vec![0.0; max_r * max_r],
            tmp_f: vec![0.0; max_r],
        }
    }

    /// Sets the shape to `m × r` and returns the `r × m` buffer where the caller writes `Mᵀ`.
    pub(crate) fn transposed_input(&mut self, m: usize, r: usize) -> &mut [f64] {
        assert!(
            m <= self.max_m && r <= self.max_r,
            "decomposition workspace too small"
        );
        self.m = m;
        self.r = r;
        self.p = m.min(r);
        &mut self.a[..r * m]
    }

    /// Whether `M` is tall (`m > r`): its core is upper triangular.
    fn is_tall(&self) -> bool {
        self.m > self.r
    }

    /// `W ← I` (`p × p`): the core needs no rotation.
    fn identity_w(&mut self) {
        let p = self.p;
        let w = &mut self.w[..p * p];
        w.fill(0.0);
        for k in 0..p {
            w[k + k * p] = 1.0;
        }
    }

    /// Rank found by the last [`Self::factor`].
    pub(crate) fn rank(&self) -> usize {
        self.rank
    }

    /// Whether the last factorisation took the fast (full-rank, undamped) path; then the rank
    /// is `min(m, r)` and `W = I`.
    pub(crate) fn is_fast(&self) -> bool {
        self.route != Route::PivotedJacobi
    }

    /// Whether the last factorisation took the complement route.
    #[cfg(test)]
    pub(crate) fn is_complement(&self) -> bool {
        self.route == Route::Complement
    }

    /// Singular values of the last Jacobi-path factorisation, decreasing.
    #[cfg(test)]
    pub(crate) fn singular_values(&self) -> &[f64] {
        &self.sigma[..self.p]
    }

    /// Jacobi sweeps used by the last factorisation (0 on the fast path).
    #[cfg(test)]
    pub(crate) fn sweeps(&self) -> usize {
        self.sweeps
    }

    /// Factorises the matrix written through [`Self::transposed_input`].
    /// Factorises the matrix written through [`Self::transposed_input`].
    pub(crate) fn factor(&mut self, settings: &StackSolverSettings) {
        self.factor_by(settings, Routes::All);
    }

    /// As [`Self::factor`], on the routes `routes` allows.
    pub(crate) fn factor_by(&mut self, settings: &StackSolverSettings, routes: Routes) {
        let (m, r) = (self.m, self.r);
        if routes.allow_direct() && m > r && self.try_tall_direct(settings) {
            return;
        }
        if routes.allow_direct() && m <= r && self.try_profile(settings) {
            return;
        }
        self.factor_pivoted(settings, routes);
    }

    /// Applies reflector `j` of the QR in `a` to `x` (`r`), on its rows `j..vend[j]`.
    #[inline]
    fn reflect(&self, j: usize, x: &mut [f64]) {
        let tau = self.tau[j];
        if tau == 0.0 {
            return;
        }
        let r = self.r;
        let end = self.vend[j];
        dense::reflect(&self.a[j * r + j + 1..j * r + end], tau, &mut x[j..end]);
    }

    /// `u (r) = M⁺ y` (damped pseudo-inverse) for `y` of length `m`.
    pub(crate) fn solve(&mut self, y: &[f64], u: &mut [f64]) {
        let (m, r, p, rank) = (self.m, self.r, self.p, self.rank);
        if self.route == Route::Complement {
            // u = (MᵀM)⁻¹ Mᵀ y.
            let u = &mut u[..r];
            gemv_n(u, &self.a[..r * m], &y[..m], r, m);
            complement_inverse(&self.ft, &self.g, r, self.nf, u, &mut self.tmp_f);
            return;
        }
        for j in 0..m {
            self.tmp_m[j] = y[self.perm[j]];
        }
        if self.is_tall() {
            // Q_bᵀ = H_{p−1} … H_0: apply H_0 first.
            for j in 0..p {
                apply_reflector(&self.bq[..m * p], m, j, self.tau_b[j], &mut self.tmp_m[..m]);
            }
        }
        let t = &self.tmp_m[..p];
        let u = &mut u[..r];
        u.fill(0.0);
        if self.is_fast() {
            gemv_n(&mut u[..p], &self.c_inv[..p * p], t, p, p);
        } else {
            for k in 0..rank {
                self.tmp_p[k] = self.gain[k] * dot(&self.c[k * p..(k + 1) * p], t);
            }
            gemm_nn(
                &mut u[..p],
                &self.w[..p * p],
                &self.tmp_p[..rank],
                p,
                rank,
                1,
            );
        }
        // u = Q [z; 0] = H_0 (H_1 (… H_{p−1} [z; 0])).
        for j in (0..p).rev() {
            self.reflect(j, u);
        }
    }

    /// `t (n × r) ← t Q`, using `scratch` (length ≥ n).
    pub(crate) fn apply_q_right(&self, t: &mut [f64], n: usize, scratch: &mut [f64]) {
        let r = self.r;
        let tv = &mut scratch[..n];
        for j in 0..self.p {
            let tau = self.tau[j];
            if tau == 0.0 {
                continue;
            }
            let v = &self.a[j * r + j + 1..j * r + self.vend[j]];
            // tv = T v with v = [0…0, 1, v_tail] (zero below `vend[j]`).
            tv.copy_from_slice(&t[j * n..(j + 1) * n]);
            for (a, &va) in v.iter().enumerate() {
                axpy(va, &t[(j + 1 + a) * n..(j + 2 + a) * n], tv);
            }
            axpy(-tau, tv, &mut t[j * n..(j + 1) * n]);
            for (a, &va) in v.iter().enumerate() {
                axpy(-tau * va, tv, &mut t[(j + 1 + a) * n..(j + 2 + a) * n]);
            }
        }
    }

    /// Writes the columns `p..r` of `Q` (`r × (r − p)`) into `out`: each column `e_{p+c}` with
    /// the reflectors applied, `H_0 (… H_{p−1} e_{p+c})`; four columns at a time share each
    /// reflector (their reductions interleaved by [`dense::reflect4`]), with the same operations per
    /// column as [`apply_reflector`].
    pub(crate) fn q_tail(&self, out: &mut [f64]) {
        let (r, p) = (self.r, self.p);
        let out = &mut out[..r * (r - p)];
        for (c, col) in out.chunks_exact_mut(r).enumerate() {
            col.fill(0.0);
            col[p + c] = 1.0;
        }
        self.apply_q_columns(out);
    }

    /// `x ← Qᵀ x` (`r`): the reflectors `H_0` first.
    pub(crate) fn apply_qt(&self, x: &mut [f64]) {
        for j in 0..self.p {
            self.reflect(j, x);
        }
    }

    /// `x ← Q x` (`r`): `H_0 (… H_{p−1} x)`.
    pub(crate) fn apply_q(&self, x: &mut [f64]) {
        for j in (0..self.p).rev() {
            self.reflect(j, x);
        }
    }

    /// Each column of `out` (`r × k`, `k = out.len() / r`) ← `Q` times it, as [`Self::apply_q`]
    /// per column; four columns at a time share each reflector (their reductions interleaved
    /// by [`dense::reflect4`]), with the same operations per column.
    pub(crate) fn apply_q_columns(&self, out: &mut [f64]) {
        let (r, m, p) = (self.r, self.m, self.p);
        let a = &self.a[..r * m];
        if r == 0 {
            return;
        }
        let n = out.len() / r * r;
        let out = &mut out[..n];
        for group in out.chunks_mut(4 * r) {
            if group.len() < 4 * r {
                for col in group.chunks_exact_mut(r) {
                    for j in (0..p).rev() {
                        self.reflect(j, col);
                    }
                }
                continue;
            }
            let (c0, rest) = group.split_at_mut(r);
            let (c1, rest) = rest.split_at_mut(r);
            let (c2, c3) = rest.split_at_mut(r);
            for j in (0..p).rev() {
                let tau = self.tau[j];
                if tau == 0.0 {
                    continue;
                }
                let end = self.vend[j];
                dense::reflect4(
                    &a[j * r + j + 1..j * r + end],
                    tau,
                    [
                        &mut c0[j..end],
                        &mut c1[j..end],
                        &mut c2[j..end],
                        &mut c3[j..end],
                    ],
                );
            }
        }
    }

    /// Given `tq = K Q` (`n × r`), writes the next basis `K Q diag(W, I)[:, rank..]`
    /// (`n × (r − rank)`) into `out`.
    pub(crate) fn null_basis(&self, tq: &[f64], n: usize, out: &mut [f64]) {
        let (r, p, rank) = (self.r, self.p, self.rank);
        let nnull_w = p - rank;
        gemm_nn(
            &mut out[..n * nnull_w],
            &tq[..n * p],
            &self.w[rank * p..p * p],
            n,
            p,
            nnull_w,
        );
        out[n * nnull_w..n * (r - rank)].copy_from_slice(&tq[n * p..n * r]);
    }

    /// Writes the range basis `V_range = Q [W[:, ..rank]; 0]` (`r × rank`), so that the
    /// undamped `M⁺ M = V_range V_rangeᵀ`.
    pub(crate) fn range_basis(&self, out: &mut [f64]) {
        let (r, p, rank) = (self.r, self.p, self.rank);
        for k in 0..rank {
            let col = &mut out[k * r..(k + 1) * r];
            col.fill(0.0);
            col[..p].copy_from_slice(&self.w[k * p..(k + 1) * p]);
            for j in (0..p).rev() {
                self.reflect(j, col);
            }
        }
    }
}

/// Whether a guaranteed lower bound `sigma_lower` on the smallest singular value of a matrix
/// whose largest one is at most `frob` shows it undamped and of full rank: every singular
/// value is above the damping threshold, the relative rank cut and the absolute floor.
fn undamped_full_rank(sigma_lower: f64, frob: f64, settings: &StackSolverSettings) -> bool {
    sigma_lower >= settings.damping_threshold
        && sigma_lower > settings.rank_tolerance * frob
        && sigma_lower > settings.singular_value_floor
}

/// How well separated the clamped directions must be for an update (dimensionless, on
/// vectors of norm at most 1): [`orthonormal_columns`] wants `σ_min(G)` at least this, and
/// [`LevelDecomposition::constrained_solve`] the part of `Y` outside the level's range. Below,
/// the update would lose accuracy and the caller refactorises instead.
pub(crate) const CONSTRAINT_CONDITION_FLOOR: f64 = 1e-3;

/// The least guaranteed `σ_min(M)²` the complement route ([`LevelDecomposition::factor_complement`])
/// accepts: forming `MᵀM = I − FᵀF` costs a relative accuracy of about `ε / σ_min²`, so the
/// route keeps to well-conditioned levels (a posture level under balance and grasps has
/// `σ_min² ≈ 0.67`) and the QR route takes the others.
pub(crate) const COMPLEMENT_FLOOR: f64 = 0.05;

/// Size (same scale) under which a clamped direction is a structural zero: a coordinate the
/// levels above already fix, or a level whose every direction was clamped. Such sizes are
/// rounding errors of the orthogonal factors (`~1e-15`).
pub(crate) const CONSTRAINT_ZERO: f64 = 1e-12;

/// Applies reflector `j` of a QR stored in `a` (`rows` rows) to the vector `x` (`rows`).
#[inline]
fn apply_reflector(a: &[f64], rows: usize, j: usize, tau: f64, x: &mut [f64]) {
    if tau == 0.0 {
        return;
    }
    dense::reflect(&a[j * rows + j + 1..(j + 1) * rows], tau, &mut x[j..rows]);
}
