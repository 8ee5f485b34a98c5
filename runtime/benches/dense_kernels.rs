//! The dense kernels of `math::dense` against faer 0.24 on the sizes the solvers factorise:
//! a pivoted Householder QR of `Mᵀ` (`r × m`, `r` ≤ 38 for Talos: balance 15 rows, a grasp
//! 6, the posture 32) and a Cholesky factorisation of a Gram matrix (`n` = 6 to 40).
//! Each pair of figures runs in the same process on the same (seeded) matrices, so their
//! ratio is what decides: faer is adopted where it is at least as fast.

use std::hint::black_box;

use agimus_runtime::math::dense::{cholesky, householder_qr, Definite};
use criterion::{criterion_group, criterion_main, Criterion};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor as llt;
use faer::linalg::qr::col_pivoting::factor as colpiv;
use faer::prelude::default;
use faer::{MatMut, Par};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random(rows: usize, cols: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..rows * cols)
        .map(|_| rng.random_range(-1.0..1.0))
        .collect()
}

/// `AᵀA + I` of a random `2n × n` `A`: symmetric positive definite, column-major.
fn gram(n: usize, seed: u64) -> Vec<f64> {
    let a = random(2 * n, n, seed);
    let mut g = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let s: f64 = (0..2 * n)
                .map(|k| a[k + i * 2 * n] * a[k + j * 2 * n])
                .sum();
            g[i + j * n] = s + if i == j { 1.0 } else { 0.0 };
        }
    }
    g
}

fn bench_qr(c: &mut Criterion) {
    let mut group = c.benchmark_group("dense/pivoted_qr");
    for (rows, cols) in [(6, 6), (38, 6), (38, 15), (32, 32), (40, 40)] {
        let input = random(rows, cols, 7);
        let p = rows.min(cols);
        let mut a = input.clone();
        let (mut tau, mut perm, mut norms) = (vec![0.0; p], vec![0; cols], vec![0.0; 2 * cols]);
        group.bench_function(format!("agimus_{rows}x{cols}"), |b| {
            b.iter(|| {
                a.copy_from_slice(&input);
                for (j, pj) in perm.iter_mut().enumerate() {
                    *pj = j;
                }
                householder_qr(&mut a, rows, cols, &mut tau, Some((&mut perm, &mut norms)));
                black_box(&a);
            })
        });
        let block =
            faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(rows, cols);
        let mut coeff = vec![0.0; block * p];
        let (mut col_perm, mut col_perm_inv) = (vec![0usize; cols], vec![0usize; cols]);
        let mut buffer = MemBuffer::new(colpiv::qr_in_place_scratch::<usize, f64>(
            rows,
            cols,
            block,
            Par::Seq,
            default(),
        ));
        let mut fa = input.clone();
        group.bench_function(format!("faer_{rows}x{cols}"), |b| {
            b.iter(|| {
                fa.copy_from_slice(&input);
                let a = MatMut::from_column_major_slice_mut(&mut fa, rows, cols);
                let h = MatMut::from_column_major_slice_mut(&mut coeff, block, p);
                let (info, _) = colpiv::qr_in_place(
                    a,
                    h,
                    &mut col_perm,
                    &mut col_perm_inv,
                    Par::Seq,
                    MemStack::new(&mut buffer),
                    default(),
                );
                black_box(info.transposition_count);
            })
        });
    }
    group.finish();
}

fn bench_cholesky(c: &mut Criterion) {
    let mut group = c.benchmark_group("dense/cholesky");
    for n in [6, 15, 40] {
        let input = gram(n, 11);
        let mut a = input.clone();
        group.bench_function(format!("agimus_{n}"), |b| {
            b.iter(|| {
                a.copy_from_slice(&input);
                black_box(cholesky(&mut a, n, n, Definite::Fail));
            })
        });
        let mut buffer = MemBuffer::new(llt::cholesky_in_place_scratch::<f64>(
            n,
            Par::Seq,
            default(),
        ));
        let mut fa = input.clone();
        group.bench_function(format!("faer_{n}"), |b| {
            b.iter(|| {
                fa.copy_from_slice(&input);
                let m = MatMut::from_column_major_slice_mut(&mut fa, n, n);
                let r = llt::cholesky_in_place(
                    m,
                    default(),
                    Par::Seq,
                    MemStack::new(&mut buffer),
                    default(),
                );
                black_box(r.is_ok());
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_qr, bench_cholesky);
criterion_main!(benches);
