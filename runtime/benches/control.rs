//! One control tick of the hierarchical solvers: the Talos SoT_6 stack of the Agimus paper
//! (balance: CoM 3 + two feet 6 + 6; right-hand grasp 6; left gripper 1; posture 32; nv 38)
//! and a UR5 stack (end-effector pose 6; posture 6; nv 6), each with the null-space-basis
//! formulation (eq. 5) and the projector baseline (eq. 2).
//!
//! The Jacobians are random (seeded) matrices of the stack's sizes, which is what the solver
//! sees; the kinematics that produce them are benchmarked separately.

use agimus_runtime::control::{HierarchicalSolver, ProjectorSolver, SolverSettings, StackProblem};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn random_problem(dims: &[usize], nv: usize, seed: u64) -> StackProblem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = StackProblem::new(dims, nv);
    for level in &mut p.levels {
        level.jacobian = DMatrix::from_fn(level.dim(), nv, |_, _| rng.random_range(-1.0..1.0));
        level.desired = DVector::from_fn(level.dim(), |_, _| rng.random_range(-0.1..0.1));
    }
    p
}

fn bench_stack(c: &mut Criterion, name: &str, dims: &[usize], nv: usize) {
    let problem = random_problem(dims, nv, 6);
    let mut qdot = DVector::zeros(nv);
    let mut hierarchical = HierarchicalSolver::new(dims, nv, SolverSettings::default());
    let mut projector = ProjectorSolver::new(dims, nv, SolverSettings::default());
    let mut group = c.benchmark_group(name);
    let _ = group.bench_function("null_space_basis_eq5", |b| {
        b.iter(|| {
            let _ = hierarchical.solve(black_box(&problem), &mut qdot);
        })
    });
    let _ = group.bench_function("projector_eq2", |b| {
        b.iter(|| {
            let _ = projector.solve(black_box(&problem), &mut qdot);
        })
    });
    group.finish();
}

fn talos_sot6(c: &mut Criterion) {
    bench_stack(c, "talos_sot6_random", &[15, 6, 1, 32], 38);
}

fn ur5(c: &mut Criterion) {
    bench_stack(c, "ur5_random", &[6, 6], 6);
}

criterion_group!(benches, talos_sot6, ur5);
criterion_main!(benches);
