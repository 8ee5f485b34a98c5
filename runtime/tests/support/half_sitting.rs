//! Talos's `half_sitting` group state, read from the SRDF of its body: shared by the
//! constraint and the control fixtures (`#[path = "support/half_sitting.rs"] mod
//! half_sitting;`), which place the rest of the system themselves.

use agimus_runtime::model::Model;

/// The neutral configuration of `model` with the joints of its body `talos` at the
/// `half_sitting` state of that body's SRDF (the joints the state names with as many values
/// as they have coordinates).
pub fn half_sitting(model: &Model) -> Vec<f64> {
    let mut q = model.neutral().as_slice().to_vec();
    let talos = &model.bodies()[model.body_id("talos").unwrap().index()];
    let srdf = talos.srdf.as_ref().expect("talos has an SRDF");
    let state = srdf
        .group_states
        .iter()
        .find(|s| s.name == "half_sitting")
        .expect("half_sitting");
    for jv in &state.joints {
        if let Some(id) = model.joint_id(&format!("talos/{}", jv.joint)) {
            let j = model.joint(id);
            if j.nq == jv.values.len() {
                q[j.idx_q..j.idx_q + j.nq].copy_from_slice(&jv.values);
            }
        }
    }
    q
}
