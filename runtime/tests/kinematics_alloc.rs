//! Forward kinematics, frame placements, frame Jacobians, the centre of mass and its
//! Jacobian, and the configuration operations do not allocate once the `Data` exists:
//! counted by a global allocator wrapper (this test binary only).

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_during;
#[path = "support/reference_model.rs"]
mod reference_model;
use reference_model::reference_model;

use agimus_runtime::model::configuration::{
    difference, integrate, interpolate, random_configuration,
};
use agimus_runtime::model::{
    center_of_mass, compute_frame_jacobian, forward_kinematics, jacobian_center_of_mass,
    update_frame_placements, Data, ReferenceFrame, RootJoint,
};
use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn kinematics_do_not_allocate() {
    let model = reference_model(
        "talos",
        "talos_reduced.urdf",
        RootJoint::Freeflyer,
        Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 1.5]]),
    );
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut q = vec![0.0; model.nq()];
    let mut q1 = vec![0.0; model.nq()];
    let mut out = vec![0.0; model.nq()];
    let mut v = vec![0.0; model.nv()];
    let mut j = DMatrix::zeros(6, model.nv());
    let mut jc = DMatrix::zeros(3, model.nv());
    let frame = model.frame_id("talos/gripper_left_base_link").unwrap();
    random_configuration(&model, &mut rng, &mut q1).unwrap();

    let n = allocations_during(|| {
        for _ in 0..100 {
            random_configuration(&model, &mut rng, &mut q).unwrap();
            forward_kinematics(&model, &mut data, &q);
            update_frame_placements(&model, &mut data);
            for rf in [
                ReferenceFrame::World,
                ReferenceFrame::Local,
                ReferenceFrame::LocalWorldAligned,
            ] {
                compute_frame_jacobian(&model, &mut data, &q, frame, rf, &mut j);
            }
            let _ = center_of_mass(&model, &mut data, &q);
            let _ = jacobian_center_of_mass(&model, &mut data, &q, &mut jc);
            difference(&model, &q, &q1, &mut v);
            integrate(&model, &q, &v, &mut out);
            interpolate(&model, &q, &q1, 0.3, &mut out);
        }
    });
    assert_eq!(n, 0, "{n} allocations in the kinematics loop");
    // The counter does see allocations.
    let seen = allocations_during(|| {
        let v = std::hint::black_box(vec![1u8; 16]);
        drop(v);
    });
    assert!(seen >= 1);
}
