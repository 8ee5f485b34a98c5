//! Zero allocation per control tick after warm-up, checked with a counting global allocator
//! (its own test binary, so no other test shares the allocator). Only allocations made by the
//! measuring thread are counted.

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_during;

#[path = "control_fixture.rs"]
mod fixture;

use agimus_runtime::control::{
    ControllerSettings, ExplicitNullSpaceSolver, HierarchicalSolver, References, StackProblem,
    StackSolverSettings,
};
use agimus_runtime::model::Data;
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn solver_ticks_do_not_allocate() {
    // The allocator does count: a Vec allocates.
    assert!(allocations_during(|| drop(std::hint::black_box(vec![1u8; 16]))) >= 1);

    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let nv = 38;
    let dims = [15, 6, 1, 32];
    let mut problem = StackProblem::new(&dims, nv);
    let mut qdot = DVector::zeros(nv);
    let mut hierarchical = HierarchicalSolver::new(&dims, nv, StackSolverSettings::default());
    let mut projector = ExplicitNullSpaceSolver::new(&dims, nv, StackSolverSettings::default());
    let fill = |p: &mut StackProblem, rng: &mut ChaCha8Rng, tight: bool| {
        for level in &mut p.levels {
            for x in level.jacobian.iter_mut() {
                *x = rng.random_range(-1.0..1.0);
            }
            for x in level.desired.iter_mut() {
                *x = rng.random_range(-1.0..1.0);
            }
        }
        for j in 0..nv {
            let b = if tight { 0.05 } else { f64::INFINITY };
            p.bounds.lower[j] = -b;
            p.bounds.upper[j] = b;
        }
    };
    // Warm-up.
    fill(&mut problem, &mut rng, false);
    let _ = hierarchical.solve(&problem, &mut qdot).unwrap();
    let _ = projector.solve(&problem, &mut qdot).unwrap();
    // Ticks: regular, clamped (active bounds) and singular (Jacobi path) problems.
    for tick in 0..200 {
        fill(&mut problem, &mut rng, tick % 3 == 1);
        if tick % 3 == 2 {
            // A rank-deficient first level: rows 3.. repeat rows 0..3.
            let top = problem.levels[0].jacobian.rows(0, 3).into_owned();
            for r in 3..15 {
                let src = top.row(r % 3).into_owned();
                problem.levels[0].jacobian.set_row(r, &src);
            }
        }
        let n = allocations_during(|| {
            let _ = hierarchical.solve(&problem, &mut qdot).unwrap();
            let _ = projector.solve(&problem, &mut qdot).unwrap();
        });
        assert_eq!(n, 0, "tick {tick} allocated {n} times");
    }
}

#[test]
fn controller_ticks_do_not_allocate() {
    // The Talos SoT_6 stack on the real model: kinematics, Jacobians, centre of mass,
    // references from a moving planned path, joint-limit bounds, solver, blending.
    let model = fixture::talos();
    let q0 = fixture::talos_half_sitting(&model);
    let nv = model.nv();
    let mut controller = fixture::talos_sot6(&model, ControllerSettings::default());
    let mut data = Data::new(&model);
    let mut q = q0.clone();
    let mut q_ref = q0.clone();
    let mut v_ref = vec![0.0; nv];
    let mut qdot = DVector::zeros(nv);
    let dt = 1e-3;
    let mut step = |k: usize, q: &mut Vec<f64>, q_ref: &mut Vec<f64>, v_ref: &mut Vec<f64>| {
        let t = k as f64 * dt;
        // A moving reference: every actuated joint swings slowly.
        for (i, v) in v_ref.iter_mut().enumerate().skip(6) {
            *v = 0.05 * (t + i as f64).sin();
        }
        let refs = References {
            configuration: q_ref,
            velocity: v_ref,
            path_finished: false,
            contact_forces_n: &[],
        };
        let _ = controller
            .step(&model, &mut data, q, t, &refs, dt, &mut qdot)
            .unwrap();
        for i in 0..nv {
            // q ← q + q̇ dt on the scalar joints (indices past the free-flyer's 7 coordinates),
            // in place, without the allocating fixture helper.
            if i >= 6 {
                q[i + 1] += qdot[i] * dt;
                q_ref[i + 1] += v_ref[i] * dt;
            }
        }
    };
    for k in 0..5 {
        step(k, &mut q, &mut q_ref, &mut v_ref);
    }
    for k in 5..105 {
        let n = allocations_during(|| step(k, &mut q, &mut q_ref, &mut v_ref));
        assert_eq!(n, 0, "tick {k} allocated {n} times");
    }
}
