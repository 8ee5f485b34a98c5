//! Zero heap allocations per Newton step once a projector is set up: a counting global
//! allocator (this test binary has a single test, so no other thread allocates meanwhile)
//! counts the allocations of whole projections of the Talos grasp + placement + balance set
//! (several Newton steps each, with line searches) and of path projections' inner point
//! projections.

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_during;

#[path = "constraints_fixture.rs"]
mod fixture;

use agimus_runtime::artifact::{ConstraintKind, ContactDef};
use agimus_runtime::constraints::set_from_definitions;
use agimus_runtime::model::Data;
use agimus_runtime::planner::SUPPORT_INSET_M;
use agimus_runtime::solver::Projector;
use fixture::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn newton_steps_do_not_allocate() {
    let model = build(&talos_system());
    let contacts = vec![
        ContactDef {
            name: "box/bottom".into(),
            owner: "box".into(),
            link: "box/base_link".into(),
            points: TALOS_BOX_BOTTOM.to_vec(),
            normal: [0.0, 0.0, -1.0],
        },
        ContactDef {
            name: "box/top".into(),
            owner: "box".into(),
            link: "box/base_link".into(),
            points: TALOS_BOX_TOP.to_vec(),
            normal: [0.0, 0.0, 1.0],
        },
        ContactDef {
            name: "table/top".into(),
            owner: "table".into(),
            link: "table/base_link".into(),
            points: TALOS_TABLE_TOP.to_vec(),
            normal: [0.0, 0.0, 1.0],
        },
    ];
    let feet = vec![
        "talos/left_sole_link".to_string(),
        "talos/right_sole_link".to_string(),
    ];
    let defs = [
        def(
            "feet",
            ConstraintKind::BalanceFeet {
                robot: "talos".into(),
                feet: feet.clone(),
            },
        ),
        def(
            "com",
            ConstraintKind::BalanceCom {
                robot: "talos".into(),
                feet,
            },
        ),
        def(
            "table",
            ConstraintKind::LockedJoint {
                joint: "table/root_joint".into(),
            },
        ),
        def(
            "grasp",
            ConstraintKind::Grasp {
                gripper: "talos/left_gripper".into(),
                handle: "box/h1".into(),
                mask: [true; 6],
            },
        ),
        def(
            "place",
            ConstraintKind::Placement {
                object: "box".into(),
                object_contacts: vec!["box/bottom".into(), "box/top".into()],
                environment_contacts: vec!["table/top".into()],
                margin_m: 1e-4,
            },
        ),
    ];
    let q0 = talos_initial(&model);
    let mut data = Data::new(&model);
    let mut set = set_from_definitions(&model, &contacts, &defs, 1e-6, SUPPORT_INSET_M).unwrap();
    set.set_rhs_from_configuration(&model, &mut data, &q0)
        .unwrap();
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(51);
    let starts: Vec<Vec<f64>> = (0..10)
        .map(|_| {
            let mut q = q0.clone();
            for j in model.joints() {
                if j.nq == 1 {
                    q[j.idx_q] += rng.random_range(-0.2..0.2);
                }
            }
            q
        })
        .collect();
    let mut q = starts[0].clone();
    // Warm-up (nothing is lazily allocated, but be fair to the allocator).
    let _ = projector.project(&model, &mut data, &mut q).unwrap();
    let mut steps = 0;
    let allocations = allocations_during(|| {
        for start in &starts {
            q.copy_from_slice(start);
            let report = projector.project(&model, &mut data, &mut q).unwrap();
            steps += report.iterations;
        }
    });
    assert!(steps >= 10, "the projections took {steps} Newton steps");
    assert_eq!(
        allocations, 0,
        "{} allocations in {steps} Newton steps",
        allocations
    );
}
