//! One control tick of the hierarchical solvers: the Talos SoT_6 stack of the Agimus paper
//! (balance: CoM 3 + two feet 6 + 6; right-hand grasp 6; left gripper 1; posture 32; nv 38)
//! and a UR5 stack (end-effector pose 6; posture 6; nv 6), each with the null-space-basis
//! formulation (eq. 5) and the projector baseline (eq. 2).
//!
//! Three kinds of figures: the solvers on random (seeded) Jacobians of the stacks' sizes; the
//! solvers on the real Jacobians of the models (examples/talos-box-flip, ur5-pick-place) at
//! their nominal configurations; and a full controller tick on the real model (kinematics,
//! Jacobians, references from the planned path, joint-limit bounds, solve).

#[path = "../tests/control_fixture.rs"]
mod fixture;

use agimus_runtime::control::{
    Controller, ControllerSettings, ExplicitNullSpaceSolver, HierarchicalSolver, PostureTask,
    ReferenceSource, References, RelativePoseTask, StackProblem, StackSolverSettings, Task,
};
use agimus_runtime::model::{Data, Model};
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
    bench_problem(c, name, &random_problem(dims, nv, 6));
}

fn bench_problem(c: &mut Criterion, name: &str, problem: &StackProblem) {
    let dims: Vec<usize> = problem.levels.iter().map(|l| l.dim()).collect();
    let dims = &dims[..];
    let nv = problem.bounds.lower.len();
    let mut qdot = DVector::zeros(nv);
    let mut hierarchical = HierarchicalSolver::new(dims, nv, StackSolverSettings::default());
    let mut projector = ExplicitNullSpaceSolver::new(dims, nv, StackSolverSettings::default());
    let mut group = c.benchmark_group(name);
    let _ = group.bench_function("null_space_basis_eq5", |b| {
        b.iter(|| {
            let _ = hierarchical.solve(black_box(problem), &mut qdot);
        })
    });
    let _ = group.bench_function("projector_eq2", |b| {
        b.iter(|| {
            let _ = projector.solve(black_box(problem), &mut qdot);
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

/// The stack problem of a controller's tasks at `q` (references from `q_ref`), as the
/// controller would hand it to its solver.
fn problem_of(controller: &Controller, model: &Model, q: &[f64]) -> StackProblem {
    let dims: Vec<usize> = controller
        .levels()
        .iter()
        .map(|l| l.iter().map(|t| t.task.dim()).sum())
        .collect();
    let mut p = StackProblem::new(&dims, model.nv());
    let mut data = Data::new(model);
    for (level, out) in controller.levels().iter().zip(p.levels.iter_mut()) {
        let mut row = 0;
        for t in level {
            let mut task = t.task.clone();
            let (e, j, ff) = task.evaluate_owned(model, &mut data, q);
            let dim = task.dim();
            out.jacobian.rows_mut(row, dim).copy_from(&j);
            out.desired
                .rows_mut(row, dim)
                .copy_from(&(-t.gain_per_s * e + ff));
            row += dim;
        }
    }
    p
}

fn run_ticks(
    c: &mut Criterion,
    name: &str,
    model: &Model,
    mut controller: Controller,
    q0: Vec<f64>,
) {
    let nv = model.nv();
    let mut data = Data::new(model);
    let mut qdot = DVector::zeros(nv);
    let zeros = vec![0.0; nv];
    let mut k = 0usize;
    let mut group = c.benchmark_group(name);
    let _ = group.bench_function("controller_tick", |b| {
        b.iter(|| {
            let refs = References {
                configuration: &q0,
                velocity: &zeros,
                path_finished: false,
                contact_forces_n: &[],
            };
            k += 1;
            let _ = controller.step(
                model,
                &mut data,
                &q0,
                k as f64 * 1e-3,
                &refs,
                1e-3,
                &mut qdot,
            );
        })
    });
    group.finish();
}

fn talos_model(c: &mut Criterion) {
    let model = fixture::talos();
    let q0 = fixture::talos_half_sitting(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let q = fixture::perturbed(&model, &q0, &mut rng, 0.05);
    let controller = fixture::talos_sot6(&model, ControllerSettings::default());
    let mut primed = controller.clone();
    let mut data = Data::new(&model);
    primed
        .start(&model, &mut data, &q0, 0.0, &vec![0.0; model.nv()])
        .unwrap();
    bench_problem(c, "talos_sot6_model", &problem_of(&primed, &model, &q));
    run_ticks(c, "talos_sot6_model", &model, controller, q);
}

fn ur5_model(c: &mut Criterion) {
    let model = fixture::ur5();
    let q0 = fixture::ur5_nominal(&model);
    let nv = model.nv();
    let g = model.frame_id("ur5/gripper").unwrap();
    let pose = fixture::stack_task(
        "pose",
        Task::RelativePose(RelativePoseTask::new(g, None, [true; 6], nv)),
        5.0,
        ReferenceSource::PlannedPath,
    );
    let posture = fixture::stack_task(
        "posture",
        Task::Posture(PostureTask::new(
            &model,
            &fixture::actuated_joints(&model, "ur5"),
        )),
        1.0,
        ReferenceSource::PlannedPath,
    );
    let controller = Controller::new(
        "ur5",
        vec![vec![pose], vec![posture]],
        vec![],
        vec![],
        vec![],
        &model,
        ControllerSettings::default(),
    )
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let q = fixture::perturbed(&model, &q0, &mut rng, 0.05);
    bench_problem(c, "ur5_model", &problem_of(&controller, &model, &q));
    run_ticks(c, "ur5_model", &model, controller, q);
}

criterion_group!(benches, talos_sot6, ur5, talos_model, ur5_model);
criterion_main!(benches);
