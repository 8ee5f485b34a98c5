//! Tests of the decomposition: each route against the pivoted one, singular values against
//! nalgebra's SVD, pseudo-inverse and null basis of rank-deficient matrices.

use super::*;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random(rng: &mut ChaCha8Rng, m: usize, n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(m, n, |_, _| rng.random_range(-1.0..1.0))
}

fn decompose_with(mat: &DMatrix<f64>, s: &StackSolverSettings, fast: bool) -> LevelDecomposition {
    let (m, r) = mat.shape();
    let mut d = LevelDecomposition::new(m, r);
    d.transposed_input(m, r)
        .copy_from_slice(mat.transpose().as_slice());
    d.factor_by(s, if fast { Routes::All } else { Routes::Jacobi });
    d
}

fn decompose(mat: &DMatrix<f64>, s: &StackSolverSettings) -> LevelDecomposition {
    decompose_with(mat, s, true)
}

#[test]
fn fast_path_equals_jacobi_path() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for &(m, r) in &[(3, 7), (6, 6), (9, 4), (1, 5), (5, 1), (15, 38), (32, 16)] {
        let mat = random(&mut rng, m, r);
        for s in [
            StackSolverSettings::undamped(),
            StackSolverSettings::default(),
        ] {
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
    let s = StackSolverSettings::default();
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
        pivoted.factor_by(&s, Routes::Pivoted);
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
            let kd =
                direct.constrained_solve(y.as_slice(), yc.as_slice(), 2, &s, &mut scratch, &mut cd);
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
    let s = StackSolverSettings::default();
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
        pivoted.factor_by(&s, Routes::Pivoted);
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
            let ka = route.constrained_solve(y.as_slice(), yc.as_slice(), 2, &s, &mut cs, &mut ca);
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
    s: &StackSolverSettings,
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
        d.factor_by(s, Routes::Pivoted);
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
    let s = StackSolverSettings::default();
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
                let ka =
                    route.constrained_solve(y.as_slice(), yc.as_slice(), c, &s, &mut cs, &mut ca);
                let kb = qr.constrained_solve(y.as_slice(), yc.as_slice(), c, &s, &mut cs, &mut cb);
                assert_eq!(ka, kb, "{n} {r} {m}");
                if !ok {
                    continue;
                }
                assert_eq!(ka, Some(r - c));
                // Against Z (M Z)⁺ y, Z an orthonormal basis of {u : Ycᵀ u = 0}.
                let full = DMatrix::from_fn(r, r, |i, j| if j < c { yc[(i, j)] } else { 0.0 })
                    + DMatrix::from_fn(r, r, |i, j| if j >= c { random_entry(i, j) } else { 0.0 });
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
        let d = decompose_with(&mat, &StackSolverSettings::undamped(), false);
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
    let s = StackSolverSettings::undamped();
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
