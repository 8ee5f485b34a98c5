//! The complement route (step 5 of the module documentation): a level whose matrix is a
//! selection of rows of an orthonormal basis, `M = K[S, :]`, solved through the Woodbury
//! identity on the other rows `F = K[S̄, :]` (a system of their size) instead of a QR of
//! `M`. Kept only when it provably has full column rank, no damping and a well-conditioned
//! `MᵀM`.

use super::{undamped_full_rank, ConstraintScratch, LevelDecomposition, Route, COMPLEMENT_FLOOR};
use crate::control::StackSolverSettings;
use crate::math::dense::{
    axpy, cholesky, cholesky_solve, dot, gemv_n, lower_inverse_frobenius2, Definite,
};

impl LevelDecomposition {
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
    pub(crate) fn factor_complement(&mut self, settings: &StackSolverSettings) -> bool {
        let (m, r, nf) = (self.m, self.r, self.nf);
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
        if !cholesky(g, nf, nf, Definite::Fail) {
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
        self.route = Route::Complement;
        self.rank = r;
        self.sweeps = 0;
        // Q = I and W = I: the right factor of this route is the identity, and there is no
        // null space.
        self.tau[..r].fill(0.0);
        self.vend[..r].fill(r);
        self.identity_w();
        true
    }

    /// [`Self::constrained_solve`] on the complement route: `M` has full column rank `r` and
    /// no damping applies (checked by [`Self::factor_complement`]), so `M Z` keeps full column
    /// rank and passes the same test (`σ_min(M Z) ≥ σ_min(M)`). The minimiser of `‖M u − rhs‖`
    /// under `Yᵀ u = 0` is `u = x − V z` with `x = (MᵀM)⁻¹ Mᵀ rhs`, `V = (MᵀM)⁻¹ Y` and
    /// `(Yᵀ V) z = Yᵀ x` (`Yᵀ V ⪰ I`, as `MᵀM ⪯ I`); returns the rank `r − c`.
    pub(super) fn complement_constrained_solve(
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
        if !cholesky(gram, c, c, Definite::Fail) {
            return None;
        }
        let z = &mut s.z[..c];
        for (d, zd) in z.iter_mut().enumerate() {
            *zd = dot(&y[d * r..(d + 1) * r], x);
        }
        cholesky_solve(gram, c, c, z);
        u.copy_from_slice(x);
        for (d, &zd) in z.iter().enumerate() {
            axpy(-zd, &v[d * r..(d + 1) * r], u);
        }
        Some(r - c)
    }
}

/// `x ← (MᵀM)⁻¹ x = x + Fᵀ G⁻¹ F x` on the complement route, from `ft = Fᵀ` (`r × nf`) and
/// the Cholesky factor `g` of `G = I − F Fᵀ`; `t` is a scratch of length at least `nf`.
pub(super) fn complement_inverse(
    ft: &[f64],
    g: &[f64],
    r: usize,
    nf: usize,
    x: &mut [f64],
    t: &mut [f64],
) {
    let ft = &ft[..r * nf];
    let t = &mut t[..nf];
    for (ta, fa) in t.iter_mut().zip(ft.chunks_exact(r)) {
        *ta = dot(fa, x);
    }
    cholesky_solve(&g[..nf * nf], nf, nf, t);
    for (&ta, fa) in t.iter().zip(ft.chunks_exact(r)) {
        axpy(ta, fa, x);
    }
}
