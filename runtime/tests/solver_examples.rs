//! Projection onto the constraint sets of the examples, built from artifact constraint
//! definitions written by hand as the graph factory emits them: the UR5 grasp of the box
//! (examples/ur5-pick-place) and the Talos box-flip states (examples/talos-box-flip). From
//! seeded random starts, every success is checked independently (frame placements read
//! from the model, not through the constraint functions), and the success rates are printed
//! and bounded below.

#[path = "constraints_fixture.rs"]
mod fixture;

use agimus_runtime::artifact::{ConstraintDef, ConstraintKind, ContactDef};
use agimus_runtime::constraints::{set_from_definitions, ConstraintSet};
use agimus_runtime::model::{forward_kinematics, update_frame_placements, Data, Model};
use agimus_runtime::planner::SUPPORT_INSET_M;
use agimus_runtime::solver::{PathProjector, PathProjectorSettings, Projector, ProjectorSettings};
use fixture::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn grasp(gripper: &str, handle: &str) -> ConstraintDef {
    def(
        &format!("{gripper} grasps {handle}"),
        ConstraintKind::Grasp {
            gripper: gripper.into(),
            handle: handle.into(),
            mask: [true; 6],
        },
    )
}

fn pregrasp(gripper: &str, handle: &str, clearance_m: f64) -> ConstraintDef {
    def(
        &format!("{gripper} pregrasps {handle}"),
        ConstraintKind::Pregrasp {
            gripper: gripper.into(),
            handle: handle.into(),
            mask: [true; 6],
            clearance_m,
        },
    )
}

fn placement(object: &str, faces: &[&str], supports: &[&str]) -> [ConstraintDef; 2] {
    let oc: Vec<String> = faces.iter().map(|s| s.to_string()).collect();
    let ec: Vec<String> = supports.iter().map(|s| s.to_string()).collect();
    [
        def(
            &format!("place_{object}"),
            ConstraintKind::Placement {
                object: object.into(),
                object_contacts: oc.clone(),
                environment_contacts: ec.clone(),
                margin_m: 1e-4,
            },
        ),
        def(
            &format!("place_{object}/complement"),
            ConstraintKind::PlacementComplement {
                object: object.into(),
                object_contacts: oc,
                environment_contacts: ec,
            },
        ),
    ]
}

fn set_of(model: &Model, contacts: &[ContactDef], defs: &[ConstraintDef]) -> ConstraintSet {
    set_from_definitions(model, contacts, defs, 1e-6, SUPPORT_INSET_M).expect("definitions build")
}

/// [`set_of`] with the right-hand sides of its parametrizable constraints taken at `q`.
fn set_at(
    model: &Model,
    contacts: &[ContactDef],
    defs: &[ConstraintDef],
    data: &mut Data,
    q: &[f64],
) -> ConstraintSet {
    let mut set = set_of(model, contacts, defs);
    set.set_rhs_from_configuration(model, data, q).unwrap();
    set
}

/// `X_WA⁻¹ X_WB` of two model frames at `q`, read from the model's own kinematics.
fn relative(model: &Model, q: &[f64], a: &str, b: &str) -> agimus_runtime::math::Se3 {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    update_frame_placements(model, &mut data);
    let xa = data.frame_placements[model.frame_id(a).unwrap().index()];
    let xb = data.frame_placements[model.frame_id(b).unwrap().index()];
    xa.inverse_mul(&xb)
}

fn within_bounds(model: &Model, q: &[f64]) -> bool {
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    q.iter()
        .enumerate()
        .all(|(i, &v)| v >= lo[i] - 1e-12 && v <= hi[i] + 1e-12)
}

struct Rate {
    successes: usize,
    trials: usize,
    iterations: usize,
}

impl Rate {
    fn print(&self, what: &str) {
        println!(
            "{what}: {}/{} successes, {:.1} iterations on average per success",
            self.successes,
            self.trials,
            self.iterations as f64 / self.successes.max(1) as f64
        );
    }
}

fn run(
    model: &Model,
    set: &ConstraintSet,
    trials: usize,
    seed: u64,
    mut start: impl FnMut(&mut ChaCha8Rng) -> Vec<f64>,
    mut check: impl FnMut(&[f64]),
) -> Rate {
    let settings = ProjectorSettings {
        max_iterations: 60,
        ..ProjectorSettings::default()
    };
    let mut projector = Projector::with_settings(model, set, settings).unwrap();
    let mut data = Data::new(model);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut rate = Rate {
        successes: 0,
        trials,
        iterations: 0,
    };
    for _ in 0..trials {
        let mut q = start(&mut rng);
        let report = projector.project(model, &mut data, &mut q).unwrap();
        // The reported residuals are those of a fresh evaluation at the returned q.
        let mut fresh = Data::new(model);
        let mut error = vec![0.0; set.error_size()];
        set.evaluate(model, &mut fresh, &q, &mut error);
        for (rows, r) in set.constraint_rows().into_iter().zip(projector.residuals()) {
            let norm = error[rows].iter().map(|e| e * e).sum::<f64>().sqrt();
            assert!((norm - r).abs() <= 1e-12 * norm.max(1.0), "{norm} vs {r}");
        }
        if report.success {
            rate.successes += 1;
            rate.iterations += report.iterations;
            assert!(within_bounds(model, &q));
            check(&q);
        } else {
            // A documented failure: the reason is always given, and the returned
            // configuration is still within bounds.
            if std::env::var("AGIMUS_DEBUG").is_ok() {
                println!("failure {report:?} residuals {:?}", projector.residuals());
            }
            assert!(report.failure.is_some() && within_bounds(model, &q));
        }
    }
    rate
}

fn ur5_contacts() -> Vec<ContactDef> {
    vec![
        contact("box/bottom", "box", "box/base_link", &UR5_BOX_BOTTOM),
        contact("table/top", "table", "table/base_link", &UR5_TABLE_TOP),
    ]
}

#[test]
fn ur5_grasp_and_grasp_placement_intersection() {
    let model = build(&ur5_system());
    let contacts = ur5_contacts();
    let g = grasp("ur5/gripper", "box/handle");
    let [place, complement] = placement("box", &["box/bottom"], &["table/top"]);
    let check_grasp = |q: &[f64]| {
        let x = relative(&model, q, "ur5/gripper", "box/handle");
        assert!(
            x.approx_eq(&agimus_runtime::math::Se3::identity(), 1e-6),
            "{x:?}"
        );
    };

    // State "ur5/gripper grasps box/handle": the box follows the hand.
    let set = set_of(&model, &contacts, std::slice::from_ref(&g));
    let rate = run(
        &model,
        &set,
        100,
        31,
        |rng| random_configuration(&model, rng),
        check_grasp,
    );
    rate.print("UR5 grasp, uniform random starts");
    // Measured 96/100 (the failures: the hand outside the box's translation bounds).
    assert!(rate.successes >= 90);

    // Intersection grasp + placement (the box in the hand, resting on the table): arm and
    // box uniformly random.
    let set = set_of(&model, &contacts, &[g.clone(), place.clone()]);
    let rate = run(
        &model,
        &set,
        100,
        32,
        |rng| random_configuration(&model, rng),
        |q| {
            check_grasp(q);
            let b = model.joint(model.joint_id("box/root_joint").unwrap());
            let z = q[b.idx_q + 2];
            assert!((z - 0.0201).abs() < 1e-6, "box height {z}");
        },
    );
    rate.print("UR5 grasp + placement, uniform random starts");
    // Measured 62/100: from a uniformly random arm the hand must come down to the table.
    assert!(rate.successes >= 50);

    // Pregrasp of the box resting at pose A: placement + its complement (rhs from the
    // initial configuration) + pregrasp, random arm configurations.
    let q_init = ur5_initial(&model);
    let pg = pregrasp("ur5/gripper", "box/handle", 0.03 + 0.05);
    let mut data = Data::new(&model);
    let set = set_at(
        &model,
        &contacts,
        &[place, complement, pg],
        &mut data,
        &q_init,
    );
    let rate = run(
        &model,
        &set,
        100,
        33,
        |rng| {
            let mut q = random_configuration(&model, rng);
            let b = model.joint(model.joint_id("box/root_joint").unwrap());
            q[b.idx_q..b.idx_q + 7].copy_from_slice(&q_init[b.idx_q..b.idx_q + 7]);
            q
        },
        |q| {
            let b = model.joint(model.joint_id("box/root_joint").unwrap());
            // The box stays at pose A (its leaf), the gripper 8 cm behind the handle.
            for k in 0..3 {
                assert!((q[b.idx_q + k] - q_init[b.idx_q + k]).abs() < 1e-6);
            }
            let x = relative(&model, q, "ur5/gripper", "box/handle");
            assert!((x.translation - nalgebra::Vector3::new(0.08, 0.0, 0.0)).norm() < 1e-6);
            assert!((x.rotation - nalgebra::Matrix3::identity()).amax() < 1e-6);
        },
    );
    rate.print("UR5 pregrasp of the box at pose A, uniform random arm");
    // Measured 38/100: an inverse-kinematics problem of the 6-dof arm from a uniformly
    // random start; the failures are local minima (MaxIterations / NoDescent, reported).
    assert!(rate.successes >= 30);
}

/// Half-sitting with every actuated joint moved by up to ±`spread` rad (clamped to its
/// limits), the box moved by up to ±5 cm and ±0.3 rad.
fn talos_near_start(model: &Model, q0: &[f64], spread: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut q = q0.to_vec();
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    for j in model.joints() {
        if j.nq == 1 {
            let i = j.idx_q;
            q[i] = (q[i] + rng.random_range(-spread..spread)).clamp(lo[i], hi[i]);
        }
    }
    let b = model.joint(model.joint_id("box/root_joint").unwrap());
    let mut v = vec![0.0; model.nv()];
    for k in 0..3 {
        v[b.idx_v + k] = rng.random_range(-0.05..0.05);
        v[b.idx_v + 3 + k] = rng.random_range(-0.3..0.3);
    }
    integrate(model, &q, &v)
}

#[test]
fn talos_box_flip_states() {
    let model = build(&talos_system());
    let contacts = talos_contacts();
    let q0 = talos_initial(&model);
    let [feet, com, table] = talos_balance();
    let [place, complement] = placement("box", &["box/bottom", "box/top"], &["table/top"]);
    let g = grasp("talos/left_gripper", "box/h1");
    let mut data = Data::new(&model);

    // The initial configuration satisfies the placement of the box (by construction of the
    // example: 0.1 mm above the table).
    let mut set = set_of(&model, &contacts, std::slice::from_ref(&place));
    let mut e = vec![0.0; set.error_size()];
    assert!(set.is_satisfied(&model, &mut data, &q0, &mut e), "{e:?}");
    let _ = &mut set;

    let check_balance = |q: &[f64]| {
        let mut d = Data::new(&model);
        let talos = model.body_id("talos").unwrap();
        let c = agimus_runtime::model::body_center_of_mass(&model, &mut d, q, talos);
        update_frame_placements(&model, &mut d);
        let l = d.frame_placements[model.frame_id("talos/left_sole_link").unwrap().index()];
        let r = d.frame_placements[model.frame_id("talos/right_sole_link").unwrap().index()];
        let mid = (l.translation + r.translation) / 2.0;
        assert!((c.xy() - mid.xy()).norm() < 1e-6, "com {c} mid {mid}");
    };

    // State "talos/left_gripper grasps box/h1": balance, grasp, table locked; feet and
    // table right-hand sides from half-sitting.
    let defs = [feet.clone(), com.clone(), table.clone(), g.clone()];
    let set = set_at(&model, &contacts, &defs, &mut data, &q0);
    let rate = run(
        &model,
        &set,
        40,
        41,
        |rng| talos_near_start(&model, &q0, 0.3, rng),
        |q| {
            check_balance(q);
            let x = relative(&model, q, "talos/left_gripper", "box/h1");
            assert!(x.approx_eq(&agimus_runtime::math::Se3::identity(), 1e-6));
        },
    );
    rate.print("Talos left grasp h1 + balance, half-sitting ±0.3 rad starts");
    // Measured 40/40.
    assert!(rate.successes >= 36);

    // Intersection: the box in the left hand and on the table, in balance.
    let defs = [
        feet.clone(),
        com.clone(),
        table.clone(),
        g.clone(),
        place.clone(),
    ];
    let set = set_at(&model, &contacts, &defs, &mut data, &q0);
    let rate = run(
        &model,
        &set,
        40,
        42,
        |rng| talos_near_start(&model, &q0, 0.3, rng),
        |q| {
            check_balance(q);
            let b = model.joint(model.joint_id("box/root_joint").unwrap());
            let z = q[b.idx_q + 2];
            // Resting on its bottom (or, flipped, on its top): centre 7.51 cm above the table.
            assert!((z - 0.8751).abs() < 1e-6, "box height {z}");
        },
    );
    rate.print("Talos left grasp h1 + placement + balance, half-sitting ±0.3 rad starts");
    // Measured 40/40.
    assert!(rate.successes >= 32);

    // Free state: balance + placement + complement (box kept at its initial leaf): the robot
    // only has to balance; uniformly random joints far from half-sitting.
    let defs = [feet, com, table, place, complement];
    let set = set_at(&model, &contacts, &defs, &mut data, &q0);
    let rate = run(
        &model,
        &set,
        40,
        43,
        |rng| talos_near_start(&model, &q0, 1.0, rng),
        |q| {
            check_balance(q);
            let b = model.joint(model.joint_id("box/root_joint").unwrap());
            for k in 0..3 {
                assert!((q[b.idx_q + k] - q0[b.idx_q + k]).abs() < 1e-6);
            }
        },
    );
    rate.print("Talos free state (balance + box placed at its leaf), half-sitting ±1 rad");
    // Measured 40/40.
    assert!(rate.successes >= 32);
}

/// Explicit constraints (the locked table, the box held in the hand) are solved by
/// substitution: the projection lands on the same set as the fully implicit one, holds the
/// explicit constraints exactly, and converges quadratically near the set (which it would
/// not if the chain rule through the held box were wrong).
#[test]
fn talos_explicit_projection_matches_the_implicit_one() {
    let model = build(&talos_system());
    let contacts = talos_contacts();
    let q0 = talos_initial(&model);
    let [feet, com, table] = talos_balance();
    let [place, _] = placement("box", &["box/bottom", "box/top"], &["table/top"]);
    let g = grasp("talos/left_gripper", "box/h1");
    let mut data = Data::new(&model);
    let set = set_at(
        &model,
        &contacts,
        &[feet, com, table, g, place],
        &mut data,
        &q0,
    );
    let implicit_settings = ProjectorSettings {
        explicit: false,
        ..ProjectorSettings::default()
    };
    let mut explicit = Projector::new(&model, &set).unwrap();
    let mut implicit = Projector::with_settings(&model, &set, implicit_settings).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(44);
    let (mut ok, mut ok_implicit, mut its, mut its_implicit) = (0, 0, 0, 0);
    let mut e = vec![0.0; set.error_size()];
    let table_joint = model.joint(model.joint_id("table/root_joint").unwrap());
    let tq = table_joint.idx_q..table_joint.idx_q + 7;
    for _ in 0..30 {
        let start = talos_near_start(&model, &q0, 0.05, &mut rng);
        let mut q = start.clone();
        let r = explicit.project(&model, &mut data, &mut q).unwrap();
        if r.success {
            ok += 1;
            its += r.iterations;
            assert!(set.is_satisfied(&model, &mut data, &q, &mut e), "{e:?}");
            // Exact by construction: the table at its locked value, the box in the hand.
            assert_eq!(q[tq.clone()], q0[tq.clone()]);
            let x = relative(&model, &q, "talos/left_gripper", "box/h1");
            assert!(x.approx_eq(&agimus_runtime::math::Se3::identity(), 1e-12));
        }
        let mut q = start;
        let r = implicit.project(&model, &mut data, &mut q).unwrap();
        if r.success {
            ok_implicit += 1;
            its_implicit += r.iterations;
        }
    }
    println!(
        "explicit {ok}/30 ({} iterations in all), implicit {ok_implicit}/30 ({})",
        its, its_implicit
    );
    // Measured: explicit 30/30 in 207 iterations, implicit 29/30 in 297.
    assert!(ok >= 28 && ok + 2 >= ok_implicit);

    // Quadratic convergence from near the set: from an error of about 1e-2, the 1e-6
    // threshold is reached in at most 3 steps (a linear rate of 1/2 would need 14).
    let mut on = q0.clone();
    assert!(
        explicit
            .project(&model, &mut data, &mut on)
            .unwrap()
            .success
    );
    for _ in 0..10 {
        let v: Vec<f64> = (0..model.nv())
            .map(|_| rng.random_range(-2e-3..2e-3))
            .collect();
        let mut q = integrate(&model, &on, &v);
        let (phi, _) = explicit.evaluate(&model, &mut data, &q).unwrap();
        let r = explicit.project(&model, &mut data, &mut q).unwrap();
        assert!(
            r.success && r.iterations <= 3,
            "from error {:.1e}: {r:?}",
            phi.sqrt()
        );
    }
    // A configuration of the set whose explicit coordinates alone are moved (the box out of
    // the hand, the table off its lock) is back on the set by the substitution alone: no
    // Newton step, the other coordinates untouched.
    let b = model.joint(model.joint_id("box/root_joint").unwrap());
    for _ in 0..10 {
        let mut v = vec![0.0; model.nv()];
        for k in 0..6 {
            v[b.idx_v + k] = rng.random_range(-0.2..0.2);
            v[table_joint.idx_v + k] = rng.random_range(-0.2..0.2);
        }
        let mut q = integrate(&model, &on, &v);
        let r = explicit.project(&model, &mut data, &mut q).unwrap();
        assert!(r.success && r.iterations == 0, "{r:?}");
        let moved = |k: usize| tq.contains(&k) || (b.idx_q..b.idx_q + 7).contains(&k);
        assert!((0..q.len()).all(|k| moved(k) || q[k] == on[k]));
        assert!(set.is_satisfied(&model, &mut data, &q, &mut e));
    }
}

#[test]
fn path_projection_lets_a_held_box_sweep_faster_than_the_straight_path() {
    // The box in the UR5's hand while shoulder lift, elbow and wrist 1 (parallel axes) each
    // turn by 0.4 rad (the box stays within its bounds): the box turns by 1.2 rad and swings
    // at arm's length, while the
    // straight path between the two configurations (the box left at its start pose in the
    // end configuration) does not move it. The projected box increments are much longer
    // than the straight path's steps; the path is continuous all the same (the box is a
    // smooth function of the arm), and the progressive projection must not call it a jump.
    let model = build(&ur5_system());
    let contacts = ur5_contacts();
    let set = set_of(&model, &contacts, &[grasp("ur5/gripper", "box/handle")]);
    let mut data = Data::new(&model);
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut q0 = ur5_initial(&model);
    assert!(
        projector
            .project(&model, &mut data, &mut q0)
            .unwrap()
            .success
    );
    let mut q1 = q0.clone();
    for name in [
        "ur5/shoulder_lift_joint",
        "ur5/elbow_joint",
        "ur5/wrist_1_joint",
    ] {
        let j = model.joint(model.joint_id(name).unwrap());
        q1[j.idx_q] += 0.4;
    }
    let settings = PathProjectorSettings::default();
    let mut pp = PathProjector::new(&model, &set, settings).unwrap();
    let path = pp.project(&model, &mut data, &q0, &q1).unwrap();
    assert!(path.is_complete(), "{:?}", path.end);
    let length = agimus_runtime::model::configuration::distance(&model, &q0, &q1);
    let n = path.waypoints.len() - 1;
    let h = length / n as f64;
    let mut longest = 0.0_f64;
    for (a, b) in path.waypoints.iter().zip(&path.waypoints[1..]) {
        let step =
            agimus_runtime::model::configuration::distance(&model, a.as_slice(), b.as_slice());
        longest = longest.max(step);
        let x = relative(&model, b.as_slice(), "ur5/gripper", "box/handle");
        assert!(
            x.approx_eq(&agimus_runtime::math::Se3::identity(), 1e-9),
            "{x:?}"
        );
    }
    // The case is the one described: whole-configuration increments beyond K · h (the old
    // criterion would have stopped here), arm increments of h.
    assert!(
        longest > settings.discontinuity_factor * h,
        "longest increment {longest}, h {h}"
    );
}
