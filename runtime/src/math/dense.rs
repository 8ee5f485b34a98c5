//! Small dense kernels on column-major slices, used by the hot loops of the control layer
//! and of the projection solver.
//!
//! Conventions: every matrix is a contiguous column-major slice whose leading dimension is its
//! number of rows (element `(i, j)` of an `m × n` matrix is at `i + j * m`). The kernels never
//! allocate: nalgebra's dynamic `gemm` calls into `matrixmultiply`, which allocates a packing
//! buffer on every call, so the tick of a controller uses these instead.
//!
//! Why not faer (measured by `benches/dense_kernels.rs`, same process, same matrices): its
//! in-place column-pivoted QR is 1.3–2.5× slower on the sizes the solvers factorise (6×6 to
//! 40×40, e.g. 38×15: 8.7 µs here, 14.1 µs faer), being tuned for blocked large matrices;
//! its Cholesky is 2× slower at n = 6, level at n = 15 and faster only at n = 40 (14.3 against
//! 8.6 µs), a size no Gram matrix of the solvers reaches (they are at most a level's rank,
//! ≤ 15, or the clamped and complement directions, ≤ 6). The pivot rules here are also the
//! solvers' own (a norm pivot with LAPACK's downdate safeguard; a fail-or-floor Cholesky).

/// Dot product of two slices of equal length.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    // Four accumulators let the compiler vectorise the loop; exact chunks remove the bounds
    // checks. Summation order: lane k of every chunk into acc[k], then
    // (acc[0] + acc[1]) + (acc[2] + acc[3]), then the remainder in order.
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let ca = a.chunks_exact(4);
    let cb = b.chunks_exact(4);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        acc[0] += x[0] * y[0];
        acc[1] += x[1] * y[1];
        acc[2] += x[2] * y[2];
        acc[3] += x[3] * y[3];
    }
    let mut sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        sum += x * y;
    }
    sum
}

/// The four dot products `dot(a, b[k])` (all slices of equal length), each with exactly the
/// summation order of [`dot`], so bit-identical to four calls; the four reductions are
/// interleaved, so that their additions do not wait on one another.
#[inline]
pub(crate) fn dot4(a: &[f64], b: [&[f64]; 4]) -> [f64; 4] {
    let n = a.len();
    let b = [&b[0][..n], &b[1][..n], &b[2][..n], &b[3][..n]];
    let mut acc = [[0.0; 4]; 4];
    let chunks = a
        .chunks_exact(4)
        .zip(b[0].chunks_exact(4))
        .zip(b[1].chunks_exact(4))
        .zip(b[2].chunks_exact(4))
        .zip(b[3].chunks_exact(4));
    for ((((x, y0), y1), y2), y3) in chunks {
        for (acc, y) in acc.iter_mut().zip([y0, y1, y2, y3]) {
            acc[0] += x[0] * y[0];
            acc[1] += x[1] * y[1];
            acc[2] += x[2] * y[2];
            acc[3] += x[3] * y[3];
        }
    }
    let tail = n - n % 4;
    let mut out = [0.0; 4];
    for ((o, acc), y) in out.iter_mut().zip(&acc).zip(b) {
        let mut sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
        for (x, y) in a[tail..].iter().zip(&y[tail..]) {
            sum += x * y;
        }
        *o = sum;
    }
    out
}

/// Applies the Householder reflector `I − τ w wᵀ`, `w = [1; u]`, to `x` (`u.len() + 1`
/// entries): `x ← x − τ (x₀ + u·x₁..) w`.
#[inline]
pub(crate) fn reflect(u: &[f64], tau: f64, x: &mut [f64]) {
    let f = tau * (x[0] + dot(u, &x[1..]));
    x[0] -= f;
    axpy(-f, u, &mut x[1..]);
}

/// [`reflect`] applied to four vectors, bit-identical to four calls; the four reductions
/// share the loads of `u` and are interleaved (by [`dot4`]).
#[inline]
pub(crate) fn reflect4(u: &[f64], tau: f64, x: [&mut [f64]; 4]) {
    let [x0, x1, x2, x3] = x;
    let d = dot4(u, [&x0[1..], &x1[1..], &x2[1..], &x3[1..]]);
    for (x, dk) in [x0, x1, x2, x3].into_iter().zip(d) {
        let f = tau * (x[0] + dk);
        x[0] -= f;
        axpy(-f, u, &mut x[1..]);
    }
}

/// `y += alpha * x`.
#[inline]
pub(crate) fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    debug_assert_eq!(x.len(), y.len());
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// `c (m × n) = a (m × k) * b (k × n)`.
pub(crate) fn gemm_nn(c: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, n: usize) {
    debug_assert!(c.len() >= m * n && a.len() >= m * k && b.len() >= k * n);
    for j in 0..n {
        let cj = &mut c[j * m..(j + 1) * m];
        cj.fill(0.0);
        for p in 0..k {
            let bpj = b[p + j * k];
            if bpj != 0.0 {
                axpy(bpj, &a[p * m..(p + 1) * m], cj);
            }
        }
    }
}

/// `y (m) = a (m × n) * x (n)`.
pub(crate) fn gemv_n(y: &mut [f64], a: &[f64], x: &[f64], m: usize, n: usize) {
    let y = &mut y[..m];
    y.fill(0.0);
    for (j, &xj) in x[..n].iter().enumerate() {
        if xj != 0.0 {
            axpy(xj, &a[j * m..(j + 1) * m], y);
        }
    }
}

/// `y += a (m × n) * x (n)`.
pub(crate) fn gemv_n_acc(y: &mut [f64], a: &[f64], x: &[f64], m: usize, n: usize) {
    let y = &mut y[..m];
    for (j, &xj) in x[..n].iter().enumerate() {
        if xj != 0.0 {
            axpy(xj, &a[j * m..(j + 1) * m], y);
        }
    }
}

/// Transposes `a` (m × n) into `t` (n × m).
pub(crate) fn transpose(t: &mut [f64], a: &[f64], m: usize, n: usize) {
    if m == 0 || n == 0 {
        return;
    }
    // Row i of `a` (stride m) is column i of `t` (contiguous).
    for (i, column) in t[..m * n].chunks_exact_mut(n).enumerate() {
        for (x, y) in column.iter_mut().zip(a[i..].iter().step_by(m)) {
            *x = *y;
        }
    }
}

/// `‖T⁻¹‖_F²` of the upper triangle `T` of an `n × n` block with leading dimension `ld`
/// (infinite or NaN when `T` is singular); `x` is a scratch of length `n`.
pub(crate) fn upper_inverse_frobenius2(t: &[f64], n: usize, ld: usize, x: &mut [f64]) -> f64 {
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
pub(crate) fn lower_inverse_frobenius2(l: &[f64], n: usize, x: &mut [f64]) -> f64 {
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

/// What [`cholesky`] does with a pivot that is not positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Definite {
    /// Stop and report failure: the matrix must be numerically positive definite.
    Fail,
    /// Take the smallest positive number instead (a semi-definite Gram matrix whose
    /// dependent rows were already removed): never fails.
    Floor,
}

/// In-place Cholesky factorisation `A = L Lᵀ` of the symmetric `n × n` leading block of a
/// column-major matrix with leading dimension `ld` (only its lower triangle is read; `L`
/// replaces it). Returns `false` when a pivot is not positive and `mode` is
/// [`Definite::Fail`].
pub fn cholesky(a: &mut [f64], n: usize, ld: usize, mode: Definite) -> bool {
    for j in 0..n {
        let mut d = a[j + j * ld];
        for k in 0..j {
            d -= a[j + k * ld] * a[j + k * ld];
        }
        let d = match mode {
            Definite::Floor => d.max(f64::MIN_POSITIVE),
            Definite::Fail if d.is_nan() || d <= 0.0 => return false,
            Definite::Fail => d,
        };
        let d = d.sqrt();
        a[j + j * ld] = d;
        for i in (j + 1)..n {
            let mut v = a[i + j * ld];
            for k in 0..j {
                v -= a[i + k * ld] * a[j + k * ld];
            }
            a[i + j * ld] = v / d;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place, `L` from [`cholesky`] (leading dimension `ld`).
pub fn cholesky_solve(l: &[f64], n: usize, ld: usize, b: &mut [f64]) {
    for k in 0..n {
        let mut v = b[k];
        for i in 0..k {
            v -= l[k + i * ld] * b[i];
        }
        b[k] = v / l[k + k * ld];
    }
    for k in (0..n).rev() {
        let mut v = b[k];
        for i in (k + 1)..n {
            v -= l[i + k * ld] * b[i];
        }
        b[k] = v / l[k + k * ld];
    }
}

/// Relative size under which a downdated squared column norm is recomputed (`√ε`).
const NORM_RECOMPUTE: f64 = 1.5e-8;

/// In-place Householder QR of `a` (`rows × cols`, column-major), with column pivoting when
/// `pivot` gives the permutation (initialised by the caller) and a norm scratch of length
/// `2 cols`. On return `R`
/// is on and above the diagonal, the reflector vectors (implicit leading 1) below it, and
/// `tau` holds `min(rows, cols)` reflector coefficients (`H = I − τ v vᵀ`).
pub fn householder_qr(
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
        tau[j] = householder_step(a, rows, cols, j, rows);
    }
}

/// In-place Householder QR of `a` (`rows × cols`, column-major, no pivoting) whose column `j`
/// is zero below row `ends[j]` once the reflectors `0..j` are applied (`ends` nondecreasing,
/// `j < ends[j] ≤ rows`, for the `min(rows, cols)` reflectors): reflector `j` is computed and
/// applied on the rows `j..ends[j]` only. Output as [`householder_qr`]; the reflector vectors
/// are zero below `ends[j]`.
pub(crate) fn householder_qr_profile(
    a: &mut [f64],
    rows: usize,
    cols: usize,
    tau: &mut [f64],
    ends: &[usize],
) {
    for j in 0..rows.min(cols) {
        tau[j] = householder_step(a, rows, cols, j, ends[j]);
    }
}

/// Step `j` of a Householder QR on the rows `j..end` of `a` (`rows × cols`): the reflector
/// that zeroes column `j` below its diagonal (its vector stored there, implicit leading 1,
/// `R[j, j]` on the diagonal), applied to the columns after `j`. Returns its `τ` (0 when the
/// column is already zero below the diagonal).
#[inline]
fn householder_step(a: &mut [f64], rows: usize, cols: usize, j: usize, end: usize) -> f64 {
    let alpha = a[j + j * rows];
    let tail_norm2 = {
        let tail = &a[j * rows + j + 1..j * rows + end];
        dot(tail, tail)
    };
    if tail_norm2 == 0.0 {
        return 0.0;
    }
    let norm = (alpha * alpha + tail_norm2).sqrt();
    let beta = if alpha >= 0.0 { -norm } else { norm };
    let tau = (beta - alpha) / beta;
    let scale = 1.0 / (alpha - beta);
    for x in &mut a[j * rows + j + 1..j * rows + end] {
        *x *= scale;
    }
    a[j + j * rows] = beta;
    let (head, rest) = a.split_at_mut((j + 1) * rows);
    let v = &head[j * rows + j + 1..j * rows + end];
    for col in rest[..(cols - j - 1) * rows].chunks_exact_mut(rows) {
        let col = &mut col[j..end];
        let wv = tau * (col[0] + dot(v, &col[1..]));
        col[0] -= wv;
        axpy(-wv, v, &mut col[1..]);
    }
    tau
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_match_nalgebra() {
        let a = nalgebra::DMatrix::from_fn(3, 5, |i, j| (i * 7 + j * 3) as f64 * 0.1 - 0.4);
        let b = nalgebra::DMatrix::from_fn(5, 2, |i, j| (i + 2 * j) as f64 * 0.3 - 0.5);
        let mut c = vec![0.0; 6];
        gemm_nn(&mut c, a.as_slice(), b.as_slice(), 3, 5, 2);
        let expected = &a * &b;
        for (x, y) in c.iter().zip(expected.as_slice()) {
            assert!((x - y).abs() < 1e-14);
        }
        let at = a.transpose();
        let mut t = vec![0.0; 15];
        transpose(&mut t, a.as_slice(), 3, 5);
        assert_eq!(&t[..], at.as_slice());
        let x = nalgebra::DVector::from_fn(5, |i, _| i as f64 - 1.5);
        let mut y = vec![0.0; 3];
        gemv_n(&mut y, a.as_slice(), x.as_slice(), 3, 5);
        let ey = &a * &x;
        for (p, q) in y.iter().zip(ey.as_slice()) {
            assert!((p - q).abs() < 1e-14);
        }
    }

    #[test]
    fn a_reflection_keeps_the_norm_and_undoes_itself() {
        // w = [1; u], tau = 2 / |w|^2: I - tau w w^T is an orthogonal involution that maps w
        // to -w.
        let u = [0.3, -1.2, 0.7, 0.05, 2.0];
        let tau = 2.0 / (1.0 + dot(&u, &u));
        let x0 = [0.4, 1.1, -0.6, 0.25, -2.0, 0.9];
        let mut x = x0;
        reflect(&u, tau, &mut x);
        assert!((dot(&x, &x) - dot(&x0, &x0)).abs() < 1e-13);
        reflect(&u, tau, &mut x);
        for (a, b) in x.iter().zip(&x0) {
            assert!((a - b).abs() < 1e-14);
        }
        let mut w = [1.0, 0.3, -1.2, 0.7, 0.05, 2.0];
        reflect(&u, tau, &mut w);
        assert!((w[0] + 1.0).abs() < 1e-14 && (w[5] + 2.0).abs() < 1e-14);
    }

    #[test]
    fn reflect4_is_four_reflections_bit_for_bit() {
        for n in 1..11 {
            let col = |k: usize| -> Vec<f64> {
                (0..n)
                    .map(|i| ((i * 11 + k * 5) as f64 * 0.41).cos())
                    .collect()
            };
            let u = col(7)[1..].to_vec();
            let tau = 2.0 / (1.0 + dot(&u, &u));
            let mut one: Vec<Vec<f64>> = (0..4).map(col).collect();
            let mut four = one.clone();
            for x in &mut one {
                reflect(&u, tau, x);
            }
            let [a, b, c, d] = &mut four[..] else {
                unreachable!()
            };
            reflect4(&u, tau, [a, b, c, d]);
            for (x, y) in one.iter().flatten().zip(four.iter().flatten()) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
        }
    }

    #[test]
    fn dot4_is_four_dots_bit_for_bit() {
        for n in 0..11 {
            let col = |k: usize| -> Vec<f64> {
                (0..n)
                    .map(|i| ((i * 13 + k * 7) as f64 * 0.37).sin())
                    .collect()
            };
            let a = col(9);
            let b: Vec<Vec<f64>> = (0..4).map(col).collect();
            let d = dot4(&a, [&b[0], &b[1], &b[2], &b[3]]);
            for k in 0..4 {
                assert_eq!(d[k].to_bits(), dot(&a, &b[k]).to_bits());
            }
        }
    }
}
