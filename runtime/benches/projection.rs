//! Projection benchmarks on the Talos box-flip intersection set (left gripper grasps h1 +
//! box placed on the table + balance: feet poses, centre of mass between the feet, table
//! locked): one Newton step (a projection capped at one iteration: evaluation with
//! Jacobians, hierarchical solve, line search, final evaluation), and the full projection
//! of near-manifold configurations (every joint moved by up to ±0.05 rad from a
//! configuration of the manifold: half-sitting projected). Each twice: with the table lock
//! and the grasp solved explicitly (the default) and with every constraint implicit (the
//! `_implicit` baseline, as before explicit constraints existed). Also the full projection
//! of the points a progressive path projection meets: manifold configurations moved by a
//! random tangent step of norm 0.02 (the planner's path-projection step).
//! Before timing, prints the success rate and iterations over
//! seeded starts at two spreads. Starts are drawn once from a seeded generator.

#[path = "../tests/constraints_fixture.rs"]
mod fixture;

use std::hint::black_box;

use agimus_runtime::artifact::ConstraintKind;
use agimus_runtime::constraints::{set_from_definitions, ConstraintSet};
use agimus_runtime::model::{Data, Model};
use agimus_runtime::planner::SUPPORT_INSET_M;
use agimus_runtime::solver::{Projector, ProjectorSettings};
use criterion::{criterion_group, criterion_main, Criterion};
use fixture::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Fixture {
    model: Model,
    data: Data,
    set: ConstraintSet,
    /// A configuration of the manifold.
    q0: Vec<f64>,
}

impl Fixture {
    fn new() -> Fixture {
        let model = build(&talos_system());
        let contacts = talos_contacts();
        let [feet, com, table] = talos_balance();
        let defs = [
            feet,
            com,
            table,
            def(
                "talos/left_gripper grasps box/h1",
                ConstraintKind::Grasp {
                    gripper: "talos/left_gripper".into(),
                    handle: "box/h1".into(),
                    mask: [true; 6],
                },
            ),
            def(
                "place_box",
                ConstraintKind::Placement {
                    object: "box".into(),
                    object_contacts: vec!["box/bottom".into(), "box/top".into()],
                    environment_contacts: vec!["table/top".into()],
                    margin_m: 1e-4,
                },
            ),
        ];
        let mut q0 = talos_initial(&model);
        let mut data = Data::new(&model);
        let mut set =
            set_from_definitions(&model, &contacts, &defs, 1e-6, SUPPORT_INSET_M).unwrap();
        set.set_rhs_from_configuration(&model, &mut data, &q0)
            .unwrap();
        // Half-sitting has the box on the table out of the hand: its projection (the hand
        // brought to the handle, the box placed) is the manifold configuration the starts
        // are drawn around.
        let report = Projector::new(&model, &set)
            .unwrap()
            .project(&model, &mut data, &mut q0)
            .unwrap();
        assert!(
            report.success,
            "half-sitting projects onto the set: {report:?}"
        );
        Fixture {
            model,
            data,
            set,
            q0,
        }
    }

    /// Configurations of the manifold (projections of ±0.3 rad starts) moved by a random
    /// tangent step of norm `step` (configuration-space distance): the points a progressive
    /// path projection meets (the planner's step is 0.02).
    fn path_step_starts(&self, step: f64, n: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut projector = Projector::new(&self.model, &self.set).unwrap();
        let mut data = Data::new(&self.model);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut out = Vec::new();
        for s in self.starts(0.3, 4 * n, seed) {
            let mut q = s;
            if !projector
                .project(&self.model, &mut data, &mut q)
                .unwrap()
                .success
            {
                continue;
            }
            let mut v: Vec<f64> = (0..self.model.nv())
                .map(|_| rng.random_range(-1.0..1.0))
                .collect();
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            v.iter_mut().for_each(|x| *x *= step / norm);
            out.push(integrate(&self.model, &q, &v));
            if out.len() == n {
                break;
            }
        }
        out
    }

    /// The on-manifold configuration with every scalar joint moved by up to ±`spread` rad.
    fn starts(&self, spread: f64, n: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (lo, hi) = (self.model.lower_limits(), self.model.upper_limits());
        (0..n)
            .map(|_| {
                let mut q = self.q0.clone();
                for j in self.model.joints() {
                    if j.nq == 1 {
                        let i = j.idx_q;
                        q[i] = (q[i] + rng.random_range(-spread..spread)).clamp(lo[i], hi[i]);
                    }
                }
                q
            })
            .collect()
    }
}

fn print_statistics(f: &mut Fixture, explicit: bool) {
    let settings = ProjectorSettings {
        explicit,
        ..ProjectorSettings::default()
    };
    let mut projector = Projector::with_settings(&f.model, &f.set, settings).unwrap();
    println!(
        "Talos grasp + placement + balance set: nv = {}, {} error rows, {}",
        f.model.nv(),
        f.set.error_size(),
        if explicit {
            "table lock and grasp explicit"
        } else {
            "all implicit"
        }
    );
    for spread in [0.05, 0.3] {
        let starts = f.starts(spread, 100, 7);
        let (mut ok, mut iterations) = (0, Vec::new());
        for s in &starts {
            let mut q = s.clone();
            let r = projector.project(&f.model, &mut f.data, &mut q).unwrap();
            if r.success {
                ok += 1;
                iterations.push(r.iterations);
            }
        }
        iterations.sort_unstable();
        let median = iterations.get(iterations.len() / 2).copied().unwrap_or(0);
        let max = iterations.last().copied().unwrap_or(0);
        println!(
            "  starts ±{spread} rad: {ok}/100 successes, iterations median {median}, max {max}"
        );
    }
}

/// Benchmarks `name`: projections with `settings` from the `starts` in turn.
fn bench_starts(
    c: &mut Criterion,
    name: &str,
    f: &mut Fixture,
    settings: ProjectorSettings,
    starts: &[Vec<f64>],
) {
    let mut projector = Projector::with_settings(&f.model, &f.set, settings).unwrap();
    let mut q = starts[0].clone();
    let mut k = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            q.copy_from_slice(&starts[k % starts.len()]);
            k += 1;
            black_box(projector.project(&f.model, &mut f.data, &mut q).unwrap())
        })
    });
}

fn bench_projection(c: &mut Criterion) {
    let mut f = Fixture::new();
    print_statistics(&mut f, true);
    print_statistics(&mut f, false);
    let starts = f.starts(0.05, 32, 11);
    let path_starts = f.path_step_starts(0.02, 32, 12);
    for (explicit, suffix) in [(true, ""), (false, "_implicit")] {
        let settings = |max_iterations: usize| ProjectorSettings {
            max_iterations,
            explicit,
            ..ProjectorSettings::default()
        };
        let full = ProjectorSettings::default().max_iterations;
        // No step: the evaluation at the start and the explicit substitution, the part of
        // `talos_newton_step` that is not an iteration.
        let name = format!("projection/talos_start{suffix}");
        bench_starts(c, &name, &mut f, settings(0), &starts);
        let name = format!("projection/talos_newton_step{suffix}");
        bench_starts(c, &name, &mut f, settings(1), &starts);
        let name = format!("projection/talos_full_path_step{suffix}");
        bench_starts(c, &name, &mut f, settings(full), &path_starts);
        let name = format!("projection/talos_full_near_manifold{suffix}");
        bench_starts(c, &name, &mut f, settings(full), &starts);
    }
}

criterion_group!(benches, bench_projection);
criterion_main!(benches);
