//! Zero allocation per control tick after warm-up, checked with a counting global allocator
//! (its own test binary, so no other test shares the allocator). Only allocations made by the
//! measuring thread are counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use agimus_runtime::control::{HierarchicalSolver, ProjectorSolver, SolverSettings, StackProblem};
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            let _ = ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            let _ = ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn count<F: FnMut()>(mut f: F) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn solver_ticks_do_not_allocate() {
    // The allocator does count: a Vec allocates.
    assert!(count(|| drop(std::hint::black_box(vec![1u8; 16]))) >= 1);

    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let nv = 38;
    let dims = [15, 6, 1, 32];
    let mut problem = StackProblem::new(&dims, nv);
    let mut qdot = DVector::zeros(nv);
    let mut hierarchical = HierarchicalSolver::new(&dims, nv, SolverSettings::default());
    let mut projector = ProjectorSolver::new(&dims, nv, SolverSettings::default());
    let mut fill = |p: &mut StackProblem, rng: &mut ChaCha8Rng, tight: bool| {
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
        let n = count(|| {
            let _ = hierarchical.solve(&problem, &mut qdot).unwrap();
            let _ = projector.solve(&problem, &mut qdot).unwrap();
        });
        assert_eq!(n, 0, "tick {tick} allocated {n} times");
    }
}
