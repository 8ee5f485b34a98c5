//! The Jacobi route (step 3 of the module documentation): one-sided (Hestenes) Jacobi SVD
//! of the pivoted QR's core, near a singularity, then the singular values sorted, the rank
//! cut and the damped inverse gains set.

use super::LevelDecomposition;
use crate::control::StackSolverSettings;
use crate::math::dense::dot;

impl LevelDecomposition {
    pub(super) fn jacobi(&mut self, max_sweeps: usize) {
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

    pub(super) fn sort_and_rank(&mut self, settings: &StackSolverSettings) {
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
