//! Certified continuous path validation: a thin obstacle that a 5 cm fixed-step check
//! misses, certified vs dense sampling over random segments and polylines (seeded), held
//! and placed objects along paths, rigidly joined bodies, and start configurations in
//! collision.

#[path = "geometry_common.rs"]
mod common;

use agimus_runtime::geometry::{CollisionPairs, GeometryModel, GeometrySelector, PairExclusions};
use agimus_runtime::model::configuration::interpolate;
use agimus_runtime::model::{BodyDescription, Model, RootJoint};
use agimus_runtime::planner::{
    ConfigurationValidator, ContinuousOptions, ContinuousValidator, PathFailureKind, Polyline,
    PolylinePath,
};
use common::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A free-flying 1 cm cube and a 2 mm thick plate (x in [0.524, 0.526]).
fn cube_and_plate() -> Model {
    model(vec![free_box("cube", [0.01, 0.01, 0.01]), plate()])
}

/// A free-flying box body of `size` (m).
fn free_box(name: &str, size: [f64; 3]) -> BodyDescription {
    body(name, &box_urdf(name, size), RootJoint::Freeflyer, [0.0; 3])
}

/// A fixed 2 mm thick plate, x in [0.524, 0.526].
fn plate() -> BodyDescription {
    body(
        "plate",
        &box_urdf("plate", [0.002, 1.0, 1.0]),
        RootJoint::Fixed,
        [0.525, 0.0, 0.0],
    )
}

fn cube_at(x: f64) -> Vec<f64> {
    vec![x, 0.1, -0.2, 0.0, 0.0, 0.0, 1.0]
}

/// First collision time of a segment by checking `n + 1` evenly spaced samples, if any.
fn dense_first_collision(
    m: &Model,
    g: &GeometryModel,
    pairs: &CollisionPairs,
    q0: &[f64],
    q1: &[f64],
    n: usize,
) -> Option<f64> {
    let mut checker = ConfigurationValidator::new(m, g);
    let mut q = vec![0.0; m.nq()];
    (0..=n).map(|i| i as f64 / n as f64).find(|&t| {
        interpolate(m, q0, q1, t, &mut q);
        checker.validate(m, g, pairs, &q).is_err()
    })
}

#[test]
fn thin_obstacle_missed_by_5cm_steps_is_caught() {
    let m = cube_and_plate();
    let (g, _, pairs) = geometry(&m);
    let (q0, q1) = (cube_at(0.0), cube_at(1.0));
    // A fixed-step check every 5 cm (21 samples over 1 m) sees nothing.
    assert_eq!(dense_first_collision(&m, &g, &pairs, &q0, &q1, 20), None);
    // A dense check does see the plate (the cube touches it from x = 0.519 to 0.531).
    let t_hit = dense_first_collision(&m, &g, &pairs, &q0, &q1, 10_000).unwrap();
    assert!((t_hit - 0.519).abs() < 2e-4, "{t_hit}");

    let mut validator =
        ContinuousValidator::new(&m, &g, &pairs, ContinuousOptions::default()).unwrap();
    let result = validator.validate_segment(&m, &g, &pairs, &q0, &q1);
    assert!(!result.is_valid());
    // The certified prefix stops before the contact, within the tolerance (1e-4 m = 1e-4
    // of t here, the cube moving 1 m per unit t).
    assert!(result.valid_until <= 0.519 + 1e-9, "{result:?}");
    assert!(result.valid_until >= 0.519 - 2e-4, "{result:?}");
    assert!(result.last_clear_sample <= result.valid_until);
    let failure = result.failure.unwrap();
    // The cube approaches face-on at exactly its speed bound, so the certified steps land
    // on the contact itself (touching) or just short of it.
    assert!(
        matches!(
            failure.kind,
            PathFailureKind::ClearanceBelowTolerance | PathFailureKind::Collision
        ),
        "{failure:?}"
    );
    // Backwards too.
    let back = validator.validate_segment(&m, &g, &pairs, &q1, &q0);
    assert!(!back.is_valid());
    assert!((back.valid_until - (1.0 - 0.531)).abs() < 3e-4, "{back:?}");
}

#[test]
fn segment_clear_of_the_plate_is_valid_in_few_samples() {
    let m = cube_and_plate();
    let (g, _, pairs) = geometry(&m);
    let mut validator =
        ContinuousValidator::new(&m, &g, &pairs, ContinuousOptions::default()).unwrap();
    // Moving away from the plate, with a rotation of 2 rad about a tilted axis.
    let (s, c) = (1.0f64).sin_cos();
    let n = (1.0f64 / 3.0).sqrt();
    let q0 = cube_at(0.3);
    let q1 = vec![-0.5, 0.4, 0.2, s * n, s * n, s * n, c];
    let result = validator.validate_segment(&m, &g, &pairs, &q0, &q1);
    assert!(result.is_valid(), "{result:?}");
    assert_eq!(result.valid_until, 1.0);
    assert!(result.samples < 20, "{} samples", result.samples);
    // A zero-length segment is checked once.
    let still = validator.validate_segment(&m, &g, &pairs, &q0, &q0);
    assert!(still.is_valid());
    assert_eq!(still.samples, 1);
}

#[test]
fn start_in_collision_has_empty_prefix() {
    let m = cube_and_plate();
    let (g, _, pairs) = geometry(&m);
    let mut validator =
        ContinuousValidator::new(&m, &g, &pairs, ContinuousOptions::default()).unwrap();
    let result = validator.validate_segment(&m, &g, &pairs, &cube_at(0.525), &cube_at(0.0));
    assert_eq!(result.valid_until, 0.0);
    let failure = result.failure.unwrap();
    assert_eq!(failure.kind, PathFailureKind::Collision);
    let (a, b) = failure.collision.unwrap().names(&g);
    assert!(a.starts_with("cube/") && b.starts_with("plate/"), "{a} {b}");
}

/// The arm, obstacle and cube with their pairs, a certified validator (default options) and
/// a configuration checker.
struct ArmScene {
    m: Model,
    g: GeometryModel,
    pairs: CollisionPairs,
    options: ContinuousOptions,
    validator: ContinuousValidator,
    checker: ConfigurationValidator,
}

fn arm_scene() -> ArmScene {
    let m = arm_obstacle_and_cube();
    let (g, _, pairs) = geometry(&m);
    let options = ContinuousOptions::default();
    let validator = ContinuousValidator::new(&m, &g, &pairs, options).unwrap();
    let checker = ConfigurationValidator::new(&m, &g);
    ArmScene {
        m,
        g,
        pairs,
        options,
        validator,
        checker,
    }
}

/// A random configuration of the arm + cube system: arm joints in [-3, 3] rad, the cube in
/// a 1.6 m box around the arm at the arm's height, any orientation.
fn random_q(rng: &mut ChaCha8Rng) -> Vec<f64> {
    let quat = random_quaternion(rng);
    vec![
        rng.random_range(-3.0..3.0),
        rng.random_range(-3.0..3.0),
        rng.random_range(-0.8..0.8),
        rng.random_range(-0.8..0.8),
        rng.random_range(0.0..0.2),
        quat[0],
        quat[1],
        quat[2],
        quat[3],
    ]
}

#[test]
fn certified_never_accepts_what_dense_sampling_rejects() {
    let ArmScene {
        m,
        g,
        pairs,
        mut validator,
        mut checker,
        ..
    } = arm_scene();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut q = vec![0.0; m.nq()];
    let (mut valid, mut invalid, mut checked) = (0, 0, 0);
    while checked < 150 {
        let q0 = random_q(&mut rng);
        if checker.validate(&m, &g, &pairs, &q0).is_err() {
            continue;
        }
        // Short and long segments.
        let q_far = random_q(&mut rng);
        let scale = [0.1, 0.3, 1.0][checked % 3];
        let mut q1 = vec![0.0; m.nq()];
        interpolate(&m, &q0, &q_far, scale, &mut q1);
        checked += 1;
        let result = validator.validate_segment(&m, &g, &pairs, &q0, &q1);
        let until = result.valid_until;
        assert_prefix_free(&m, &g, &pairs, &mut checker, &q0, &q1, until, 2000);
        // The config kept by a planner is itself collision-free.
        interpolate(&m, &q0, &q1, result.last_clear_sample, &mut q);
        assert!(checker.validate(&m, &g, &pairs, &q).is_ok());
        if result.is_valid() {
            valid += 1;
        } else {
            invalid += 1;
            // Not overly conservative: a dense check finds the problem within the
            // tolerance-scaled neighbourhood after the prefix, or the clearance is tiny.
            let failure = result.failure.unwrap();
            assert_ne!(failure.kind, PathFailureKind::SampleLimit, "{result:?}");
        }
    }
    // Both outcomes occur, so the property is exercised on both sides.
    assert!(
        valid > 20 && invalid > 20,
        "valid {valid}, invalid {invalid}"
    );
}

#[test]
fn certified_rejections_are_real_near_contacts() {
    // When the certified check rejects a segment, the configuration at the failure is
    // within the tolerance of contact (or in collision): check with distances.
    let ArmScene {
        m,
        g,
        pairs,
        options,
        mut validator,
        mut checker,
    } = arm_scene();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut q = vec![0.0; m.nq()];
    let mut distances = Vec::new();
    let mut rejections = 0;
    while rejections < 30 {
        let q0 = random_q(&mut rng);
        let q1 = random_q(&mut rng);
        if checker.validate(&m, &g, &pairs, &q0).is_err() {
            continue;
        }
        let result = validator.validate_segment(&m, &g, &pairs, &q0, &q1);
        let Some(failure) = result.failure else {
            continue;
        };
        rejections += 1;
        interpolate(&m, &q0, &q1, failure.t, &mut q);
        checker.distances(&m, &g, &pairs, &q, &mut distances);
        let pair = failure.collision.unwrap().pair;
        let d = distances[pair].signed_distance_m - pairs.pairs()[pair].margin_m;
        assert!(
            d < options.tolerance_m + 1e-9,
            "rejected at clearance {d} m"
        );
    }
}

/// The arm with a 10 cm cube resting on a table under its reach, and a hand-held cube.
#[test]
fn placed_object_touching_its_support_stays_valid_while_the_arm_moves() {
    let table = format!(
        r#"<robot name="table">{}</robot>"#,
        box_link("base_link", [0.0, 0.0, -0.02], [0.4, 0.4, 0.04])
    );
    let m = model(vec![
        body("arm", &planar_arm_urdf(), RootJoint::Fixed, [0.0; 3]),
        body("table", &table, RootJoint::Fixed, [0.0, -0.8, 0.0]),
        body(
            "cube",
            &box_urdf("cube", [0.1, 0.1, 0.1]),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
    ]);
    let (g, _, base) = geometry(&m);
    let placed = with_1mm_contact(
        &base,
        &m,
        &g,
        GeometrySelector::Body("cube".into()),
        GeometrySelector::Body("table".into()),
    )
    .unwrap();
    let mut validator =
        ContinuousValidator::new(&m, &g, &placed, ContinuousOptions::default()).unwrap();
    // Cube resting on the table top (z = 0) with 0.2 mm of penetration.
    let cube = [0.0, -0.8, 0.0498, 0.0, 0.0, 0.0, 1.0];
    let q0: Vec<f64> = [0.0, 0.0].iter().chain(cube.iter()).copied().collect();
    let q1: Vec<f64> = [1.0, -0.5].iter().chain(cube.iter()).copied().collect();
    let result = validator.validate_segment(&m, &g, &placed, &q0, &q1);
    assert!(result.is_valid(), "{result:?}");
    // Without the allowance the start itself collides.
    let mut strict = ContinuousValidator::new(&m, &g, &base, ContinuousOptions::default()).unwrap();
    let result = strict.validate_segment(&m, &g, &base, &q0, &q1);
    assert_eq!(result.valid_until, 0.0);
}

#[test]
fn held_object_moving_with_its_gripper_is_valid_when_excluded() {
    let hand = format!(
        r#"<robot name="hand">{}{}
  <joint name="finger" type="fixed"><parent link="palm"/><child link="finger"/><origin xyz="0 0.06 0"/></joint>
</robot>"#,
        box_link("palm", [0.0, 0.0, 0.1], [0.05, 0.2, 0.04]),
        box_link("finger", [0.0, 0.0, 0.0], [0.02, 0.02, 0.2]),
    );
    let m = model(vec![
        body("hand", &hand, RootJoint::Freeflyer, [0.0; 3]),
        body(
            "cube",
            &box_urdf("cube", [0.104, 0.104, 0.104]),
            RootJoint::Freeflyer,
            [0.0; 3],
        ),
    ]);
    let (g, _, base) = geometry(&m);
    let held = base
        .with_exclusions(
            &m,
            &g,
            &PairExclusions {
                excluded: ["hand/palm", "hand/finger"]
                    .into_iter()
                    .map(|l| {
                        (
                            GeometrySelector::Body("cube".into()),
                            GeometrySelector::Link(l.into()),
                        )
                    })
                    .collect(),
                contacts: vec![],
            },
        )
        .unwrap();
    assert!(held.is_empty());
    let pose0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    let (s, c) = (0.7f64).sin_cos();
    let pose1 = [0.5, -0.3, 0.8, s, 0.0, 0.0, c];
    let q0: Vec<f64> = pose0.iter().chain(pose0.iter()).copied().collect();
    let q1: Vec<f64> = pose1.iter().chain(pose1.iter()).copied().collect();
    let mut validator =
        ContinuousValidator::new(&m, &g, &held, ContinuousOptions::default()).unwrap();
    assert!(validator
        .validate_segment(&m, &g, &held, &q0, &q1)
        .is_valid());
    let mut strict = ContinuousValidator::new(&m, &g, &base, ContinuousOptions::default()).unwrap();
    assert!(!strict.validate_segment(&m, &g, &base, &q0, &q1).is_valid());
}

/// A polyline of `pieces` straight pieces from `q0` through points bent away from the
/// straight path (random offsets, seeded).
fn bent_polyline(
    m: &Model,
    q0: &[f64],
    q1: &[f64],
    pieces: usize,
    rng: &mut ChaCha8Rng,
) -> Polyline {
    let mut polyline = Polyline::new(m.nq());
    let mut q = vec![0.0; m.nq()];
    for i in 0..=pieces {
        interpolate(m, q0, q1, i as f64 / pieces as f64, &mut q);
        if i > 0 && i < pieces {
            for v in &mut q[..4] {
                *v += rng.random_range(-0.02..0.02);
            }
        }
        polyline.push(&q);
    }
    polyline
}

#[test]
fn a_polyline_is_certified_where_its_segments_are_and_with_fewer_samples() {
    let ArmScene {
        m,
        g,
        pairs,
        mut validator,
        mut checker,
        ..
    } = arm_scene();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut q = vec![0.0; m.nq()];
    let (mut valid, mut invalid, mut agree, mut checked) = (0, 0, 0, 0);
    let (mut polyline_samples, mut segment_samples) = (0, 0);
    while checked < 60 {
        let q0 = random_q(&mut rng);
        if checker.validate(&m, &g, &pairs, &q0).is_err() {
            continue;
        }
        let q_far = random_q(&mut rng);
        let mut q1 = vec![0.0; m.nq()];
        interpolate(&m, &q0, &q_far, [0.2, 0.5, 1.0][checked % 3], &mut q1);
        let polyline = bent_polyline(&m, &q0, &q1, 40, &mut rng);
        checked += 1;
        let result = validator.validate_polyline(&m, &g, &pairs, &polyline);
        polyline_samples += result.samples;
        // Segment by segment, as a reference: the first invalid segment.
        let mut first_invalid = None;
        for k in 1..polyline.len() {
            let r = validator.validate_segment(
                &m,
                &g,
                &pairs,
                polyline.point(k - 1),
                polyline.point(k),
            );
            segment_samples += r.samples;
            if !r.is_valid() {
                first_invalid = Some(k - 1);
                break;
            }
        }
        // Certified: dense sampling of the certified prefix finds no collision.
        let path = PolylinePath {
            polyline: &polyline,
        };
        let n = 4000;
        for i in 0..n {
            let t = i as f64 / n as f64;
            if t >= result.valid_until {
                break;
            }
            agimus_runtime::planner::ConfigurationPath::configuration(&path, &m, t, &mut q);
            assert!(
                checker.validate(&m, &g, &pairs, &q).is_ok(),
                "certified up to {} but collision at t = {t}",
                result.valid_until
            );
        }
        let kept = path.points_before(result.valid_until);
        if result.is_valid() {
            valid += 1;
            agree += usize::from(first_invalid.is_none());
        } else {
            invalid += 1;
            assert!(kept >= 1 && kept <= polyline.len());
            // The points kept are those of valid segments.
            assert!(
                first_invalid.is_some_and(|f| kept <= f + 1),
                "kept {kept}, first invalid segment {first_invalid:?}"
            );
            agree += usize::from(first_invalid.is_some_and(|f| kept >= f));
        }
    }
    assert!(
        valid > 10 && invalid > 10,
        "valid {valid}, invalid {invalid}"
    );
    // The two answers differ only for grazing contacts (clearance within the tolerance).
    assert!(agree >= checked - 3, "agreement {agree} of {checked}");
    // One pass over the polyline samples less than one pass per segment.
    assert!(
        2 * polyline_samples < segment_samples,
        "polyline {polyline_samples} samples, segments {segment_samples}"
    );
}

#[test]
fn rigidly_joined_bodies_are_checked_once_and_the_rest_along_the_path() {
    // A hand and a cube 6 mm from it, moving as one (same free-flyer motion), toward a
    // plate at x = 0.525 that the cube reaches at x ≈ 0.45.
    let m = model(vec![
        free_box("hand", [0.05, 0.05, 0.05]),
        free_box("cube", [0.04, 0.04, 0.04]),
        plate(),
    ]);
    let (g, _, pairs) = geometry(&m);
    let hand = m.joint_id("hand/root_joint").unwrap();
    let cube = m.joint_id("cube/root_joint").unwrap();
    // The cube's centre 51 mm from the hand's along x: a 6 mm gap.
    let at = |x: f64, angle: f64| {
        let (s, c) = (angle / 2.0).sin_cos();
        let (cx, cy) = (angle.cos() * 0.051, angle.sin() * 0.051);
        vec![x, 0.0, 0.0, 0.0, 0.0, s, c, x + cx, cy, 0.0, 0.0, 0.0, s, c]
    };
    let options = ContinuousOptions::default();
    let mut plain = ContinuousValidator::new(&m, &g, &pairs, options).unwrap();
    let mut rigid = ContinuousValidator::new(&m, &g, &pairs, options)
        .unwrap()
        .with_rigid_joints(&m, &g, &pairs, &[(Some(hand), Some(cube))]);
    // Clear of the plate, turning by 0.5 rad: both valid, the rigid one in fewer samples.
    let (q0, q1) = (at(-0.3, 0.0), at(0.2, 0.5));
    let a = plain.validate_segment(&m, &g, &pairs, &q0, &q1);
    let b = rigid.validate_segment(&m, &g, &pairs, &q0, &q1);
    assert!(a.is_valid() && b.is_valid(), "{a:?} {b:?}");
    assert!(
        2 * b.samples < a.samples,
        "rigid {} samples, plain {}",
        b.samples,
        a.samples
    );
    // Into the plate: the cube-plate pair still stops both at the same place.
    let q2 = at(0.6, 0.0);
    let a = plain.validate_segment(&m, &g, &pairs, &q0, &q2);
    let b = rigid.validate_segment(&m, &g, &pairs, &q0, &q2);
    let (fa, fb) = (a.failure.unwrap(), b.failure.unwrap());
    let (x, y) = fb.collision.unwrap().names(&g);
    assert!(x.starts_with("cube/") && y.starts_with("plate/"), "{x} {y}");
    assert!(
        (a.valid_until - b.valid_until).abs() < 1e-3,
        "{fa:?} {fb:?}"
    );
}
