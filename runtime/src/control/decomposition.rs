//! [`LevelDecomposition`]: the rank-revealing decomposition of one level's matrix
//! `M = J_i K_i` (`m × r`), computed on preallocated buffers, with its damped pseudo-inverse
//! and the orthonormal basis of its null space. (Longer than most files: its routes — the
//! fast paths, the pivoted factorisation, the complement route — share one workspace and
//! one form of the result, and their tests compare them with each other.)
//!
//! Method (no allocation after construction), with `p = min(m, r)`:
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
//!    with `g(σ) = 1/(σ² + μ(σ)²)` ([`super::SolverSettings`]): it never divides by a small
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

use super::SolverSettings;
use crate::math::dense::{self, axpy, dot, gemm_nn, gemv_n, transpose};

/// Workspace and result of the decomposition of one level (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct LevelDecomposition {
    max_m: usize,
    max_r: usize,
    m: usize,
    r: usize,
    p: usize,
    rank: usize,
    tall: bool,
    fast: bool,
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
    /// Whether the last factorisation took the complement route (step 5 of the module
    /// documentation): then `a` keeps `Mᵀ`, `ft` holds `Fᵀ` (`r × nf`) and `g` the Cholesky
    /// factor of `I − F Fᵀ` (`nf × nf`).
    complement: bool,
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
            tall: false,
            fast: false,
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
            complement: false,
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

    /// Rank found by the last [`Self::factor`].
    pub(crate) fn rank(&self) -> usize {
        self.rank
    }

    /// Whether the last factorisation took the fast (full-rank, undamped) path; then the rank
    /// is `min(m, r)` and `W = I`.
    pub(crate) fn is_fast(&self) -> bool {
        self.fast
    }

    /// Whether the last factorisation took the complement route.
    #[cfg(test)]
    pub(crate) fn is_complement(&self) -> bool {
        self.complement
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
    pub(crate) fn factor(&mut self, settings: &SolverSettings) {
        self.factor_with(settings, true);
    }

    /// As [`Self::factor`], with the fast path allowed or not (tests compare both).
    pub(crate) fn factor_with(&mut self, settings: &SolverSettings, allow_fast: bool) {
        self.factor_route(settings, allow_fast, allow_fast);
    }

    /// As [`Self::factor`], with the tall direct route of [`Self::try_tall_direct`] not
    /// tried: the pivoted route of the module documentation (tests compare both).
    #[cfg(test)]
    pub(crate) fn factor_pivoted(&mut self, settings: &SolverSettings) {
        self.factor_route(settings, true, false);
    }

    fn factor_route(&mut self, settings: &SolverSettings, allow_fast: bool, allow_direct: bool) {
        let (r, m, p) = (self.r, self.m, self.p);
        self.complement = false;
        if allow_direct && m > r && self.try_tall_direct(settings) {
            return;
        }
        if allow_direct && m <= r && self.try_profile(settings) {
            return;
        }
        self.vend[..p].fill(r);
        for (j, pj) in self.perm[..m].iter_mut().enumerate() {
            *pj = j;
        }
        householder_qr(
            &mut self.a[..r * m],
            r,
            m,
            &mut self.tau[..p],
            Some((&mut self.perm[..m], &mut self.norms[..2 * m])),
        );
        self.tall = m > r;
        let c = &mut self.c[..p * p];
        if self.tall {
            // Rᵀ (m × p, lower trapezoidal) then its QR; the core is the upper triangle.
            let b = &mut self.bq[..m * p];
            b.fill(0.0);
            for i in 0..p {
                for col in i..m {
                    b[col + i * m] = self.a[i + col * r];
                }
            }
            householder_qr(b, m, p, &mut self.tau_b[..p], None);
            c.fill(0.0);
            for k in 0..p {
                for i in 0..=k {
                    c[i + k * p] = b[i + k * m];
                }
            }
        } else {
            // Rᵀ, lower triangular.
            c.fill(0.0);
            for i in 0..p {
                for k in 0..=i {
                    c[i + k * p] = self.a[k + i * r];
                }
            }
        }
        self.fast = allow_fast && self.try_fast_path(settings);
        if self.fast {
            self.rank = p;
            self.sweeps = 0;
            let w = &mut self.w[..p * p];
            w.fill(0.0);
            for k in 0..p {
                w[k + k * p] = 1.0;
            }
        } else {
            self.jacobi(settings.max_jacobi_sweeps);
            self.sort_and_rank(settings);
        }
    }

    /// Tall fast path (`m > r`): a plain Householder QR of `M` itself, `M = Q_b C`, with `Π`
    /// the identity and `Q = I` (no reflector: every `τ` is 0), which is the form of the
    /// tall case of the module documentation. One QR of `m × r` instead of two; the bound
    /// `1 / ‖C⁻¹‖_F = 1 / ‖M⁺‖_F` does not depend on the factorisation, so the fast-path
    /// decision is the one the pivoted route would make (to rounding). Returns `false`, with
    /// the input `Mᵀ` untouched, when the fast path does not apply.
    fn try_tall_direct(&mut self, settings: &SolverSettings) -> bool {
        let (r, m, p) = (self.r, self.m, self.p);
        debug_assert!(m > r && p == r);
        let b = &mut self.bq[..m * p];
        transpose(b, &self.a[..r * m], r, m);
        householder_qr(b, m, p, &mut self.tau_b[..p], None);
        let c = &mut self.c[..p * p];
        c.fill(0.0);
        for k in 0..p {
            c[k * p..k * p + k + 1].copy_from_slice(&b[k * m..k * m + k + 1]);
        }
        self.tall = true;
        if !self.try_fast_path(settings) {
            return false;
        }
        self.fast = true;
        self.rank = p;
        self.sweeps = 0;
        self.tau[..p].fill(0.0);
        self.vend[..p].fill(r);
        for (j, pj) in self.perm[..m].iter_mut().enumerate() {
            *pj = j;
        }
        let w = &mut self.w[..p * p];
        w.fill(0.0);
        for k in 0..p {
            w[k + k * p] = 1.0;
        }
        true
    }

    /// Wide fast path on sparse input (`m ≤ r`): when the columns of `Mᵀ` (the rows of `M`)
    /// end, below, in rows of zeros, order them by the row where their nonzeros end (that is
    /// `Π`, instead of norm pivoting) and run a plain Householder QR that works only on the
    /// rows down to each column's running profile: the reflectors' vectors are exactly zero
    /// below it (`vend`), so every later application of `Q` skips those rows. The core and
    /// the form are those of the module documentation (`M = Π C Q₁ᵀ`); the route is kept only
    /// when the fast path applies (its bound does not depend on the factorisation). Returns
    /// `false`, with the input restored, otherwise, or when the profile would save less than
    /// a quarter of the rows.
    fn try_profile(&mut self, settings: &SolverSettings) -> bool {
        let (r, m, p) = (self.r, self.m, self.p);
        if m == 0 {
            return false;
        }
        // The profile end of each column, in `norms[..m]` (small integers, exact as f64).
        let mut total = 0;
        for (k, pk) in self.perm[..m].iter_mut().enumerate() {
            *pk = k;
        }
        {
            let norms = &mut self.norms[..m];
            for (k, col) in self.a[..r * m].chunks_exact(r).enumerate() {
                let end = r - col.iter().rev().take_while(|&&x| x == 0.0).count();
                norms[k] = end as f64;
                total += end;
            }
        }
        if 4 * total > 3 * r * m {
            return false;
        }
        {
            let norms = &self.norms[..m];
            self.perm[..m].sort_unstable_by_key(|&k| (norms[k] as usize, k));
        }
        let (a, backup) = (&mut self.a[..r * m], &mut self.a_copy[..r * m]);
        backup.copy_from_slice(a);
        for (k, col) in a.chunks_exact_mut(r).enumerate() {
            let src = self.perm[k];
            col.copy_from_slice(&backup[src * r..(src + 1) * r]);
        }
        // Running profile: after the reflectors 0..j, column j is zero below the largest end
        // of the columns 0..=j, which the sorting makes its own (at least j + 1).
        let mut running = 0;
        for j in 0..p {
            let end = self.norms[self.perm[j]] as usize;
            running = running.max(end).max(j + 1);
            self.vend[j] = running;
        }
        householder_qr_profile(a, r, m, &mut self.tau[..p], &self.vend[..p]);
        let c = &mut self.c[..p * p];
        c.fill(0.0);
        for i in 0..p {
            for k in 0..=i {
                c[i + k * p] = a[k + i * r];
            }
        }
        self.tall = false;
        if !self.try_fast_path(settings) {
            self.a[..r * m].copy_from_slice(&self.a_copy[..r * m]);
            return false;
        }
        self.fast = true;
        self.rank = p;
        self.sweeps = 0;
        let w = &mut self.w[..p * p];
        w.fill(0.0);
        for k in 0..p {
            w[k + k * p] = 1.0;
        }
        true
    }

    /// The `r × nf` buffer where the caller writes `Fᵀ` for [`Self::factor_complement`], after
    /// [`Self::transposed_input`] (`nf ≤` the workspace's column bound).
    pub(crate) fn complement_input(&mut self, nf: usize) -> &mut [f64] {
        assert!(nf <= self.max_r, "decomposition workspace too small");
        self.nf = nf;
        &mut self.ft[..self.r * nf]
    }

    /// Complement route (step 5 of the module documentation), for `M = K[S, :]` the rows `S`
    /// of a matrix `K` with orthonormal columns, and `F = K[S̄, :]` (written through
    /// [`Self::complement_input`]) the other rows: `MᵀM = I − FᵀF`, so
    /// `(MᵀM)⁻¹ = I + Fᵀ G⁻¹ F` with `G = I − F Fᵀ` (`nf × nf`), whose eigenvalues below 1 are
    /// the squared singular values of `M` below 1. Kept only when `M` is tall or square, the
    /// Cholesky factor `L` of `G` gives `σ_min(M)² ≥ 1 / ‖L⁻¹‖_F²` at least
    /// [`COMPLEMENT_FLOOR`] (so that forming `G` loses no more than a few units of rounding),
    /// and that bound, with `‖M‖_F ≥ σ_max(M)`, shows the fast-path condition: then `M` has
    /// full column rank, no damping applies and `M⁺ = (MᵀM)⁻¹ Mᵀ` is what the QR route would
    /// compute, to rounding. Returns `false`, with the input `Mᵀ` untouched, otherwise.
    pub(crate) fn factor_complement(&mut self, settings: &SolverSettings) -> bool {
        let (m, r, nf) = (self.m, self.r, self.nf);
        self.complement = false;
        if r == 0 || m < r {
            return false;
        }
        let ft = &self.ft[..r * nf];
        let g = &mut self.g[..nf * nf];
        for a in 0..nf {
            for b in a..nf {
                let x = dot(&ft[a * r..(a + 1) * r], &ft[b * r..(b + 1) * r]);
                g[b + a * nf] = if a == b { 1.0 - x } else { -x };
            }
        }
        if !cholesky(g, nf) {
            return false;
        }
        let lambda_lower = if nf == 0 {
            1.0
        } else {
            let inv2 = lower_inverse_frobenius2(g, nf, &mut self.tmp_f[..nf]);
            if inv2.is_finite() && inv2 > 0.0 {
                (1.0 / inv2).min(1.0)
            } else {
                0.0
            }
        };
        if lambda_lower < COMPLEMENT_FLOOR {
            return false;
        }
        let sigma_lower = lambda_lower.sqrt();
        let a = &self.a[..r * m];
        let frob = dot(a, a).sqrt();
        if !undamped_full_rank(sigma_lower, frob, settings) {
            return false;
        }
        self.sigma_lower = sigma_lower;
        self.frob = frob;
        self.complement = true;
        self.fast = true;
        self.tall = m > r;
        self.rank = r;
        self.sweeps = 0;
        // Q = I and W = I: the right factor of this route is the identity, and there is no
        // null space.
        self.tau[..r].fill(0.0);
        self.vend[..r].fill(r);
        let w = &mut self.w[..r * r];
        w.fill(0.0);
        for k in 0..r {
            w[k + k * r] = 1.0;
        }
        true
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

    /// Inverts the triangular core and checks the fast-path condition.
    fn try_fast_path(&mut self, settings: &SolverSettings) -> bool {
        let p = self.p;
        if p == 0 {
            return false;
        }
        let c = &self.c[..p * p];
        let x = &mut self.c_inv[..p * p];
        x.fill(0.0);
        for j in 0..p {
            let col = &mut x[j * p..(j + 1) * p];
            col[j] = 1.0;
            if self.tall {
                // Upper triangular: backward substitution, column oriented.
                for k in (0..=j).rev() {
                    let d = c[k + k * p];
                    if d == 0.0 {
                        return false;
                    }
                    col[k] /= d;
                    let xk = col[k];
                    axpy(-xk, &c[k * p..k * p + k], &mut col[..k]);
                }
            } else {
                // Lower triangular: forward substitution, column oriented.
                for k in j..p {
                    let d = c[k + k * p];
                    if d == 0.0 {
                        return false;
                    }
                    col[k] /= d;
                    let xk = col[k];
                    axpy(-xk, &c[k * p + k + 1..(k + 1) * p], &mut col[k + 1..]);
                }
            }
        }
        let inv_frob = dot(x, x).sqrt();
        let frob = dot(c, c).sqrt();
        if !inv_frob.is_finite() {
            return false;
        }
        let sigma_min_lower = 1.0 / inv_frob;
        self.sigma_lower = sigma_min_lower;
        self.frob = frob;
        undamped_full_rank(sigma_min_lower, frob, settings)
    }

    fn jacobi(&mut self, max_sweeps: usize) {
        let p = self.p;
        let c = &mut self.c[..p * p];
        let w = &mut self.w[..p * p];
        w.fill(0.0);
        for k in 0..p {
            w[k + k * p] = 1.0;
        }
        let tol = f64::EPSILON * (p.max(1) as f64);
        self.sweeps = 0;
        for _ in 0..max_sweeps {
            self.sweeps += 1;
            for k in 0..p {
                let col = &c[k * p..(k + 1) * p];
                self.norms[k] = dot(col, col);
            }
            let mut rotated = false;
            for i in 0..p {
                for j in (i + 1)..p {
                    let alpha = self.norms[i];
                    let beta = self.norms[j];
                    if alpha == 0.0 || beta == 0.0 {
                        continue;
                    }
                    let (ci, cj) = two_columns(c, p, i, j);
                    let gamma = dot(ci, cj);
                    if gamma.abs() <= tol * (alpha * beta).sqrt() {
                        continue;
                    }
                    rotated = true;
                    let zeta = (beta - alpha) / (2.0 * gamma);
                    let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                    let cs = 1.0 / (1.0 + t * t).sqrt();
                    let sn = cs * t;
                    rotate(ci, cj, cs, sn);
                    let (wi, wj) = two_columns(w, p, i, j);
                    rotate(wi, wj, cs, sn);
                    self.norms[i] = alpha - t * gamma;
                    self.norms[j] = beta + t * gamma;
                }
            }
            if !rotated {
                break;
            }
        }
    }

    fn sort_and_rank(&mut self, settings: &SolverSettings) {
        let p = self.p;
        for k in 0..p {
            let col = &self.c[k * p..(k + 1) * p];
            self.sigma[k] = dot(col, col).sqrt();
        }
        // Selection sort by decreasing σ, swapping the columns of X and W along.
        for k in 0..p {
            let mut best = k;
            for l in (k + 1)..p {
                if self.sigma[l] > self.sigma[best] {
                    best = l;
                }
            }
            if best != k {
                self.sigma.swap(k, best);
                for i in 0..p {
                    self.c.swap(i + k * p, i + best * p);
                    self.w.swap(i + k * p, i + best * p);
                }
            }
        }
        let smax = if p > 0 { self.sigma[0] } else { 0.0 };
        let cut = (settings.rank_tolerance * smax).max(settings.singular_value_floor);
        self.rank = self.sigma[..p].iter().take_while(|&&s| s > cut).count();
        for k in 0..p {
            self.gain[k] = if k < self.rank {
                settings.inverse_gain(self.sigma[k])
            } else {
                0.0
            };
        }
    }

    /// `u (r) = M⁺ y` (damped pseudo-inverse) for `y` of length `m`.
    pub(crate) fn solve(&mut self, y: &[f64], u: &mut [f64]) {
        let (m, r, p, rank) = (self.m, self.r, self.p, self.rank);
        if self.complement {
            // u = (MᵀM)⁻¹ Mᵀ y.
            let u = &mut u[..r];
            gemv_n(u, &self.a[..r * m], &y[..m], r, m);
            complement_inverse(&self.ft, &self.g, r, self.nf, u, &mut self.tmp_f);
            return;
        }
        for j in 0..m {
            self.tmp_m[j] = y[self.perm[j]];
        }
        if self.tall {
            // Q_bᵀ = H_{p−1} … H_0: apply H_0 first.
            for j in 0..p {
                apply_reflector(&self.bq[..m * p], m, j, self.tau_b[j], &mut self.tmp_m[..m]);
            }
        }
        let t = &self.tmp_m[..p];
        let u = &mut u[..r];
        u.fill(0.0);
        if self.fast {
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
fn undamped_full_rank(sigma_lower: f64, frob: f64, settings: &SolverSettings) -> bool {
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

/// Scratch of [`LevelDecomposition::constrained_solve`] and [`orthonormal_columns`] for
/// levels of at most `max_m` rows and `max_r` columns (and at most `max_r` constraints);
/// allocated once.
#[derive(Clone, Debug)]
pub(crate) struct ConstraintScratch {
    /// `r × c`: `W = Qᵀ Y`.
    w: Vec<f64>,
    /// `r × c`: `W'` (range case) or `B = C⁻ᵀ W` (column case).
    b: Vec<f64>,
    /// `r × c`: the components of `Qᵀ Y` on the dropped singular directions.
    nw: Vec<f64>,
    /// `c × c`: a Gram matrix, then its Cholesky factor.
    gram: Vec<f64>,
    /// `m`: the permuted (and, tall, rotated) right-hand side.
    rhs: Vec<f64>,
    /// `r`: `x = C⁻¹ t`.
    x: Vec<f64>,
    /// `c`: multipliers.
    z: Vec<f64>,
    /// `max(r, c)`: one column of a triangular inverse, or `B z`.
    col: Vec<f64>,
    /// `c`: Householder coefficients, permutation and column norms of
    /// [`orthonormal_columns`].
    tau: Vec<f64>,
    perm: Vec<usize>,
    norms: Vec<f64>,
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
        settings: &SolverSettings,
        s: &mut ConstraintScratch,
        u: &mut [f64],
    ) -> Option<usize> {
        let (m, r, p, rank) = (self.m, self.r, self.p, self.rank);
        if c > r {
            return None;
        }
        let u = &mut u[..r];
        if self.complement {
            return self.complement_constrained_solve(rhs, y, c, s, u);
        }
        let range_case = rank + c <= r;
        let column_case = self.fast && p == r;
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
        let (sigma_low, sigma_high, dropped) = if self.fast {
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
        if self.tall {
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
            if self.fast {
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
            let lambda_lower = if cholesky(gram, c) {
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
                        } else if self.fast {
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
            cholesky_solve(gram, c, z);
            for d in 0..c {
                axpy(z[d], &wp[d * rank..(d + 1) * rank], x);
            }
            u.fill(0.0);
            if self.fast {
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
            if !cholesky(gram, c) {
                return None;
            }
            for d in 0..c {
                z[d] = dot(&wq[d * r..(d + 1) * r], x);
            }
            cholesky_solve(gram, c, z);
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

impl LevelDecomposition {
    /// [`Self::constrained_solve`] on the complement route: `M` has full column rank `r` and
    /// no damping applies (checked by [`Self::factor_complement`]), so `M Z` keeps full column
    /// rank and passes the same test (`σ_min(M Z) ≥ σ_min(M)`). The minimiser of `‖M u − rhs‖`
    /// under `Yᵀ u = 0` is `u = x − V z` with `x = (MᵀM)⁻¹ Mᵀ rhs`, `V = (MᵀM)⁻¹ Y` and
    /// `(Yᵀ V) z = Yᵀ x` (`Yᵀ V ⪰ I`, as `MᵀM ⪯ I`); returns the rank `r − c`.
    fn complement_constrained_solve(
        &self,
        rhs: &[f64],
        y: &[f64],
        c: usize,
        s: &mut ConstraintScratch,
        u: &mut [f64],
    ) -> Option<usize> {
        let (m, r) = (self.m, self.r);
        let x = &mut s.x[..r];
        gemv_n(x, &self.a[..r * m], &rhs[..m], r, m);
        let (ft, g, nf) = (&self.ft[..], &self.g[..], self.nf);
        let t = &mut s.col[..nf];
        complement_inverse(ft, g, r, nf, x, t);
        let v = &mut s.b[..r * c];
        v.copy_from_slice(&y[..r * c]);
        for col in v.chunks_exact_mut(r) {
            complement_inverse(ft, g, r, nf, col, t);
        }
        let gram = &mut s.gram[..c * c];
        for a in 0..c {
            for e in 0..=a {
                gram[a + e * c] = dot(&y[a * r..(a + 1) * r], &v[e * r..(e + 1) * r]);
            }
        }
        if !cholesky(gram, c) {
            return None;
        }
        let z = &mut s.z[..c];
        for (d, zd) in z.iter_mut().enumerate() {
            *zd = dot(&y[d * r..(d + 1) * r], x);
        }
        cholesky_solve(gram, c, z);
        u.copy_from_slice(x);
        for (d, &zd) in z.iter().enumerate() {
            axpy(-zd, &v[d * r..(d + 1) * r], u);
        }
        Some(r - c)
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

/// `‖T⁻¹‖_F²` of the upper triangle `T` of an `n × n` block with leading dimension `ld`
/// (infinite or NaN when `T` is singular); `x` is a scratch of length `n`.
fn upper_inverse_frobenius2(t: &[f64], n: usize, ld: usize, x: &mut [f64]) -> f64 {
    let mut sum = 0.0;
    for j in 0..n {
        for k in (0..=j).rev() {
            let mut v = if k == j { 1.0 } else { 0.0 };
            for l in (k + 1)..=j {
                v -= t[k + l * ld] * x[l];
            }
            x[k] = v / t[k + k * ld];
            sum += x[k] * x[k];
        }
    }
    sum
}

/// `‖L⁻¹‖_F²` of the lower triangle `L` of an `n × n` column-major matrix; `x` is a scratch
/// of length `n`.
fn lower_inverse_frobenius2(l: &[f64], n: usize, x: &mut [f64]) -> f64 {
    let mut sum = 0.0;
    for j in 0..n {
        for k in j..n {
            let mut v = if k == j { 1.0 } else { 0.0 };
            for i in j..k {
                v -= l[k + i * n] * x[i];
            }
            x[k] = v / l[k + k * n];
            sum += x[k] * x[k];
        }
    }
    sum
}

/// In-place Cholesky factorisation `A = L Lᵀ` of a symmetric `n × n` column-major matrix
/// (only its lower triangle is read; `L` replaces it). Returns `false` when `A` is not
/// numerically positive definite.
fn cholesky(a: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j + j * n];
        for k in 0..j {
            d -= a[j + k * n] * a[j + k * n];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j + j * n] = d;
        for i in (j + 1)..n {
            let mut v = a[i + j * n];
            for k in 0..j {
                v -= a[i + k * n] * a[j + k * n];
            }
            a[i + j * n] = v / d;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place, `L` from [`cholesky`].
fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    for k in 0..n {
        let mut v = b[k];
        for i in 0..k {
            v -= l[k + i * n] * b[i];
        }
        b[k] = v / l[k + k * n];
    }
    for k in (0..n).rev() {
        let mut v = b[k];
        for i in (k + 1)..n {
            v -= l[i + k * n] * b[i];
        }
        b[k] = v / l[k + k * n];
    }
}

/// Relative size under which a downdated squared column norm is recomputed (`√ε`).
const NORM_RECOMPUTE: f64 = 1.5e-8;

/// In-place Householder QR of `a` (`rows × cols`, column-major), with column pivoting when
/// `pivot` gives the permutation (initialised by the caller) and a norm scratch of length
/// `2 cols`. On return `R`
/// is on and above the diagonal, the reflector vectors (implicit leading 1) below it, and
/// `tau` holds `min(rows, cols)` reflector coefficients (`H = I − τ v vᵀ`).
fn householder_qr(
    a: &mut [f64],
    rows: usize,
    cols: usize,
    tau: &mut [f64],
    mut pivot: Option<(&mut [usize], &mut [f64])>,
) {
    let kmax = rows.min(cols);
    for j in 0..kmax {
        if let Some((perm, norms)) = pivot.as_mut() {
            // The remaining column of largest norm. Squared norms of the rows j.. are
            // downdated (minus the square of the entry of row j − 1) and recomputed exactly on
            // the first step and whenever the downdate has cancelled below √ε of the last
            // exact value (LAPACK's xGEQP3 safeguard); `norms[cols..]` keeps the exact values.
            let (cur, exact) = norms.split_at_mut(cols);
            let mut best = j;
            let mut best_norm = -1.0;
            for c in j..cols {
                let n2 = if j > 0 {
                    let top = a[(j - 1) + c * rows];
                    cur[c] - top * top
                } else {
                    -1.0
                };
                let n2 = if j == 0 || n2 <= NORM_RECOMPUTE * exact[c] {
                    let col = &a[c * rows + j..(c + 1) * rows];
                    let e = dot(col, col);
                    exact[c] = e;
                    e
                } else {
                    n2
                };
                cur[c] = n2;
                if n2 > best_norm {
                    best_norm = n2;
                    best = c;
                }
            }
            if best != j {
                let (lo, hi) = a.split_at_mut(best * rows);
                lo[j * rows..(j + 1) * rows].swap_with_slice(&mut hi[..rows]);
                perm.swap(j, best);
                cur.swap(j, best);
                exact.swap(j, best);
            }
        }
        let alpha = a[j + j * rows];
        let tail_norm2 = {
            let tail = &a[j * rows + j + 1..(j + 1) * rows];
            dot(tail, tail)
        };
        if tail_norm2 == 0.0 {
            tau[j] = 0.0;
            continue;
        }
        let norm = (alpha * alpha + tail_norm2).sqrt();
        let beta = if alpha >= 0.0 { -norm } else { norm };
        tau[j] = (beta - alpha) / beta;
        let scale = 1.0 / (alpha - beta);
        for x in &mut a[j * rows + j + 1..(j + 1) * rows] {
            *x *= scale;
        }
        a[j + j * rows] = beta;
        let t = tau[j];
        let (head, rest) = a.split_at_mut((j + 1) * rows);
        let v = &head[j * rows + j + 1..(j + 1) * rows];
        for c in (j + 1)..cols {
            let col = &mut rest[(c - j - 1) * rows + j..(c - j) * rows];
            let wv = t * (col[0] + dot(v, &col[1..]));
            col[0] -= wv;
            axpy(-wv, v, &mut col[1..]);
        }
    }
}

/// In-place Householder QR of `a` (`rows × cols`, column-major, no pivoting) whose column `j`
/// is zero below row `ends[j]` once the reflectors `0..j` are applied (`ends` nondecreasing,
/// `j < ends[j] ≤ rows`, for the `min(rows, cols)` reflectors): reflector `j` is computed and
/// applied on the rows `j..ends[j]` only. Output as [`householder_qr`]; the reflector vectors
/// are zero below `ends[j]`.
fn householder_qr_profile(
    a: &mut [f64],
    rows: usize,
    cols: usize,
    tau: &mut [f64],
    ends: &[usize],
) {
    let kmax = rows.min(cols);
    for j in 0..kmax {
        let end = ends[j];
        let alpha = a[j + j * rows];
        let tail_norm2 = {
            let tail = &a[j * rows + j + 1..j * rows + end];
            dot(tail, tail)
        };
        if tail_norm2 == 0.0 {
            tau[j] = 0.0;
            continue;
        }
        let norm = (alpha * alpha + tail_norm2).sqrt();
        let beta = if alpha >= 0.0 { -norm } else { norm };
        tau[j] = (beta - alpha) / beta;
        let scale = 1.0 / (alpha - beta);
        for x in &mut a[j * rows + j + 1..j * rows + end] {
            *x *= scale;
        }
        a[j + j * rows] = beta;
        let t = tau[j];
        let (head, rest) = a.split_at_mut((j + 1) * rows);
        let v = &head[j * rows + j + 1..j * rows + end];
        for col in rest[..(cols - j - 1) * rows].chunks_exact_mut(rows) {
            let col = &mut col[j..end];
            let wv = t * (col[0] + dot(v, &col[1..]));
            col[0] -= wv;
            axpy(-wv, v, &mut col[1..]);
        }
    }
}

/// `x ← (MᵀM)⁻¹ x = x + Fᵀ G⁻¹ F x` on the complement route, from `ft = Fᵀ` (`r × nf`) and
/// the Cholesky factor `g` of `G = I − F Fᵀ`; `t` is a scratch of length at least `nf`.
fn complement_inverse(ft: &[f64], g: &[f64], r: usize, nf: usize, x: &mut [f64], t: &mut [f64]) {
    let ft = &ft[..r * nf];
    let t = &mut t[..nf];
    for (ta, fa) in t.iter_mut().zip(ft.chunks_exact(r)) {
        *ta = dot(fa, x);
    }
    cholesky_solve(&g[..nf * nf], nf, t);
    for (&ta, fa) in t.iter().zip(ft.chunks_exact(r)) {
        axpy(ta, fa, x);
    }
}

/// Applies reflector `j` of a QR stored in `a` (`rows` rows) to the vector `x` (`rows`).
#[inline]
fn apply_reflector(a: &[f64], rows: usize, j: usize, tau: f64, x: &mut [f64]) {
    if tau == 0.0 {
        return;
    }
    dense::reflect(&a[j * rows + j + 1..(j + 1) * rows], tau, &mut x[j..rows]);
}

/// Two distinct columns `i < j` of a column-major matrix with `m` rows, both mutable.
#[inline]
fn two_columns(x: &mut [f64], m: usize, i: usize, j: usize) -> (&mut [f64], &mut [f64]) {
    debug_assert!(i < j);
    let (lo, hi) = x.split_at_mut(j * m);
    (&mut lo[i * m..(i + 1) * m], &mut hi[..m])
}

/// `[x y] ← [x y] [[c, s], [−s, c]]`.
#[inline]
fn rotate(x: &mut [f64], y: &mut [f64], c: f64, s: f64) {
    for (xi, yi) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*xi, *yi);
        *xi = c * a - s * b;
        *yi = s * a + c * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(rng: &mut ChaCha8Rng, m: usize, n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(m, n, |_, _| rng.random_range(-1.0..1.0))
    }

    fn decompose_with(mat: &DMatrix<f64>, s: &SolverSettings, fast: bool) -> LevelDecomposition {
        let (m, r) = mat.shape();
        let mut d = LevelDecomposition::new(m, r);
        d.transposed_input(m, r)
            .copy_from_slice(mat.transpose().as_slice());
        d.factor_with(s, fast);
        d
    }

    fn decompose(mat: &DMatrix<f64>, s: &SolverSettings) -> LevelDecomposition {
        decompose_with(mat, s, true)
    }

    #[test]
    fn fast_path_equals_jacobi_path() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for &(m, r) in &[(3, 7), (6, 6), (9, 4), (1, 5), (5, 1), (15, 38), (32, 16)] {
            let mat = random(&mut rng, m, r);
            for s in [SolverSettings::undamped(), SolverSettings::default()] {
                let mut fast = decompose_with(&mat, &s, true);
                let mut slow = decompose_with(&mat, &s, false);
                let smin = mat.clone().svd(false, false).singular_values.min();
                let guaranteed = smin >= (m.min(r) as f64).sqrt() * s.damping_threshold;
                assert!(
                    !guaranteed || fast.is_fast(),
                    "{m}x{r} should take the fast path"
                );
                if fast.is_fast() {
                    assert_eq!(fast.sweeps(), 0);
                }
                assert!(!slow.is_fast() && slow.sweeps() > 0);
                assert_eq!(fast.rank(), slow.rank());
                let y = nalgebra::DVector::from_fn(m, |_, _| rng.random_range(-1.0..1.0));
                let mut uf = vec![0.0; r];
                let mut us = vec![0.0; r];
                fast.solve(y.as_slice(), &mut uf);
                slow.solve(y.as_slice(), &mut us);
                let expected = mat.clone().pseudo_inverse(1e-12).unwrap() * &y;
                for k in 0..r {
                    assert!((uf[k] - us[k]).abs() < 1e-11, "{m}x{r}");
                    if s.damping_threshold == 0.0 {
                        assert!((uf[k] - expected[k]).abs() < 1e-11, "{m}x{r}");
                    }
                }
                let nn = r - fast.rank();
                let mut tq = DMatrix::<f64>::identity(r, r);
                let mut scratch = vec![0.0; r];
                fast.apply_q_right(tq.as_mut_slice(), r, &mut scratch);
                let mut zf = DMatrix::<f64>::zeros(r, nn);
                fast.null_basis(tq.as_slice(), r, zf.as_mut_slice());
                let mut tail = DMatrix::<f64>::zeros(r, r - m.min(r));
                fast.q_tail(tail.as_mut_slice());
                assert!((&tail - &zf).norm() < 1e-12);
                // Same null space from both paths (bases may differ by a rotation).
                let mut tq2 = DMatrix::<f64>::identity(r, r);
                slow.apply_q_right(tq2.as_mut_slice(), r, &mut scratch);
                let mut zs = DMatrix::<f64>::zeros(r, nn);
                slow.null_basis(tq2.as_slice(), r, zs.as_mut_slice());
                assert!((&zf * zf.transpose() - &zs * zs.transpose()).norm() < 1e-11);
                assert!((&mat * &zf).norm() < 1e-11);
            }
        }
    }

    /// `m × r` rows of a random `n × r` matrix with orthonormal columns (the structure of a
    /// posture level: `J K` with `J` a selection), optionally with `r − rank` columns
    /// combinations of the others.
    fn selected_orthonormal(rng: &mut ChaCha8Rng, m: usize, n: usize, r: usize) -> DMatrix<f64> {
        let k = random(rng, n, r).qr().q();
        k.rows(n - m, m).into_owned()
    }

    #[test]
    fn tall_direct_route_equals_pivoted_route() {
        let mut rng = ChaCha8Rng::seed_from_u64(19);
        let s = SolverSettings::default();
        let mut mats = Vec::new();
        for &(m, r) in &[(9, 4), (5, 1), (32, 16), (7, 6), (32, 20)] {
            mats.push(random(&mut rng, m, r));
        }
        for &(m, n, r) in &[(32, 38, 16), (32, 38, 10), (12, 14, 9), (32, 38, 30)] {
            mats.push(selected_orthonormal(&mut rng, m, n, r));
        }
        // Rank deficient (the direct route must decline) and nearly so.
        let low = random(&mut rng, 32, 5) * random(&mut rng, 5, 16);
        mats.push(low.clone());
        let mut near = low;
        near += random(&mut rng, 32, 16) * 1e-6;
        mats.push(near);
        let mut graded = random(&mut rng, 20, 8);
        for (k, mut col) in graded.column_iter_mut().enumerate() {
            col *= 10f64.powi(-(k as i32));
        }
        mats.push(graded);
        let mut fast_count = 0;
        for mat in &mats {
            let (m, r) = mat.shape();
            let mut direct = decompose(mat, &s);
            fast_count += usize::from(direct.is_fast());
            let mut pivoted = LevelDecomposition::new(m, r);
            pivoted
                .transposed_input(m, r)
                .copy_from_slice(mat.transpose().as_slice());
            pivoted.factor_pivoted(&s);
            assert_eq!(direct.is_fast(), pivoted.is_fast(), "{m}x{r}");
            assert_eq!(direct.rank(), pivoted.rank(), "{m}x{r}");
            let y = nalgebra::DVector::from_fn(m, |_, _| rng.random_range(-1.0..1.0));
            let mut ud = vec![0.0; r];
            let mut up = vec![0.0; r];
            direct.solve(y.as_slice(), &mut ud);
            pivoted.solve(y.as_slice(), &mut up);
            let scale = up.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            for k in 0..r {
                assert!((ud[k] - up[k]).abs() < 1e-11 * scale, "{m}x{r}");
            }
            // The update of clamped directions (column case) from both factorisations.
            if direct.is_fast() && r > 2 {
                let yc = random(&mut rng, r, 2).qr().q();
                let mut scratch = ConstraintScratch::new(m, r);
                let (mut cd, mut cp) = (vec![0.0; r], vec![0.0; r]);
                let kd = direct.constrained_solve(
                    y.as_slice(),
                    yc.as_slice(),
                    2,
                    &s,
                    &mut scratch,
                    &mut cd,
                );
                let kp = pivoted.constrained_solve(
                    y.as_slice(),
                    yc.as_slice(),
                    2,
                    &s,
                    &mut scratch,
                    &mut cp,
                );
                assert_eq!(kd, kp, "{m}x{r}");
                for k in 0..r {
                    assert!((cd[k] - cp[k]).abs() < 1e-11 * scale, "{m}x{r}");
                }
                let mut tq = DMatrix::<f64>::identity(r, r);
                let mut sc = vec![0.0; r];
                direct.apply_q_right(tq.as_mut_slice(), r, &mut sc);
                assert_eq!(tq, DMatrix::<f64>::identity(r, r));
            }
        }
        // Both routes exercised: the direct one, and its fallback.
        assert!(fast_count >= 9 && fast_count < mats.len(), "{fast_count}");
    }

    /// `m × r` with row `i` zero beyond column `ends[i]` (the profile of stacked foot and
    /// centre-of-mass Jacobians), rows in the given order.
    fn profiled(rng: &mut ChaCha8Rng, ends: &[usize], r: usize) -> DMatrix<f64> {
        let mut mat = random(rng, ends.len(), r);
        for (i, &e) in ends.iter().enumerate() {
            for c in e..r {
                mat[(i, c)] = 0.0;
            }
        }
        mat
    }

    #[test]
    fn profile_route_equals_pivoted_route() {
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let s = SolverSettings::default();
        let feet: Vec<usize> = [38, 38].into_iter().chain([12; 6]).chain([18; 6]).collect();
        let mut mats = vec![
            profiled(&mut rng, &feet, 38),
            profiled(&mut rng, &[5, 9, 9, 3, 20, 7], 20),
            profiled(&mut rng, &[4, 4, 4, 4], 12),
            profiled(&mut rng, &[1, 2, 3, 30, 4], 30),
            // Square, the rows given out of profile order.
            profiled(&mut rng, &[6, 2, 1, 4, 3, 6], 6),
        ];
        // Rank deficient (two equal rows: the route must decline), a zero row, and rows whose
        // profiles leave fewer columns than rows above them (`ends[j] ≤ j`: zero pivots).
        let mut twins = profiled(&mut rng, &feet, 38);
        let row = twins.row(3).into_owned();
        twins.set_row(4, &row);
        mats.push(twins);
        let mut zero = profiled(&mut rng, &[10, 10, 10], 30);
        zero.row_mut(1).fill(0.0);
        mats.push(zero);
        mats.push(profiled(&mut rng, &[1, 1, 3, 5], 10));
        let mut taken = 0;
        for mat in &mats {
            let (m, r) = mat.shape();
            let mut route = decompose(mat, &s);
            let mut pivoted = LevelDecomposition::new(m, r);
            pivoted
                .transposed_input(m, r)
                .copy_from_slice(mat.transpose().as_slice());
            pivoted.factor_pivoted(&s);
            taken += usize::from(route.vend[..route.p].iter().any(|&e| e < r));
            assert_eq!(route.is_fast(), pivoted.is_fast(), "{m}x{r}");
            assert_eq!(route.rank(), pivoted.rank(), "{m}x{r}");
            let y = nalgebra::DVector::from_fn(m, |_, _| rng.random_range(-1.0..1.0));
            let (mut ua, mut ub) = (vec![0.0; r], vec![0.0; r]);
            route.solve(y.as_slice(), &mut ua);
            pivoted.solve(y.as_slice(), &mut ub);
            let scale = ub.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            for k in 0..r {
                assert!((ua[k] - ub[k]).abs() < 1e-11 * scale, "{m}x{r}");
            }
            // Same null space (q_tail and apply_q_right + null_basis) and range.
            let nn = r - route.rank();
            let null = |d: &LevelDecomposition| {
                let mut tq = DMatrix::<f64>::identity(r, r);
                d.apply_q_right(tq.as_mut_slice(), r, &mut vec![0.0; r]);
                let mut z = DMatrix::<f64>::zeros(r, nn);
                d.null_basis(tq.as_slice(), r, z.as_mut_slice());
                z
            };
            let (za, zb) = (null(&route), null(&pivoted));
            assert!((&za * za.transpose() - &zb * zb.transpose()).norm() < 1e-11);
            assert!((za.transpose() * &za - DMatrix::identity(nn, nn)).norm() < 1e-12);
            if route.is_fast() {
                let mut tail = DMatrix::<f64>::zeros(r, r - m.min(r));
                route.q_tail(tail.as_mut_slice());
                assert!((&tail - &za).norm() < 1e-12, "{m}x{r}");
            }
            let rank = route.rank();
            let (mut va, mut vb) = (DMatrix::zeros(r, rank), DMatrix::zeros(r, rank));
            route.range_basis(va.as_mut_slice());
            pivoted.range_basis(vb.as_mut_slice());
            assert!((&va * va.transpose() - &vb * vb.transpose()).norm() < 1e-11);
            // The update for clamped directions (range case).
            if route.is_fast() && rank + 2 <= r {
                let yc = random(&mut rng, r, 2).qr().q();
                let mut cs = ConstraintScratch::new(m, r);
                let (mut ca, mut cb) = (vec![0.0; r], vec![0.0; r]);
                let ka =
                    route.constrained_solve(y.as_slice(), yc.as_slice(), 2, &s, &mut cs, &mut ca);
                let kb =
                    pivoted.constrained_solve(y.as_slice(), yc.as_slice(), 2, &s, &mut cs, &mut cb);
                assert_eq!(ka, kb, "{m}x{r}");
                for k in 0..r {
                    assert!((ca[k] - cb[k]).abs() < 1e-11 * scale, "{m}x{r}");
                }
            }
        }
        // The route taken on the full-rank profiles, declined on the others.
        assert_eq!(taken, 5);
    }

    /// `M = K[sel, :]` and `Fᵀ = K[rest, :]ᵀ` of an orthonormal `K` (`n × r`), decomposed on
    /// the complement route when `complement` (else by the pivoted QR route).
    fn decompose_selection(
        k: &DMatrix<f64>,
        sel: &[usize],
        s: &SolverSettings,
        complement: bool,
    ) -> (LevelDecomposition, bool) {
        let (n, r) = k.shape();
        let m = sel.len();
        let rest: Vec<usize> = (0..n).filter(|j| !sel.contains(j)).collect();
        let mut d = LevelDecomposition::new(m, n);
        let a = d.transposed_input(m, r);
        for (row, &j) in sel.iter().enumerate() {
            for c in 0..r {
                a[c + row * r] = k[(j, c)];
            }
        }
        if !complement {
            d.factor_pivoted(s);
            return (d, false);
        }
        let ft = d.complement_input(rest.len());
        for (f, &j) in rest.iter().enumerate() {
            for c in 0..r {
                ft[c + f * r] = k[(j, c)];
            }
        }
        let taken = d.factor_complement(s);
        if !taken {
            d.factor(s);
        }
        (d, taken)
    }

    #[test]
    fn complement_route_equals_qr_route() {
        let mut rng = ChaCha8Rng::seed_from_u64(29);
        let s = SolverSettings::default();
        let mut taken = 0;
        // (n, r, m): the Talos posture level (38, 17, 32), square, no complement, and others.
        for &(n, r, m) in &[
            (38, 17, 32),
            (38, 16, 32),
            (12, 6, 6),
            (9, 4, 9),
            (20, 3, 14),
        ] {
            for trial in 0..3 {
                let k = random(&mut rng, n, r).qr().q();
                let mut idx: Vec<usize> = (0..n).collect();
                for i in (1..n).rev() {
                    idx.swap(i, rng.random_range(0..=i));
                }
                // Rows in any order (trial 0 keeps the increasing order of a posture level).
                let mut sel = idx[..m].to_vec();
                if trial == 0 {
                    sel.sort_unstable();
                }
                let (mut route, ok) = decompose_selection(&k, &sel, &s, true);
                let (mut qr, _) = decompose_selection(&k, &sel, &s, false);
                let mat = DMatrix::from_fn(m, r, |i, c| k[(sel[i], c)]);
                let smin = mat.clone().svd(false, false).singular_values.min();
                if smin * smin > 2.0 * COMPLEMENT_FLOOR * (n - m).max(1) as f64 {
                    assert!(ok, "{n} {r} {m}: sigma_min {smin}");
                }
                taken += usize::from(ok);
                assert_eq!(route.rank(), qr.rank());
                assert!(!ok || (route.is_fast() && route.rank() == r));
                let y = nalgebra::DVector::from_fn(m, |_, _| rng.random_range(-1.0..1.0));
                let (mut ua, mut ub) = (vec![0.0; r], vec![0.0; r]);
                route.solve(y.as_slice(), &mut ua);
                qr.solve(y.as_slice(), &mut ub);
                let expected = mat.clone().pseudo_inverse(1e-12).unwrap() * &y;
                let scale = ub.iter().fold(1.0f64, |a, x| a.max(x.abs()));
                for c in 0..r {
                    let (da, db) = ((ua[c] - ub[c]).abs(), (ua[c] - expected[c]).abs());
                    assert!(da < 1e-12 * scale, "{n} {r} {m} {ok} {smin}: {da}");
                    assert!(!ok || db < 1e-12 * scale, "{n} {r} {m}: {db}");
                }
                // The clamped-direction update (column case), one to three directions.
                let c = 1 + trial;
                if c < r {
                    let yc = random(&mut rng, r, c).qr().q();
                    let mut cs = ConstraintScratch::new(m, n);
                    let (mut ca, mut cb) = (vec![0.0; r], vec![0.0; r]);
                    let ka = route.constrained_solve(
                        y.as_slice(),
                        yc.as_slice(),
                        c,
                        &s,
                        &mut cs,
                        &mut ca,
                    );
                    let kb =
                        qr.constrained_solve(y.as_slice(), yc.as_slice(), c, &s, &mut cs, &mut cb);
                    assert_eq!(ka, kb, "{n} {r} {m}");
                    if !ok {
                        continue;
                    }
                    assert_eq!(ka, Some(r - c));
                    // Against Z (M Z)⁺ y, Z an orthonormal basis of {u : Ycᵀ u = 0}.
                    let full = DMatrix::from_fn(r, r, |i, j| if j < c { yc[(i, j)] } else { 0.0 })
                        + DMatrix::from_fn(
                            r,
                            r,
                            |i, j| {
                                if j >= c {
                                    random_entry(i, j)
                                } else {
                                    0.0
                                }
                            },
                        );
                    let z = full.qr().q().columns(c, r - c).into_owned();
                    let reference = &z * ((&mat * &z).pseudo_inverse(1e-12).unwrap() * &y);
                    for i in 0..r {
                        assert!((ca[i] - cb[i]).abs() < 1e-12 * scale, "{n} {r} {m}");
                        assert!((ca[i] - reference[i]).abs() < 1e-12 * scale, "{n} {r} {m}");
                    }
                }
            }
        }
        assert!(taken >= 12, "{taken}");
        // Under the floor: a column of K mostly in the rows outside the selection, so that
        // σ_min(M)² ≈ 0.016 (undamped, full rank: only the floor declines the route), and
        // far under it (σ_min(M) ≈ 1e-3, damped).
        for scale in [0.1, 1e-3] {
            let n = 12;
            let mut k = random(&mut rng, n, 4);
            for i in 0..n {
                k[(i, 0)] = if i >= 10 { 1.0 } else { scale * k[(i, 0)] };
            }
            let k = k.qr().q();
            let sel: Vec<usize> = (0..10).collect();
            let (mut route, ok) = decompose_selection(&k, &sel, &s, true);
            assert!(!ok, "an ill-conditioned level declines the route ({scale})");
            let (mut qr, _) = decompose_selection(&k, &sel, &s, false);
            let y = nalgebra::DVector::from_fn(10, |_, _| rng.random_range(-1.0..1.0));
            let (mut ua, mut ub) = (vec![0.0; 4], vec![0.0; 4]);
            route.solve(y.as_slice(), &mut ua);
            qr.solve(y.as_slice(), &mut ub);
            for c in 0..4 {
                assert!((ua[c] - ub[c]).abs() < 1e-10);
            }
        }
    }

    /// A fixed pseudo-random entry (to complete a basis).
    fn random_entry(i: usize, j: usize) -> f64 {
        ((i * 31 + j * 17) as f64 * 0.713).sin()
    }

    #[test]
    fn singular_values_match_nalgebra() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for &(m, r) in &[(3, 7), (6, 6), (9, 4), (1, 5), (5, 1)] {
            let mat = random(&mut rng, m, r);
            let d = decompose_with(&mat, &SolverSettings::undamped(), false);
            let mut reference: Vec<f64> = mat
                .clone()
                .svd(false, false)
                .singular_values
                .iter()
                .copied()
                .collect();
            reference.sort_by(|a, b| b.partial_cmp(a).unwrap());
            for (a, b) in d.singular_values().iter().zip(&reference) {
                assert!((a - b).abs() < 1e-12, "{m}x{r}: {a} vs {b}");
            }
            assert_eq!(d.rank(), m.min(r));
        }
    }

    #[test]
    fn pseudo_inverse_and_null_basis_of_rank_deficient_matrix() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        // 5 × 8 of rank 3.
        let mat = random(&mut rng, 5, 3) * random(&mut rng, 3, 8);
        let s = SolverSettings::undamped();
        let mut d = decompose(&mat, &s);
        assert_eq!(d.rank(), 3);
        let y = nalgebra::DVector::from_fn(5, |i, _| i as f64 - 2.0);
        let mut u = vec![0.0; 8];
        d.solve(y.as_slice(), &mut u);
        let pinv = mat.clone().pseudo_inverse(1e-10).unwrap();
        let expected = pinv * &y;
        for (a, b) in u.iter().zip(expected.iter()) {
            assert!((a - b).abs() < 1e-10);
        }
        // Null basis with K = I: orthonormal and annihilated by the matrix.
        let mut tq = DMatrix::<f64>::identity(8, 8);
        let mut scratch = vec![0.0; 8];
        d.apply_q_right(tq.as_mut_slice(), 8, &mut scratch);
        let mut z = DMatrix::<f64>::zeros(8, 5);
        d.null_basis(tq.as_slice(), 8, z.as_mut_slice());
        assert!((z.transpose() * &z - DMatrix::identity(5, 5)).norm() < 1e-12);
        assert!((&mat * &z).norm() < 1e-12);
        // Range basis: M⁺M = V Vᵀ.
        let mut v = DMatrix::<f64>::zeros(8, 3);
        d.range_basis(v.as_mut_slice());
        let pp = mat.clone().pseudo_inverse(1e-10).unwrap() * &mat;
        assert!((&v * v.transpose() - pp).norm() < 1e-10);
        let _ = d.sweeps();
    }
}
