//! [`LevelDecomposition`]: the rank-revealing SVD of one level's matrix `M = J_i K_i`
//! (`m × r`), computed on preallocated buffers, with its damped pseudo-inverse and the
//! orthonormal basis of its null space.
//!
//! Method (no allocation after construction):
//! 1. Householder QR with column pivoting of `A = Mᵀ` (`r × m`): `A Π = Q R`, with
//!    `p = min(m, r)` reflectors; so `M = Π Rᵀ Q₁ᵀ` where `Q₁` holds the first `p` columns of `Q`.
//! 2. One-sided (Hestenes) Jacobi SVD of `B = Rᵀ` (`m × p`): plane rotations accumulated in
//!    `W` (`p × p`) until the columns of `X = B W` are orthogonal; `σ_k = ‖x_k‖`. The pivoted QR
//!    is the preconditioner of Drmač and Veselić: the columns of `Rᵀ` are nearly orthogonal and
//!    the sweeps converge in a few iterations, with high relative accuracy.
//! 3. Hence `M = Σ_k (Π x_k)(Q₁ w_k)ᵀ`: right singular vectors `v_k = Q₁ w_k`, exactly
//!    orthonormal (products of orthogonal factors), and the columns `p..r` of `Q` complete them.
//!
//! The damped pseudo-inverse is `M⁺ y = Σ_{k<rank} Q₁ w_k g(σ_k) (x_kᵀ Πᵀ y)` with
//! `g(σ) = 1/(σ² + μ(σ)²)` ([`super::SolverSettings`]); it never divides by a small `σ_k`, as
//! `x_k` carries the factor `σ_k`. The null space is spanned by `Q₁ w_k` for `k ≥ rank` and the
//! columns `p..r` of `Q`.
//!
//! Conventions: all buffers are column-major with leading dimension equal to the current
//! number of rows.

use super::dense::{axpy, dot, gemm_nn};
use super::SolverSettings;

/// Workspace and result of the decomposition of one level (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct LevelDecomposition {
    max_m: usize,
    max_r: usize,
    m: usize,
    r: usize,
    p: usize,
    rank: usize,
    /// `r × m`: `Mᵀ` on input; after the QR, `R` on and above the diagonal and the Householder
    /// vectors (with an implicit leading 1) below it.
    a: Vec<f64>,
    tau: Vec<f64>,
    perm: Vec<usize>,
    norms: Vec<f64>,
    /// `m × p`: `Rᵀ`, then `X = Rᵀ W`.
    b: Vec<f64>,
    /// `p × p`: accumulated rotations.
    w: Vec<f64>,
    sigma: Vec<f64>,
    gain: Vec<f64>,
    tmp_m: Vec<f64>,
    tmp_p: Vec<f64>,
    sweeps: usize,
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
            a: vec![0.0; max_r * max_m],
            tau: vec![0.0; max_p],
            perm: vec![0; max_m],
            norms: vec![0.0; max_m],
            b: vec![0.0; max_m * max_p],
            w: vec![0.0; max_p * max_p],
            sigma: vec![0.0; max_p],
            gain: vec![0.0; max_p],
            tmp_m: vec![0.0; max_m],
            tmp_p: vec![0.0; max_p],
            sweeps: 0,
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

    /// Singular values of the last factorisation, decreasing (`min(m, r)` of them).
    pub(crate) fn singular_values(&self) -> &[f64] {
        &self.sigma[..self.p]
    }

    /// Jacobi sweeps used by the last factorisation.
    pub(crate) fn sweeps(&self) -> usize {
        self.sweeps
    }

    /// Factorises the matrix written through [`Self::transposed_input`].
    pub(crate) fn factor(&mut self, settings: &SolverSettings) {
        self.pivoted_qr();
        self.jacobi(settings.max_jacobi_sweeps);
        self.sort_and_rank(settings);
    }

    fn pivoted_qr(&mut self) {
        let (r, m, p) = (self.r, self.m, self.p);
        let a = &mut self.a;
        for (j, pj) in self.perm[..m].iter_mut().enumerate() {
            *pj = j;
        }
        for j in 0..p {
            // Pivot: the remaining column of largest norm (recomputed, not downdated, which is
            // exact and cheap at these sizes).
            let mut best = j;
            let mut best_norm = -1.0;
            for c in j..m {
                let col = &a[c * r + j..(c + 1) * r];
                let n2 = dot(col, col);
                self.norms[c] = n2;
                if n2 > best_norm {
                    best_norm = n2;
                    best = c;
                }
            }
            if best != j {
                for i in 0..r {
                    a.swap(i + j * r, i + best * r);
                }
                self.perm.swap(j, best);
            }
            // Householder reflector zeroing A[j+1.., j].
            let alpha = a[j + j * r];
            let tail_norm2 = {
                let tail = &a[j * r + j + 1..(j + 1) * r];
                dot(tail, tail)
            };
            if tail_norm2 == 0.0 {
                self.tau[j] = 0.0;
                continue;
            }
            let norm = (alpha * alpha + tail_norm2).sqrt();
            let beta = if alpha >= 0.0 { -norm } else { norm };
            self.tau[j] = (beta - alpha) / beta;
            let scale = 1.0 / (alpha - beta);
            for x in &mut a[j * r + j + 1..(j + 1) * r] {
                *x *= scale;
            }
            a[j + j * r] = beta;
            let tau = self.tau[j];
            let (head, rest) = a.split_at_mut((j + 1) * r);
            let v = &head[j * r + j + 1..(j + 1) * r];
            for c in (j + 1)..m {
                let col = &mut rest[(c - j - 1) * r + j..(c - j) * r];
                let wv = tau * (col[0] + dot(v, &col[1..]));
                col[0] -= wv;
                axpy(-wv, v, &mut col[1..]);
            }
        }
        // B = Rᵀ (m × p), lower trapezoidal.
        let b = &mut self.b[..m * p];
        b.fill(0.0);
        for i in 0..p {
            for c in i..m {
                b[c + i * m] = a[i + c * r];
            }
        }
    }

    fn jacobi(&mut self, max_sweeps: usize) {
        let (m, p) = (self.m, self.p);
        let b = &mut self.b[..m * p];
        let w = &mut self.w[..p * p];
        w.fill(0.0);
        for k in 0..p {
            w[k + k * p] = 1.0;
        }
        let tol = f64::EPSILON * (m.max(1) as f64);
        self.sweeps = 0;
        for _ in 0..max_sweeps {
            self.sweeps += 1;
            for k in 0..p {
                let col = &b[k * m..(k + 1) * m];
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
                    let (bi, bj) = two_columns(b, m, i, j);
                    let gamma = dot(bi, bj);
                    if gamma.abs() <= tol * (alpha * beta).sqrt() {
                        continue;
                    }
                    rotated = true;
                    let zeta = (beta - alpha) / (2.0 * gamma);
                    let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                    let c = 1.0 / (1.0 + t * t).sqrt();
                    let s = c * t;
                    rotate(bi, bj, c, s);
                    let (wi, wj) = two_columns(w, p, i, j);
                    rotate(wi, wj, c, s);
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
        let (m, p) = (self.m, self.p);
        for k in 0..p {
            let col = &self.b[k * m..(k + 1) * m];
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
                for i in 0..m {
                    self.b.swap(i + k * m, i + best * m);
                }
                for i in 0..p {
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
        for j in 0..m {
            self.tmp_m[j] = y[self.perm[j]];
        }
        // c_k = g_k x_kᵀ Πᵀ y, z = W[:, ..rank] c.
        for k in 0..rank {
            self.tmp_p[k] = self.gain[k] * dot(&self.b[k * m..(k + 1) * m], &self.tmp_m[..m]);
        }
        let u = &mut u[..r];
        u.fill(0.0);
        gemm_nn(
            &mut u[..p],
            &self.w[..p * p],
            &self.tmp_p[..rank],
            p,
            rank,
            1,
        );
        // u = Q [z; 0] = H_0 (H_1 (… H_{p−1} [z; 0])).
        for j in (0..p).rev() {
            self.apply_reflector_to_vector(j, u);
        }
    }

    fn apply_reflector_to_vector(&self, j: usize, x: &mut [f64]) {
        let tau = self.tau[j];
        if tau == 0.0 {
            return;
        }
        let r = self.r;
        let v = &self.a[j * r + j + 1..(j + 1) * r];
        let wv = tau * (x[j] + dot(v, &x[j + 1..r]));
        x[j] -= wv;
        axpy(-wv, v, &mut x[j + 1..r]);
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
            let v = &self.a[j * r + j + 1..(j + 1) * r];
            // tv = T v with v = [0…0, 1, v_tail].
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
                self.apply_reflector_to_vector(j, col);
            }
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(rng: &mut ChaCha8Rng, m: usize, n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(m, n, |_, _| rng.random_range(-1.0..1.0))
    }

    fn decompose(mat: &DMatrix<f64>, s: &SolverSettings) -> LevelDecomposition {
        let (m, r) = mat.shape();
        let mut d = LevelDecomposition::new(m, r);
        d.transposed_input(m, r)
            .copy_from_slice(mat.transpose().as_slice());
        d.factor(s);
        d
    }

    #[test]
    fn singular_values_match_nalgebra() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for &(m, r) in &[(3, 7), (6, 6), (9, 4), (1, 5), (5, 1)] {
            let mat = random(&mut rng, m, r);
            let d = decompose(&mat, &SolverSettings::undamped());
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
