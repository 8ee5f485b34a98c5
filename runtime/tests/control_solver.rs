//! Hierarchical solvers against independent references: strict priority, equality of the
//! null-space-basis (eq. 5) and projector (eq. 2) formulations, rank deficiency, damping near
//! singularities and velocity bounds.

use agimus_runtime::control::{
    ControlError, ExplicitNullSpaceSolver, HierarchicalSolver, SolveReport, StackProblem,
    StackSolverSettings,
};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_problem(rng: &mut ChaCha8Rng, dims: &[usize], nv: usize) -> StackProblem {
    let mut p = StackProblem::new(dims, nv);
    for level in &mut p.levels {
        level.jacobian = DMatrix::from_fn(level.dim(), nv, |_, _| rng.random_range(-1.0..1.0));
        level.desired = DVector::from_fn(level.dim(), |_, _| rng.random_range(-1.0..1.0));
    }
    p
}

/// Orthonormal basis of the null space of `a` (nalgebra SVD, independent of the solver).
fn null_basis(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.ncols();
    let svd = a.clone().svd(false, true);
    let vt = svd.v_t.unwrap();
    let s = &svd.singular_values;
    let rank = s.iter().filter(|&&x| x > 1e-10).count();
    // Complete Vᵀ's rows to a basis of Rⁿ when a is wide: full SVD of aᵀ a.
    if vt.nrows() == n {
        let mut ns = DMatrix::zeros(n, n - rank);
        for (c, r) in (rank..n).enumerate() {
            ns.set_column(c, &vt.row(r).transpose());
        }
        ns
    } else {
        let g = a.transpose() * a;
        let eig = g.symmetric_eigen();
        let mut idx: Vec<usize> = (0..n).collect();
        idx.sort_by(|&i, &j| eig.eigenvalues[i].partial_cmp(&eig.eigenvalues[j]).unwrap());
        let mut ns = DMatrix::zeros(n, n - rank);
        for (c, &i) in idx.iter().take(n - rank).enumerate() {
            ns.set_column(c, &eig.eigenvectors.column(i));
        }
        ns
    }
}

/// Reference hierarchy by stacking: q̇ = Σ N_{i} (J_i N_i)⁺ (ė_i − J_i q̇), N_i = null of the
/// stacked Jacobians above, all with nalgebra's SVD.
fn reference_solution(p: &StackProblem, nv: usize) -> DVector<f64> {
    let mut qdot = DVector::zeros(nv);
    let mut stacked = DMatrix::<f64>::zeros(0, nv);
    for level in &p.levels {
        let n = if stacked.nrows() == 0 {
            DMatrix::identity(nv, nv)
        } else {
            null_basis(&stacked)
        };
        if n.ncols() == 0 {
            break;
        }
        let jn = &level.jacobian * &n;
        let u = jn.pseudo_inverse(1e-10).unwrap() * (&level.desired - &level.jacobian * &qdot);
        qdot += &n * u;
        stacked = DMatrix::from_fn(stacked.nrows() + level.dim(), nv, |i, j| {
            if i < stacked.nrows() {
                stacked[(i, j)]
            } else {
                level.jacobian[(i - stacked.nrows(), j)]
            }
        });
    }
    qdot
}

/// The solver settings of the `case`-th case of a sweep: undamped for even cases, the
/// default (damped) for odd ones.
fn settings_of_case(case: usize) -> StackSolverSettings {
    if case % 2 == 0 {
        StackSolverSettings::undamped()
    } else {
        StackSolverSettings::default()
    }
}

/// Bounds every coordinate at ±(‖q_free‖∞ + 1), then bounds `count` random coordinates of
/// `first..nv` at 20 % to 80 % of their unbounded velocity `q_free` (drawn in that order).
fn tighten_bounds(
    p: &mut StackProblem,
    rng: &mut ChaCha8Rng,
    q_free: &DVector<f64>,
    first: usize,
    count: usize,
) {
    let loose = q_free.amax() + 1.0;
    p.bounds.lower.fill(-loose);
    p.bounds.upper.fill(loose);
    for _ in 0..count {
        let j = rng.random_range(first..q_free.len());
        let v = q_free[j] * rng.random_range(0.2..0.8);
        if q_free[j] > 0.0 {
            p.bounds.upper[j] = v;
        } else {
            p.bounds.lower[j] = v;
        }
    }
}

/// The projector formulation, solved afresh on `p`, gives the same report as `report` and
/// the same velocity as `q`.
fn assert_matches_projector(
    p: &StackProblem,
    dims: &[usize],
    settings: StackSolverSettings,
    report: &SolveReport,
    q: &DVector<f64>,
    case: usize,
) {
    let nv = q.len();
    let mut b = ExplicitNullSpaceSolver::new(dims, nv, settings);
    let mut qb = DVector::zeros(nv);
    let rb = b.solve(p, &mut qb).unwrap();
    assert_eq!(*report, rb, "case {case}");
    assert!((q - &qb).amax() < 1e-9, "case {case}: {}", (q - &qb).amax());
}

/// Level 0 of `p` is met exactly by `q`.
fn assert_level0_met(p: &StackProblem, q: &DVector<f64>, case: usize) {
    let r0 = &p.levels[0].jacobian * q - &p.levels[0].desired;
    assert!(
        r0.amax() < 1e-9,
        "case {case}: level 0 residual {}",
        r0.amax()
    );
}

#[test]
fn strict_priority_with_conflicting_random_tasks() {
    let mut rng = ChaCha8Rng::seed_from_u64(2020);
    let nv = 12;
    let dims = [4, 5, 6]; // 15 rows > 12: the last level cannot be met.
    for _ in 0..20 {
        let p = random_problem(&mut rng, &dims, nv);
        let mut solver = HierarchicalSolver::new(&dims, nv, StackSolverSettings::undamped());
        let mut qdot = DVector::zeros(nv);
        let report = solver.solve(&p, &mut qdot).unwrap();
        assert_eq!(report.passes, 1);
        assert_eq!(report.clamped, 0);
        let (j1, e1) = (&p.levels[0].jacobian, &p.levels[0].desired);
        let (j2, e2) = (&p.levels[1].jacobian, &p.levels[1].desired);
        let (j3, e3) = (&p.levels[2].jacobian, &p.levels[2].desired);
        // Level 1 and 2 achieved exactly (4 + 5 ≤ 12 rows).
        assert!((j1 * &qdot - e1).amax() < 1e-9);
        assert!((j2 * &qdot - e2).amax() < 1e-9);
        // Level 3 is a least-squares solution in what remains: its residual is orthogonal to
        // the null space of the stacked levels above.
        let mut j12 = DMatrix::zeros(9, nv);
        j12.rows_mut(0, 4).copy_from(j1);
        j12.rows_mut(4, 5).copy_from(j2);
        let n12 = null_basis(&j12);
        assert_eq!(n12.ncols(), 3);
        let grad = n12.transpose() * j3.transpose() * (j3 * &qdot - e3);
        assert!(grad.amax() < 1e-9, "gradient {}", grad.amax());
        assert!((j3 * &qdot - e3).norm() > 1e-3, "the conflict is real");
        // Minimum norm in the last null space: q̇ has no component left there… the last level
        // has rank 3 = dim of what remains, so the null space after it is empty.
        assert_eq!(solver.null_space_dim_after(2), 0);
        assert_eq!(solver.level_rank(0), 4);
        assert_eq!(solver.level_rank(1), 5);
        assert_eq!(solver.level_rank(2), 3);
        // And the whole velocity equals the independent reference.
        let reference = reference_solution(&p, nv);
        assert!((&qdot - reference).amax() < 1e-9);
    }
}

#[test]
fn lower_level_is_least_squares_when_the_top_level_is_overdetermined() {
    // Level 1 has more rows than nv: it is itself a least-squares problem, and the levels
    // below get nothing.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let nv = 6;
    let dims = [8, 3];
    let p = random_problem(&mut rng, &dims, nv);
    let mut solver = HierarchicalSolver::new(&dims, nv, StackSolverSettings::undamped());
    let mut qdot = DVector::zeros(nv);
    let _ = solver.solve(&p, &mut qdot).unwrap();
    let j = &p.levels[0].jacobian;
    let expected = j.clone().pseudo_inverse(1e-12).unwrap() * &p.levels[0].desired;
    assert!((&qdot - expected).amax() < 1e-9);
    assert_eq!(solver.null_space_dim_after(0), 0);
    assert_eq!(solver.level_rank(1), 0);
}

#[test]
fn null_space_basis_equals_projector_formulation() {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    for case in 0..30 {
        let nv = rng.random_range(6..40);
        let n_levels = rng.random_range(1..5);
        let dims: Vec<usize> = (0..n_levels).map(|_| rng.random_range(1..8)).collect();
        let p = random_problem(&mut rng, &dims, nv);
        for settings in [
            StackSolverSettings::undamped(),
            StackSolverSettings::default(),
        ] {
            let mut a = HierarchicalSolver::new(&dims, nv, settings);
            let mut b = ExplicitNullSpaceSolver::new(&dims, nv, settings);
            let mut qa = DVector::zeros(nv);
            let mut qb = DVector::zeros(nv);
            let _ = a.solve(&p, &mut qa).unwrap();
            let _ = b.solve(&p, &mut qb).unwrap();
            assert!(
                (&qa - &qb).amax() < 1e-9,
                "case {case}: nv {nv} dims {dims:?}: {}",
                (&qa - &qb).amax()
            );
        }
        let reference = reference_solution(&p, nv);
        let mut a = HierarchicalSolver::new(&dims, nv, StackSolverSettings::undamped());
        let mut qa = DVector::zeros(nv);
        let _ = a.solve(&p, &mut qa).unwrap();
        assert!((&qa - reference).amax() < 1e-8, "case {case}");
    }
}

#[test]
fn rank_deficient_level_passes_its_null_directions_down() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let nv = 10;
    let dims = [6, 4];
    let mut p = random_problem(&mut rng, &dims, nv);
    // Level 0 has rank 3: its last 3 rows repeat the first 3; a consistent desired velocity.
    for r in 3..6 {
        let row = p.levels[0].jacobian.row(r - 3).into_owned();
        p.levels[0].jacobian.set_row(r, &row);
        p.levels[0].desired[r] = p.levels[0].desired[r - 3];
    }
    let mut a = HierarchicalSolver::new(&dims, nv, StackSolverSettings::undamped());
    let mut qa = DVector::zeros(nv);
    let _ = a.solve(&p, &mut qa).unwrap();
    assert_eq!(a.level_rank(0), 3);
    assert_eq!(a.null_space_dim_after(0), 7);
    assert!((&p.levels[0].jacobian * &qa - &p.levels[0].desired).amax() < 1e-9);
    assert!((&p.levels[1].jacobian * &qa - &p.levels[1].desired).amax() < 1e-9);
    let mut b = ExplicitNullSpaceSolver::new(&dims, nv, StackSolverSettings::undamped());
    let mut qb = DVector::zeros(nv);
    let _ = b.solve(&p, &mut qb).unwrap();
    assert!((&qa - &qb).amax() < 1e-9);
}

#[test]
fn near_singular_level_stays_bounded() {
    // A 2-row level whose second row is almost parallel to the first (σ_min ≈ 1e-7): the
    // undamped inverse would ask for a velocity of order 1e7; the damped one stays near
    // |ė| / μ_max.
    let nv = 3;
    let dims = [2];
    let mut p = StackProblem::new(&dims, nv);
    p.levels[0].jacobian = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 1.0, 1e-7, 0.0]);
    p.levels[0].desired = DVector::from_vec(vec![0.0, 1.0]);
    let settings = StackSolverSettings::default();
    let mut s = HierarchicalSolver::new(&dims, nv, settings);
    let mut q = DVector::zeros(nv);
    let _ = s.solve(&p, &mut q).unwrap();
    assert!(q.norm() < 2.0 / settings.max_damping, "{}", q.norm());
    let mut u = HierarchicalSolver::new(&dims, nv, StackSolverSettings::undamped());
    let _ = u.solve(&p, &mut q).unwrap();
    assert!(q.norm() > 1e6);
    // Continuity: as the rows become parallel the damped velocity goes to the solution of the
    // regular direction only (bounded, no jump).
    let mut previous: Option<f64> = None;
    for k in 0..60 {
        let eps = 10f64.powf(-1.0 - k as f64 * 0.1);
        p.levels[0].jacobian[(1, 1)] = eps;
        let _ = s.solve(&p, &mut q).unwrap();
        let norm = q.norm();
        assert!(norm < 2.0 / settings.max_damping);
        if let Some(prev) = previous {
            assert!(
                (norm - prev).abs() < 0.35 * prev.max(1.0),
                "jump at eps {eps}: {prev} -> {norm}"
            );
        }
        previous = Some(norm);
    }
}

#[test]
fn velocity_bounds_are_never_crossed() {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let nv = 14;
    let dims = [6, 3, 14];
    for case in 0..40 {
        let mut p = random_problem(&mut rng, &dims, nv);
        for level in &mut p.levels {
            level.desired *= 3.0;
        }
        let mut unbounded = HierarchicalSolver::new(&dims, nv, StackSolverSettings::default());
        let mut q_free = DVector::zeros(nv);
        let _ = unbounded.solve(&p, &mut q_free).unwrap();
        for j in 0..nv {
            let lo = -rng.random_range(0.05..1.5);
            let hi = rng.random_range(0.05..1.5);
            p.bounds.lower[j] = lo;
            p.bounds.upper[j] = hi;
        }
        let mut qa = DVector::zeros(nv);
        let mut a = HierarchicalSolver::new(&dims, nv, StackSolverSettings::default());
        let ra = a.solve(&p, &mut qa).unwrap();
        let mut qb = DVector::zeros(nv);
        let mut b = ExplicitNullSpaceSolver::new(&dims, nv, StackSolverSettings::default());
        let rb = b.solve(&p, &mut qb).unwrap();
        for q in [&qa, &qb] {
            for j in 0..nv {
                assert!(
                    q[j] >= p.bounds.lower[j] - 1e-12 && q[j] <= p.bounds.upper[j] + 1e-12,
                    "case {case}: coordinate {j}: {} not in [{}, {}]",
                    q[j],
                    p.bounds.lower[j],
                    p.bounds.upper[j]
                );
            }
        }
        // Both formulations clamp the same coordinates and agree.
        assert!(
            (&qa - &qb).amax() < 1e-9,
            "case {case}: {} {ra:?} {rb:?}",
            (&qa - &qb).amax()
        );
        // Bounds that are not active change nothing.
        p.bounds.lower.fill(-1e3);
        p.bounds.upper.fill(1e3);
        let mut bounded = HierarchicalSolver::new(&dims, nv, StackSolverSettings::default());
        let mut q = DVector::zeros(nv);
        let report = bounded.solve(&p, &mut q).unwrap();
        assert_eq!(report.clamped, 0);
        assert!((&q - &q_free).amax() < 1e-12);
    }
}

#[test]
fn clamped_solution_keeps_priorities_in_the_free_coordinates() {
    // With one coordinate clamped, level 0 is still met when it has enough free coordinates.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let nv = 8;
    let dims = [3, 8];
    let mut p = random_problem(&mut rng, &dims, nv);
    p.levels[1].desired *= 10.0;
    p.bounds.lower[2] = -0.01;
    p.bounds.upper[2] = 0.01;
    let mut s = HierarchicalSolver::new(&dims, nv, StackSolverSettings::undamped());
    let mut q = DVector::zeros(nv);
    let report = s.solve(&p, &mut q).unwrap();
    assert!(report.clamped >= 1);
    assert!(q[2].abs() <= 0.01 + 1e-12);
    assert!((&p.levels[0].jacobian * &q - &p.levels[0].desired).amax() < 1e-9);
}

#[test]
fn bad_sizes_are_errors() {
    let nv = 5;
    let mut s = HierarchicalSolver::new(&[2, 3], nv, StackSolverSettings::default());
    let mut q = DVector::zeros(nv);
    let p = StackProblem::new(&[2, 4], nv);
    assert!(matches!(
        s.solve(&p, &mut q),
        Err(ControlError::JacobianSize { level: 1, .. })
    ));
    let p = StackProblem::new(&[2], nv);
    assert!(matches!(
        s.solve(&p, &mut q),
        Err(ControlError::LevelCount {
            found: 1,
            expected: 2
        })
    ));
    let mut p = StackProblem::new(&[2, 3], nv);
    p.levels[0].desired[1] = f64::NAN;
    assert!(matches!(
        s.solve(&p, &mut q),
        Err(ControlError::NonFinite { level: 0 })
    ));
    let mut p = StackProblem::new(&[2, 3], nv);
    p.bounds.lower[3] = 1.0;
    p.bounds.upper[3] = -1.0;
    assert!(matches!(
        s.solve(&p, &mut q),
        Err(ControlError::InvalidBounds { index: 3, .. })
    ));
    let p = StackProblem::new(&[2, 3], nv);
    let mut short = DVector::zeros(4);
    assert!(matches!(
        s.solve(&p, &mut short),
        Err(ControlError::VectorSize { what: "qdot", .. })
    ));
}

#[test]
fn several_active_bounds_keep_every_bound_and_the_priorities_of_the_clamped_problem() {
    // The Talos SoT_6 sizes with a few coordinates bounded below their unbounded velocity:
    // the passes after the first update its factorisation instead of refactorising, and must
    // give the solution of the clamped problem (the hierarchy on the free coordinates with
    // the clamped ones fixed on their bound), as the projector formulation, which refactorises
    // every pass, and an independent nalgebra reference do.
    let mut rng = ChaCha8Rng::seed_from_u64(606);
    let nv = 38;
    let dims = [15, 6, 1, 32];
    let mut updated = 0;
    let mut several = 0;
    for case in 0..40 {
        let mut p = random_problem(&mut rng, &dims, nv);
        let settings = settings_of_case(case);
        let mut q_free = DVector::zeros(nv);
        let _ = HierarchicalSolver::new(&dims, nv, settings)
            .solve(&p, &mut q_free)
            .unwrap();
        tighten_bounds(&mut p, &mut rng, &q_free, 0, 1 + case % 5);
        let mut s = HierarchicalSolver::new(&dims, nv, settings);
        let mut q = DVector::zeros(nv);
        let report = s.solve(&p, &mut q).unwrap();
        assert!(report.clamped >= 1, "case {case}");
        assert!(s.updated_passes() < report.passes);
        updated += s.updated_passes();
        if report.clamped >= 2 {
            several += 1;
        }
        for j in 0..nv {
            assert!(
                q[j] >= p.bounds.lower[j] - 1e-12 && q[j] <= p.bounds.upper[j] + 1e-12,
                "case {case}: coordinate {j}"
            );
        }
        assert_matches_projector(&p, &dims, settings, &report, &q, case);
        // Level 0 (15 rows, at most 5 coordinates clamped) is still met exactly.
        assert_level0_met(&p, &q, case);
        if settings == StackSolverSettings::undamped() {
            // The clamped problem from scratch: the free columns, the clamped velocities moved
            // to the right-hand side.
            let clamped: Vec<usize> = (0..nv)
                .filter(|&j| q[j] == p.bounds.lower[j] || q[j] == p.bounds.upper[j])
                .collect();
            assert_eq!(clamped.len(), report.clamped, "case {case}");
            let free: Vec<usize> = (0..nv).filter(|j| !clamped.contains(j)).collect();
            let mut reduced = StackProblem::new(&dims, free.len());
            for (level, out) in p.levels.iter().zip(reduced.levels.iter_mut()) {
                let mut d = level.desired.clone();
                for &j in &clamped {
                    d -= level.jacobian.column(j) * q[j];
                }
                out.desired = d;
                for (c, &j) in free.iter().enumerate() {
                    out.jacobian.set_column(c, &level.jacobian.column(j));
                }
            }
            let reference = reference_solution(&reduced, free.len());
            for (c, &j) in free.iter().enumerate() {
                assert!(
                    (q[j] - reference[c]).abs() < 1e-8,
                    "case {case}: coordinate {j}: {} vs {}",
                    q[j],
                    reference[c]
                );
            }
        }
    }
    assert!(
        several >= 10,
        "{several} cases with several clamped coordinates"
    );
    assert!(updated >= 20, "only {updated} updated passes");
}

#[test]
fn a_level_on_clamped_coordinates_only_loses_its_rank_as_in_a_full_solve() {
    // The SoT_6 structure: a gripper level that is one joint's velocity, and a posture level
    // that is a selection of joints. When the gripper joint and another joint hit their
    // bounds, the gripper level has nothing left (rank 0) and the clamped joints drop out of
    // the posture level: the updated passes must agree with the projector formulation.
    let mut rng = ChaCha8Rng::seed_from_u64(808);
    let nv = 38;
    let dims = [14, 6, 1, 32];
    let mut updated = 0;
    for case in 0..20 {
        let mut p = random_problem(&mut rng, &dims, nv);
        let gripper = 6 + rng.random_range(0..32);
        p.levels[2].jacobian.fill(0.0);
        p.levels[2].jacobian[(0, gripper)] = 1.0;
        p.levels[2].desired[0] = 2.0;
        p.levels[3].jacobian.fill(0.0);
        for row in 0..32 {
            p.levels[3].jacobian[(row, 6 + row)] = 1.0;
        }
        let settings = settings_of_case(case);
        let mut q_free = DVector::zeros(nv);
        let _ = HierarchicalSolver::new(&dims, nv, settings)
            .solve(&p, &mut q_free)
            .unwrap();
        let loose = q_free.amax() + 1.0;
        p.bounds.lower.fill(-loose);
        p.bounds.upper.fill(loose);
        p.bounds.upper[gripper] = 0.5;
        let other = (gripper + 1 + rng.random_range(0..nv - 1)) % nv;
        let v = 0.5 * q_free[other];
        if v > 0.0 {
            p.bounds.upper[other] = v;
        } else {
            p.bounds.lower[other] = v;
        }
        let mut s = HierarchicalSolver::new(&dims, nv, settings);
        let mut q = DVector::zeros(nv);
        let report = s.solve(&p, &mut q).unwrap();
        assert!(report.clamped >= 1, "case {case}");
        assert_eq!(q[gripper], 0.5, "case {case}");
        updated += s.updated_passes();
        assert_matches_projector(&p, &dims, settings, &report, &q, case);
        assert_level0_met(&p, &q, case);
    }
    assert!(updated >= 20, "only {updated} updated passes");
}

/// The sparsity of the real SoT_6 stack (nv 38) on random values: level 0 = CoM (2 dense
/// rows) then two feet whose rows end at the leg coordinates (12 and 18), level 2 a single
/// coordinate, level 3 the posture (identity on the 32 actuated coordinates).
fn sot6_like_problem(rng: &mut ChaCha8Rng) -> StackProblem {
    let nv = 38;
    let dims = [14, 6, 1, 32];
    let mut p = random_problem(rng, &dims, nv);
    let j0 = &mut p.levels[0].jacobian;
    for row in 2..14 {
        let end = if row < 8 { 12 } else { 18 };
        for c in end..nv {
            j0[(row, c)] = 0.0;
        }
    }
    p.levels[2].jacobian.fill(0.0);
    p.levels[2].jacobian[(0, 27)] = 1.0;
    p.levels[3].jacobian.fill(0.0);
    for k in 0..32 {
        p.levels[3].jacobian[(k, 6 + k)] = 1.0;
    }
    p
}

#[test]
fn sot6_sparsity_gives_the_reference_solution_with_and_without_bounds() {
    // The structural routes of the decomposition (profile-ordered QR of the balance level,
    // direct QR of the tall posture level) against the projector formulation and an
    // independent reference, also through the clamped updates.
    let mut rng = ChaCha8Rng::seed_from_u64(707);
    let nv = 38;
    let dims = [14, 6, 1, 32];
    let mut updated = 0;
    for case in 0..20 {
        let mut p = sot6_like_problem(&mut rng);
        let settings = settings_of_case(case);
        let mut q_free = DVector::zeros(nv);
        let mut s = HierarchicalSolver::new(&dims, nv, settings);
        let _ = s.solve(&p, &mut q_free).unwrap();
        if settings == StackSolverSettings::undamped() {
            let reference = reference_solution(&p, nv);
            assert!((&q_free - &reference).amax() < 1e-8, "case {case}");
        }
        tighten_bounds(&mut p, &mut rng, &q_free, 6, 1 + case % 3);
        let mut q = DVector::zeros(nv);
        let report = s.solve(&p, &mut q).unwrap();
        updated += s.updated_passes();
        assert_matches_projector(&p, &dims, settings, &report, &q, case);
        assert_level0_met(&p, &q, case);
    }
    assert!(updated >= 10, "only {updated} updated passes");
}

#[test]
fn second_level_basis_cases_match_the_projector_through_clamped_updates() {
    // The basis after the first level is kept implicit (reflectors of the first level); the
    // second level then is the last one, or of full rank with a level after it, or rank
    // deficient with a level after it (the basis is then formed explicitly): each with and
    // without clamped coordinates, against the projector formulation.
    let mut rng = ChaCha8Rng::seed_from_u64(808);
    let nv = 12;
    let mut updated = 0;
    for case in 0..30 {
        let dims: &[usize] = match case % 3 {
            0 => &[5, 4],
            _ => &[5, 4, 6],
        };
        let mut p = random_problem(&mut rng, dims, nv);
        if case % 3 == 2 {
            let row = p.levels[1].jacobian.row(0).into_owned();
            p.levels[1].jacobian.set_row(1, &row);
        }
        let settings = settings_of_case(case);
        let mut s = HierarchicalSolver::new(dims, nv, settings);
        let mut b = ExplicitNullSpaceSolver::new(dims, nv, settings);
        let (mut q, mut qb) = (DVector::zeros(nv), DVector::zeros(nv));
        let _ = s.solve(&p, &mut q).unwrap();
        let _ = b.solve(&p, &mut qb).unwrap();
        assert!(
            (&q - &qb).amax() < 1e-9,
            "case {case}: {}",
            (&q - &qb).amax()
        );
        if case % 3 == 2 {
            assert_eq!(s.level_rank(1), 3, "case {case}");
        }
        tighten_bounds(&mut p, &mut rng, &q, 0, 1 + case % 3);
        let report = s.solve(&p, &mut q).unwrap();
        updated += s.updated_passes();
        let rb = b.solve(&p, &mut qb).unwrap();
        assert_eq!(report, rb, "case {case}");
        assert!(
            (&q - &qb).amax() < 1e-9,
            "case {case}: {}",
            (&q - &qb).amax()
        );
    }
    assert!(updated >= 10, "only {updated} updated passes");
}
