//! Shared helpers of the geometry and validation tests (included with `#[path]`; compiled
//! alone it holds no test): small systems from URDF strings and joint placements from q.

#![allow(dead_code, non_snake_case)]

use agimus_runtime::geometry::{
    CollisionPairs, ContactAllowance, GeometryData, GeometryError, GeometryModel, GeometrySelector,
    PairExclusions,
};
use agimus_runtime::math::{Pose, Se3};
use agimus_runtime::model::{
    BodyDescription, Model, PackageResolver, RootJoint, SystemDescription, UrdfSource,
};

/// A body from URDF text.
pub fn body(name: &str, urdf: &str, root_joint: RootJoint, xyz: [f64; 3]) -> BodyDescription {
    BodyDescription {
        name: name.to_string(),
        urdf: UrdfSource::Text(urdf.to_string()),
        srdf: None,
        root_joint,
        base_pose: Pose {
            xyz,
            quat_xyzw: [0.0, 0.0, 0.0, 1.0],
        },
        extra_frames: Vec::new(),
        translation_bounds: None,
        collision: Default::default(),
    }
}

/// Builds the model of the bodies.
pub fn model(bodies: Vec<BodyDescription>) -> Model {
    Model::build(&SystemDescription { bodies }, &PackageResolver::new()).unwrap()
}

/// World placements of every joint for configuration `q`, computed here independently of
/// the model's own forward kinematics: `X_WJ = X_WP · X_PJ · X_J(q)`.
pub fn joint_placements(model: &Model, q: &[f64]) -> Vec<Se3> {
    let mut out: Vec<Se3> = Vec::with_capacity(model.joints().len());
    for joint in model.joints() {
        let motion = match joint.mimic {
            Some(m) => {
                let target = model.joint(m.joint);
                joint
                    .kind
                    .transform(&[m.multiplier * q[target.idx_q] + m.offset])
            }
            None => joint
                .kind
                .transform(&q[joint.idx_q..joint.idx_q + joint.nq]),
        };
        let X_WP = joint.parent.map(|p| out[p.index()]).unwrap_or_default();
        out.push(X_WP * joint.placement * motion);
    }
    out
}

/// Geometry model, data and base pairs of a model.
pub fn geometry(model: &Model) -> (GeometryModel, GeometryData, CollisionPairs) {
    let g = GeometryModel::build(model).unwrap();
    let d = GeometryData::new(&g);
    let p = CollisionPairs::base(model, &g);
    (g, d, p)
}

/// Updates `data` for configuration `q`.
pub fn place(model: &Model, g: &GeometryModel, data: &mut GeometryData, q: &[f64]) {
    data.update_from_joint_placements(g, &joint_placements(model, q));
}

/// A box link element.
pub fn box_link(name: &str, xyz: [f64; 3], size: [f64; 3]) -> String {
    format!(
        r#"<link name="{name}"><collision><origin xyz="{} {} {}"/><geometry><box size="{} {} {}"/></geometry></collision></link>"#,
        xyz[0], xyz[1], xyz[2], size[0], size[1], size[2]
    )
}

/// A two-link planar arm: `base_link` (10 cm cube at the origin), `joint1` (revolute z at
/// z = 0.1) moving `link1` (a 0.5 m bar along x), `joint2` (revolute z at x = 0.5 of link1)
/// moving `link2` (a 0.4 m bar along x). Bars are 6 cm thick.
pub fn planar_arm_urdf() -> String {
    format!(
        r#"<robot name="arm">
  {}
  {}
  {}
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
</robot>"#,
        box_link("base_link", [0.0, 0.0, 0.0], [0.1, 0.1, 0.1]),
        box_link("link1", [0.25, 0.0, 0.0], [0.5, 0.06, 0.06]),
        box_link("link2", [0.2, 0.0, 0.0], [0.4, 0.06, 0.06]),
    )
}

/// A single-link body with one box geometry centred on the link frame.
pub fn box_urdf(name: &str, size: [f64; 3]) -> String {
    format!(
        r#"<robot name="{name}">{}</robot>"#,
        box_link("base_link", [0.0, 0.0, 0.0], size)
    )
}

/// The planar arm at the origin and a fixed 0.1 × 0.1 × 0.6 m obstacle centred at
/// `obstacle_xyz`.
pub fn arm_and_obstacle_bodies(obstacle_xyz: [f64; 3]) -> Vec<BodyDescription> {
    vec![
        body("arm", &planar_arm_urdf(), RootJoint::Fixed, [0.0; 3]),
        body(
            "obstacle",
            &box_urdf("obstacle", [0.1, 0.1, 0.6]),
            RootJoint::Fixed,
            obstacle_xyz,
        ),
    ]
}

/// The planar arm at the origin, the obstacle centred at (0.6, 0.3, 0.1) and a free-flying
/// 8 cm cube.
pub fn arm_obstacle_and_cube() -> Model {
    let mut bodies = arm_and_obstacle_bodies([0.6, 0.3, 0.1]);
    bodies.push(body(
        "cube",
        &box_urdf("cube", [0.08, 0.08, 0.08]),
        RootJoint::Freeflyer,
        [0.0; 3],
    ));
    model(bodies)
}

/// `pairs` with one contact allowance, `a` against `b` down to 1 mm of penetration, and
/// no pair excluded.
pub fn with_1mm_contact(
    pairs: &CollisionPairs,
    model: &Model,
    g: &GeometryModel,
    a: GeometrySelector,
    b: GeometrySelector,
) -> Result<CollisionPairs, GeometryError> {
    pairs.with_exclusions(
        model,
        g,
        &PairExclusions {
            excluded: vec![],
            contacts: vec![ContactAllowance {
                a,
                b,
                allowed_penetration_m: 1e-3,
            }],
        },
    )
}

/// A random unit quaternion (x, y, z, w): a normalised sample of the cube [-1, 1]^4.
pub fn random_quaternion(rng: &mut impl rand::Rng) -> [f64; 4] {
    let mut quat: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
    let n = quat.iter().map(|c| c * c).sum::<f64>().sqrt().max(1e-9);
    for c in &mut quat {
        *c /= n;
    }
    quat
}

/// Asserts that none of `n + 1` evenly spaced samples of the segment `q0 -> q1` before
/// `valid_until` (the certified prefix) collides for `pairs`.
#[allow(clippy::too_many_arguments)]
pub fn assert_prefix_free(
    m: &Model,
    g: &GeometryModel,
    pairs: &CollisionPairs,
    checker: &mut agimus_runtime::planner::ConfigurationValidator,
    q0: &[f64],
    q1: &[f64],
    valid_until: f64,
    n: usize,
) {
    let mut q = vec![0.0; m.nq()];
    for i in 0..=n {
        let t = i as f64 / n as f64;
        if t >= valid_until {
            break;
        }
        agimus_runtime::model::configuration::interpolate(m, q0, q1, t, &mut q);
        assert!(
            checker.validate(m, g, pairs, &q).is_ok(),
            "certified valid up to {valid_until} but collision at t = {t} (q0 {q0:?}, q1 {q1:?})"
        );
    }
}
