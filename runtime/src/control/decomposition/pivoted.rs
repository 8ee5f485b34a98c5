//! The pivoted route (steps 1 and 2 of the module documentation): Householder QR of `Mᵀ`
//! with column pivoting, its triangular core, and the fast-path test on the core's
//! inverse; and the tall direct route, a plain QR of a tall `M` kept only on the fast path.

use super::{undamped_full_rank, LevelDecomposition, Route, Routes};
use crate::control::StackSolverSettings;
use crate::math::dense::{axpy, dot, householder_qr, transpose};

impl LevelDecomposition {
    /// Steps 1–3 of the module documentation: the pivoted QR, its core, then the fast path
    /// when `routes` allows it and it applies, the Jacobi SVD otherwise.
    pub(super) fn factor_pivoted(&mut self, settings: &StackSolverSettings, routes: Routes) {
        let (r, m, p) = (self.r, self.m, self.p);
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
        let c = &mut self.c[..p * p];
        if m > r {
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
        if routes.allow_fast() && self.try_fast_path(settings) {
            self.route = Route::PivotedFast;
            self.rank = p;
            self.sweeps = 0;
            self.identity_w();
        } else {
            self.route = Route::PivotedJacobi;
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
    pub(super) fn try_tall_direct(&mut self, settings: &StackSolverSettings) -> bool {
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
        if !self.try_fast_path(settings) {
            return false;
        }
        self.route = Route::TallDirect;
        self.rank = p;
        self.sweeps = 0;
        self.tau[..p].fill(0.0);
        self.vend[..p].fill(r);
        for (j, pj) in self.perm[..m].iter_mut().enumerate() {
            *pj = j;
        }
        self.identity_w();
        true
    }

    /// Inverts the triangular core and checks the fast-path condition.
    pub(super) fn try_fast_path(&mut self, settings: &StackSolverSettings) -> bool {
        let p = self.p;
        if p == 0 {
            return false;
        }
        let c = &self.c[..p * p];
        let tall = self.is_tall();
        let x = &mut self.c_inv[..p * p];
        x.fill(0.0);
        for j in 0..p {
            let col = &mut x[j * p..(j + 1) * p];
            col[j] = 1.0;
            if tall {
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
}
