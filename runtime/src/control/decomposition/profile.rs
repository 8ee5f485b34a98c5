//! The profile route: a wide `M` whose rows end in zero columns (stacked foot Jacobians:
//! free-flyer and one leg) is ordered by where its rows end and factorised by a plain QR
//! that works only down to each column's profile, so that the reflectors are exactly zero
//! below it. Kept only on the fast path.

use super::{LevelDecomposition, Route};
use crate::control::StackSolverSettings;
use crate::math::dense::householder_qr_profile;

impl LevelDecomposition {
    /// Wide fast path on sparse input (`m ≤ r`): when the columns of `Mᵀ` (the rows of `M`)
    /// end, below, in rows of zeros, order them by the row where their nonzeros end (that is
    /// `Π`, instead of norm pivoting) and run a plain Householder QR that works only on the
    /// rows down to each column's running profile: the reflectors' vectors are exactly zero
    /// below it (`vend`), so every later application of `Q` skips those rows. The core and
    /// the form are those of the module documentation (`M = Π C Q₁ᵀ`); the route is kept only
    /// when the fast path applies (its bound does not depend on the factorisation). Returns
    /// `false`, with the input restored, otherwise, or when the profile would save less than
    /// a quarter of the rows.
    pub(super) fn try_profile(&mut self, settings: &StackSolverSettings) -> bool {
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
        if !self.try_fast_path(settings) {
            self.a[..r * m].copy_from_slice(&self.a_copy[..r * m]);
            return false;
        }
        self.route = Route::Profile;
        self.rank = p;
        self.sweeps = 0;
        self.identity_w();
        true
    }
}
