//! Forward kinematics, LOCAL_WORLD_ALIGNED frame Jacobians and centre of mass against
//! Pinocchio 4.1 (../shared/pinocchio-reference/fk_reference.json), to 1e-9.
//!
//! The reference meshes are not shipped, so the models are built with
//! `MeshPolicy::Describe` (geometry is only described).

use std::path::PathBuf;

use agimus_runtime::model::{
    center_of_mass, compute_frame_jacobian, forward_kinematics, update_frame_placements, Data,
    Model, ReferenceFrame, RootJoint,
};
use nalgebra::DMatrix;
use serde_json::Value;

#[path = "support/reference_model.rs"]
mod reference_model;
use reference_model::reference_model;

const TOL: f64 = 1e-9;

fn shared() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(shared().join("pinocchio-reference/fk_reference.json"))
        .expect("reference file");
    serde_json::from_str(&text).expect("reference JSON")
}

fn build(body: &str, file: &str, root: RootJoint) -> Model {
    reference_model(body, file, root, None)
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn check_robot(key: &str, body: &str, model: &Model) {
    let r = &reference()["robots"][key];
    assert_eq!(model.nq() as u64, r["nq"].as_u64().unwrap());
    assert_eq!(model.nv() as u64, r["nv"].as_u64().unwrap());
    // Joint order and offsets as Pinocchio.
    for j in r["joints"].as_array().unwrap() {
        let name = format!("{body}/{}", j["name"].as_str().unwrap());
        let id = model
            .joint_id(&name)
            .unwrap_or_else(|| panic!("joint {name}"));
        let joint = model.joint(id);
        assert_eq!(
            joint.idx_q as u64,
            j["idx_q"].as_u64().unwrap(),
            "{name} idx_q"
        );
        assert_eq!(
            joint.idx_v as u64,
            j["idx_v"].as_u64().unwrap(),
            "{name} idx_v"
        );
        if joint.nq == 1 {
            let lower = floats(&j["lower"]);
            let upper = floats(&j["upper"]);
            assert_eq!(model.lower_limits()[joint.idx_q], lower[0]);
            assert_eq!(model.upper_limits()[joint.idx_q], upper[0]);
        }
    }
    let mass = r["total_mass"].as_f64().unwrap();
    // The reference sums every link, the fixed base link of the UR5 included.
    let body_mass = model.bodies()[0].mass;
    assert!(
        (body_mass - mass).abs() < 1e-9,
        "mass {body_mass} vs {mass}"
    );

    let mut data = Data::new(model);
    let jac_frame = r["jacobian_frame"].as_str().unwrap();
    let jac_id = model.frame_id(&format!("{body}/{jac_frame}")).unwrap();
    let mut j = DMatrix::zeros(6, model.nv());
    for (k, s) in r["samples"].as_array().unwrap().iter().enumerate() {
        let q = floats(&s["q"]);
        forward_kinematics(model, &mut data, &q);
        update_frame_placements(model, &mut data);
        for (fname, f) in s["frames"].as_object().unwrap() {
            let id = model.frame_id(&format!("{body}/{fname}")).unwrap();
            let x = &data.frame_placements[id.index()];
            let t = floats(&f["translation"]);
            for a in 0..3 {
                assert!(
                    (x.translation[a] - t[a]).abs() < TOL,
                    "{key} sample {k} {fname} t[{a}]: {} vs {}",
                    x.translation[a],
                    t[a]
                );
                let row = floats(&f["rotation"][a]);
                for (b, expected) in row.iter().enumerate().take(3) {
                    assert!(
                        (x.rotation[(a, b)] - expected).abs() < TOL,
                        "{key} sample {k} {fname} R[{a}][{b}]"
                    );
                }
            }
        }
        compute_frame_jacobian(
            model,
            &mut data,
            &q,
            jac_id,
            ReferenceFrame::LocalWorldAligned,
            &mut j,
        );
        let jr = &s[format!("jacobian_{jac_frame}_LOCAL_WORLD_ALIGNED").as_str()];
        for a in 0..6 {
            let row = floats(&jr[a]);
            assert_eq!(row.len(), model.nv());
            for b in 0..model.nv() {
                assert!(
                    (j[(a, b)] - row[b]).abs() < TOL,
                    "{key} sample {k} J[{a}][{b}]: {} vs {}",
                    j[(a, b)],
                    row[b]
                );
            }
        }
        if let Some(c) = s.get("com") {
            let c = floats(c);
            let com = center_of_mass(model, &mut data, &q);
            for a in 0..3 {
                assert!(
                    (com[a] - c[a]).abs() < TOL,
                    "{key} sample {k} com[{a}]: {} vs {}",
                    com[a],
                    c[a]
                );
            }
        }
    }
}

#[test]
fn ur5_matches_pinocchio() {
    let model = build("ur5", "ur5_robot.urdf", RootJoint::Fixed);
    check_robot("ur5", "ur5", &model);
}

#[test]
fn talos_freeflyer_matches_pinocchio() {
    let model = build("talos", "talos_reduced.urdf", RootJoint::Freeflyer);
    assert_eq!((model.nq(), model.nv()), (39, 38));
    check_robot("talos_reduced", "talos", &model);
}
