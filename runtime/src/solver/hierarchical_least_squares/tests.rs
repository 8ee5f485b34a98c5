//! Tests of the hierarchical least squares: minimum-norm solutions, priorities, sparse
//! rows, freezing, damping, degenerate levels.

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_matrix(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
}

#[test]
fn single_full_rank_level_is_the_minimum_norm_solution() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (m, nv) = (4, 7);
    let j = random_matrix(&mut rng, m, nv);
    let b: Vec<f64> = (0..m).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut hls = HierarchicalLeastSquares::new(nv, &[m]);
    let mut v = vec![0.0; nv];
    hls.solve(&j, &b, &[false; 7], &RankSettings::default(), &mut v);
    let v = DVector::from_vec(v);
    let b = DVector::from_vec(b);
    assert!((&j * &v - &b).norm() < 1e-12);
    // Minimum norm: v = Jᵀ (J Jᵀ)⁻¹ b.
    let expected = j.transpose() * (&j * j.transpose()).try_inverse().unwrap() * &b;
    assert!((v - expected).norm() < 1e-12);
    assert_eq!(hls.ranks(), &[4]);
}

#[test]
fn lower_level_acts_in_the_null_space_of_the_higher_one() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let nv = 6;
    let j0 = random_matrix(&mut rng, 3, nv);
    let j1 = random_matrix(&mut rng, 5, nv); // over-determined in the remaining 3 dims
    let b0 = DVector::from_fn(3, |_, _| rng.random_range(-1.0..1.0));
    let b1 = DVector::from_fn(5, |_, _| rng.random_range(-1.0..1.0));
    let mut j = DMatrix::zeros(8, nv);
    j.rows_mut(0, 3).copy_from(&j0);
    j.rows_mut(3, 5).copy_from(&j1);
    let mut b = DVector::zeros(8);
    b.rows_mut(0, 3).copy_from(&b0);
    b.rows_mut(3, 5).copy_from(&b1);
    let mut hls = HierarchicalLeastSquares::new(nv, &[3, 5]);
    let mut v = vec![0.0; nv];
    hls.solve(
        &j,
        b.as_slice(),
        &[false; 6],
        &RankSettings::default(),
        &mut v,
    );
    let v = DVector::from_vec(v);
    assert!((&j0 * &v - &b0).norm() < 1e-12, "level 0 exact");
    // Reference: null-space basis of J0 from its SVD; least squares of J1 in it.
    let svd = j0.clone().svd(true, true);
    let vt = svd.v_t.unwrap();
    let v0 = j0.transpose() * (&j0 * j0.transpose()).try_inverse().unwrap() * &b0;
    // Projector onto the null space of J0.
    let p = DMatrix::identity(nv, nv) - vt.transpose() * &vt;
    let a = &j1 * &p;
    let rhs = &b1 - &j1 * &v0;
    let w = a.clone().svd(true, true).solve(&rhs, 1e-12).unwrap();
    let expected = &v0 + &p * &w;
    assert!((&v - &expected).norm() < 1e-10, "{v} vs {expected}");
}

#[test]
fn rows_ending_early_give_the_solution_of_the_reversed_dense_problem() {
    // A balance-like stack: level 0 has rows that end early (feet: the free-flyer and
    // one leg), a full row (CoM) and a duplicated row (rank 5 of 6); level 1 rows end
    // at various coordinates, level 2 is full. Reversing the coordinates makes every
    // row end at the last one (no sparsity to exploit); the minimum-norm hierarchical
    // solution is equivariant under the permutation, so both must agree.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let nv = 14;
    let ends = [
        4, 4, 8, 14, 8, 6, /* level 1 */ 10, 3, 12, /* level 2 */ 14, 14,
    ];
    let mut j = DMatrix::zeros(ends.len(), nv);
    for (r, &e) in ends.iter().enumerate() {
        for c in 0..e {
            j[(r, c)] = rng.random_range(-1.0..1.0);
        }
    }
    let duplicated = j.row(2).clone_owned();
    j.row_mut(4).copy_from(&duplicated);
    let mut b: Vec<f64> = (0..ends.len())
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    b[4] = b[2];
    let levels = [6, 3, 2];
    let solve = |j: &DMatrix<f64>| {
        let mut hls = HierarchicalLeastSquares::new(nv, &levels);
        let mut v = vec![0.0; nv];
        hls.solve(j, &b, &[false; 14], &RankSettings::default(), &mut v);
        (v, hls.ranks().to_vec())
    };
    let (v, ranks) = solve(&j);
    let reversed = DMatrix::from_fn(ends.len(), nv, |r, c| j[(r, nv - 1 - c)]);
    let (w, reversed_ranks) = solve(&reversed);
    assert_eq!(ranks, vec![5, 3, 2]);
    assert_eq!(ranks, reversed_ranks);
    for c in 0..nv {
        assert!((v[c] - w[nv - 1 - c]).abs() < 1e-10, "{v:?} vs {w:?}");
    }
    let v = DVector::from_vec(v);
    let level0 = j.rows(0, 6) * &v - DVector::from_column_slice(&b[..6]);
    assert!(level0.norm() < 1e-12, "{level0}");
}

#[test]
fn a_redundant_sparse_row_is_dropped_without_ending_the_level() {
    // Two copies of a row ending at coordinate 3 (the second off by 1e-14) and two
    // dense rows. The sparse rows are preferred as pivots; the copy's trailing norm then
    // falls below the threshold, but the dense rows still decide the rank: 3 of 4, and
    // the solution is the minimum-norm one of the three independent rows.
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let nv = 8;
    let mut j = DMatrix::zeros(4, nv);
    for c in 0..3 {
        j[(0, c)] = rng.random_range(0.5..1.0);
    }
    let sparse = j.row(0).clone_owned();
    j.row_mut(1).copy_from(&sparse);
    j[(1, 0)] += 1e-14;
    for r in 2..4 {
        for c in 0..nv {
            j[(r, c)] = rng.random_range(-3.0..3.0);
        }
    }
    let b = [0.4, 0.4, -0.7, 1.1];
    let mut hls = HierarchicalLeastSquares::new(nv, &[4]);
    let mut v = vec![0.0; nv];
    hls.solve(&j, &b, &[false; 8], &RankSettings::default(), &mut v);
    assert_eq!(hls.ranks(), &[3]);
    let independent = j.select_rows(&[0, 2, 3]);
    let target = DVector::from_row_slice(&[b[0], b[2], b[3]]);
    let expected = independent.transpose()
        * (&independent * independent.transpose())
            .try_inverse()
            .unwrap()
        * target;
    let v = DVector::from_vec(v);
    assert!((&v - &expected).norm() < 1e-10, "{v} vs {expected}");
}

#[test]
fn a_zero_row_with_a_target_leaves_the_other_rows_exact() {
    // Row 2 is zero (a contact offset inside its polygon) with a nonzero target: it
    // cannot be met and does not change the minimum-norm solution of the others.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let nv = 6;
    let mut j = random_matrix(&mut rng, 4, nv);
    j.row_mut(2).fill(0.0);
    let b = [0.3, -0.5, 2.0, 0.8];
    let mut hls = HierarchicalLeastSquares::new(nv, &[4]);
    let mut v = vec![0.0; nv];
    hls.solve(&j, &b, &[false; 6], &RankSettings::default(), &mut v);
    assert_eq!(hls.ranks(), &[3]);
    let others = j.select_rows(&[0, 1, 3]);
    let target = DVector::from_row_slice(&[b[0], b[1], b[3]]);
    let expected =
        others.transpose() * (&others * others.transpose()).try_inverse().unwrap() * target;
    let v = DVector::from_vec(v);
    assert!((&v - &expected).norm() < 1e-12, "{v} vs {expected}");
}

#[test]
fn freezing_after_a_solve_equals_solving_with_the_coordinates_frozen() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let nv = 9;
    for case in 0..12 {
        let m = 3 + case % 4;
        let mut j = random_matrix(&mut rng, m, nv);
        if case % 3 == 0 {
            // A redundant row: rank m - 1, solved in the least-squares sense.
            let r = j.row(0) * 2.0;
            j.row_mut(m - 1).copy_from(&r);
        }
        let b: Vec<f64> = (0..m).map(|_| rng.random_range(-1.0..1.0)).collect();
        let indices: Vec<usize> = match case % 3 {
            0 => vec![2],
            1 => vec![0, 5],
            _ => vec![1, 4, 8],
        };
        let mut frozen = [false; 9];
        indices.iter().for_each(|&i| frozen[i] = true);
        let mut hls = HierarchicalLeastSquares::new(nv, &[m]);
        let mut expected = vec![0.0; nv];
        let settings = RankSettings::default();
        hls.solve(&j, &b, &frozen, &settings, &mut expected);
        let mut v = vec![0.0; nv];
        hls.solve(&j, &b, &[false; 9], &settings, &mut v);
        assert!(hls.freeze(&indices, &mut v), "case {case}");
        for (x, y) in v.iter().zip(&expected) {
            assert!((x - y).abs() < 1e-10, "case {case}: {v:?} vs {expected:?}");
        }
    }
}

#[test]
fn freezing_that_would_change_the_residual_is_refused() {
    // v = (1, 2, 0) solves x = 1, y = 2 exactly; holding x changes the residual, and with
    // two levels the update does not apply either.
    let j = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let mut hls = HierarchicalLeastSquares::new(3, &[2]);
    let mut v = vec![0.0; 3];
    hls.solve(
        &j,
        &[1.0, 2.0],
        &[false; 3],
        &RankSettings::default(),
        &mut v,
    );
    let before = v.clone();
    assert!(!hls.freeze(&[0], &mut v));
    assert_eq!(v, before);
    assert!(hls.freeze(&[2], &mut v), "z is free: nothing to change");
    assert_eq!(v, before);
    let mut two = HierarchicalLeastSquares::new(3, &[1, 1]);
    two.solve(
        &j,
        &[1.0, 2.0],
        &[false; 3],
        &RankSettings::default(),
        &mut v,
    );
    assert!(!two.freeze(&[2], &mut v));
}

#[test]
fn rank_deficient_level_drops_redundant_rows() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let nv = 5;
    let a = random_matrix(&mut rng, 2, nv);
    // Rows: a0, a1, a0 + a1 (redundant), consistent targets.
    let mut j = DMatrix::zeros(3, nv);
    j.row_mut(0).copy_from(&a.row(0));
    j.row_mut(1).copy_from(&a.row(1));
    let sum = a.row(0) + a.row(1);
    j.row_mut(2).copy_from(&sum);
    let b = [0.3, -0.2, 0.1];
    let mut hls = HierarchicalLeastSquares::new(nv, &[3]);
    let mut v = vec![0.0; nv];
    hls.solve(&j, &b, &[false; 5], &RankSettings::default(), &mut v);
    assert_eq!(hls.ranks(), &[2]);
    let r = &j * DVector::from_vec(v) - DVector::from_row_slice(&b);
    assert!(r.norm() < 1e-12);
}

#[test]
fn frozen_coordinates_stay_at_zero() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let nv = 6;
    let j = random_matrix(&mut rng, 3, nv);
    let b = [1.0, 2.0, -1.0];
    let frozen = [false, true, false, false, true, false];
    let mut hls = HierarchicalLeastSquares::new(nv, &[3]);
    let mut v = vec![0.0; nv];
    hls.solve(&j, &b, &frozen, &RankSettings::default(), &mut v);
    assert_eq!(v[1], 0.0);
    assert_eq!(v[4], 0.0);
    let r = &j * DVector::from_vec(v) - DVector::from_row_slice(&b);
    assert!(r.norm() < 1e-12);
}

#[test]
fn conflicting_rows_give_the_minimum_norm_least_squares_solution() {
    // Level 0: rows a0, a1, a0 + a1, a0 - 2 a1 with inconsistent targets (rank 2 of 4,
    // two extra equations); level 1: two random rows. Reference, by SVD pseudo-inverses:
    // v0 = J0⁺ b0, then v = v0 + (J1 N0)⁺ (b1 - J1 v0) with N0 = I - J0⁺ J0.
    for seed in 0..5 {
        let mut rng = ChaCha8Rng::seed_from_u64(40 + seed);
        let nv = 7;
        let a = random_matrix(&mut rng, 2, nv);
        let mut j0 = DMatrix::zeros(4, nv);
        j0.row_mut(0).copy_from(&a.row(0));
        j0.row_mut(1).copy_from(&a.row(1));
        j0.row_mut(2).copy_from(&(a.row(0) + a.row(1)));
        j0.row_mut(3).copy_from(&(a.row(0) - a.row(1) * 2.0));
        let j1 = random_matrix(&mut rng, 2, nv);
        let b0 = DVector::from_fn(4, |_, _| rng.random_range(-1.0..1.0));
        let b1 = DVector::from_fn(2, |_, _| rng.random_range(-1.0..1.0));
        let pinv = |m: &DMatrix<f64>| m.clone().pseudo_inverse(1e-12).unwrap();
        let v0 = pinv(&j0) * &b0;
        let n0 = DMatrix::identity(nv, nv) - pinv(&j0) * &j0;
        let expected = &v0 + pinv(&(&j1 * &n0)) * (&b1 - &j1 * &v0);

        let mut stacked = DMatrix::zeros(6, nv);
        stacked.rows_mut(0, 4).copy_from(&j0);
        stacked.rows_mut(4, 2).copy_from(&j1);
        let target: Vec<f64> = b0.iter().chain(b1.iter()).copied().collect();
        let mut hls = HierarchicalLeastSquares::new(nv, &[4, 2]);
        let mut v = vec![0.0; nv];
        hls.solve(
            &stacked,
            &target,
            &[false; 7],
            &RankSettings::default(),
            &mut v,
        );
        assert_eq!(hls.ranks(), &[2, 2]);
        let err = (DVector::from_vec(v) - &expected).amax();
        assert!(err < 1e-10, "seed {seed}: differs by {err:e}");
    }
}

#[test]
fn the_transposed_input_gives_the_same_solution_bit_for_bit() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let nv = 8;
    let j = random_matrix(&mut rng, 5, nv);
    let b = [0.3, -0.2, 0.1, 0.7, -0.4];
    let mut frozen = [false; 8];
    frozen[2] = true;
    let mut hls = HierarchicalLeastSquares::new(nv, &[3, 2]);
    let (mut v, mut w) = (vec![0.0; nv], vec![0.0; nv]);
    hls.solve(&j, &b, &frozen, &RankSettings::default(), &mut v);
    let jt = j.transpose();
    hls.solve_transposed(jt.as_slice(), &b, &frozen, &RankSettings::default(), &mut w);
    assert!(v.iter().zip(&w).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(v[2].abs() < 1e-12, "{}", v[2]);
}

#[test]
fn damping_shrinks_the_step_toward_the_exact_one() {
    let j = DMatrix::from_row_slice(1, 2, &[1e-3, 0.0]);
    let b = [1.0];
    let mut hls = HierarchicalLeastSquares::new(2, &[1]);
    let mut v = vec![0.0; 2];
    let exact = RankSettings::default();
    hls.solve(&j, &b, &[false; 2], &exact, &mut v);
    assert!((v[0] - 1e3).abs() < 1e-9);
    let damped = RankSettings {
        damping: 1e-6,
        ..exact
    };
    hls.solve(&j, &b, &[false; 2], &damped, &mut v);
    // v = a b / (a² + λ) = 1e-3 / 2e-6 = 500.
    assert!((v[0] - 500.0).abs() < 1e-6, "{}", v[0]);
}

#[test]
fn empty_and_zero_levels_are_skipped() {
    let j = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 0.0, 0.0, 2.0, 0.0]);
    let b = [1.0, 1.0, 4.0];
    let mut hls = HierarchicalLeastSquares::new(2, &[0, 2, 1]);
    let mut v = vec![0.0; 2];
    hls.solve(&j, &b, &[false; 2], &RankSettings::default(), &mut v);
    assert_eq!(hls.ranks(), &[0, 0, 1]);
    assert!((v[0] - 2.0).abs() < 1e-15 && v[1] == 0.0);
}
