//! A model of one of the URDF files under `shared/reference-models` alone in its system,
//! its mesh geometry described rather than loaded: the fixture of the kinematics tests that
//! include this module (`#[path = "support/reference_model.rs"] mod reference_model;`).

use std::path::PathBuf;

use agimus_runtime::math::Pose;
use agimus_runtime::model::{
    BodyDescription, BuildOptions, MeshPolicy, Model, PackageResolver, RootJoint,
    SystemDescription, UrdfSource,
};

/// The model of `shared/reference-models/FILE` as the one body `body` on `root`, its
/// root translation within `translation_bounds` (x, y, z ranges) when given.
pub fn reference_model(
    body: &str,
    file: &str,
    root: RootJoint,
    translation_bounds: Option<[[f64; 2]; 3]>,
) -> Model {
    let shared = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared");
    let system = SystemDescription {
        bodies: vec![BodyDescription {
            name: body.to_owned(),
            urdf: UrdfSource::File(shared.join("reference-models").join(file)),
            srdf: None,
            root_joint: root,
            base_pose: Pose::IDENTITY,
            extra_frames: Vec::new(),
            translation_bounds,
            collision: Default::default(),
        }],
    };
    let options = BuildOptions {
        mesh_policy: MeshPolicy::Describe,
    };
    Model::build_with_options(&system, &PackageResolver::new(), &options)
        .expect("reference model builds")
}
