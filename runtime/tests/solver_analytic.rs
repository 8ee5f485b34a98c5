//! The Newton-Raphson projector and the path projector on analytic functions of a point
//! `(x, y, z)` of ℝ³ (a robot of three orthogonal prismatic joints): circle, sphere, the
//! intersection of a sphere and a plane, priority levels, joint limits, and a constraint
//! with a fold for the discontinuity detection of the path projector.

use std::sync::Arc;

use agimus_runtime::constraints::{
    Constraint, ConstraintSet, DifferentiableFunction, Requirements, Workspace,
};
use agimus_runtime::model::{
    BodyDescription, Data, Model, PackageResolver, RootJoint, SystemDescription, UrdfSource,
};
use agimus_runtime::solver::{
    FailureReason, PathEnd, PathProjector, PathProjectorSettings, Projector, ProjectorSettings,
};
use nalgebra::DMatrixViewMut;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn point_robot(x_limit: f64) -> Model {
    let urdf = format!(
        r#"<robot name="point">
  <link name="base"/><link name="lx"/><link name="ly"/>
  <link name="lz"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="x" type="prismatic"><parent link="base"/><child link="lx"/><axis xyz="1 0 0"/><limit lower="-{x_limit}" upper="{x_limit}" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="lx"/><child link="ly"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="ly"/><child link="lz"/><axis xyz="0 0 1"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
</robot>"#
    );
    let system = SystemDescription {
        bodies: vec![BodyDescription {
            name: "point".into(),
            urdf: UrdfSource::Text(urdf),
            srdf: None,
            root_joint: RootJoint::Fixed,
            base_pose: Default::default(),
            extra_frames: Vec::new(),
            translation_bounds: None,
            collision: Default::default(),
        }],
    };
    Model::build(&system, &PackageResolver::new()).unwrap()
}

/// Analytic scalar functions of `p = (x, y, z) = q`.
#[derive(Debug, Clone, Copy)]
enum Shape {
    /// `x² + y² - r²`.
    Circle(f64),
    /// `x² + y² + z² - r²`.
    Sphere(f64),
    /// `n · p - c`.
    Plane([f64; 3], f64),
    /// `y² - 1/4`: the map `y ↦ y²` folds the line at `y = 0`, where the Jacobian vanishes;
    /// the solutions are the planes `y = ±1/2`.
    Fold,
}

#[derive(Debug)]
struct Analytic {
    name: &'static str,
    shape: Shape,
}

impl Analytic {
    fn constraint(name: &'static str, shape: Shape) -> Constraint {
        Constraint::new(Arc::new(Analytic { name, shape }))
    }

    fn gradient(&self, q: &[f64]) -> [f64; 3] {
        match self.shape {
            Shape::Circle(_) => [2.0 * q[0], 2.0 * q[1], 0.0],
            Shape::Sphere(_) => [2.0 * q[0], 2.0 * q[1], 2.0 * q[2]],
            Shape::Plane(n, _) => n,
            Shape::Fold => [0.0, 2.0 * q[1], 0.0],
        }
    }
}

impl DifferentiableFunction for Analytic {
    fn name(&self) -> &str {
        self.name
    }
    fn value_size(&self) -> usize {
        1
    }
    fn error_size(&self) -> usize {
        1
    }
    fn nv(&self) -> usize {
        3
    }
    fn requirements(&self) -> Requirements {
        Requirements::default()
    }
    fn value(&self, _: &Model, _: &Data, q: &[f64], value: &mut [f64]) {
        value[0] = match self.shape {
            Shape::Circle(r) => q[0] * q[0] + q[1] * q[1] - r * r,
            Shape::Sphere(r) => q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - r * r,
            Shape::Plane(n, c) => n[0] * q[0] + n[1] * q[1] + n[2] * q[2] - c,
            Shape::Fold => q[1] * q[1] - 0.25,
        };
    }
    fn jacobian(
        &self,
        _: &Model,
        _: &Data,
        q: &[f64],
        _: &[f64],
        _: &mut Workspace,
        mut jacobian: DMatrixViewMut<'_, f64>,
    ) {
        let g = self.gradient(q);
        for k in 0..3 {
            jacobian[(0, k)] = g[k];
        }
    }
}

/// A constraint set of one level of the given threshold holding the given analytic
/// constraints, pushed in order.
fn one_level(
    model: &Model,
    threshold: f64,
    constraints: &[(&'static str, Shape)],
) -> ConstraintSet {
    let mut set = ConstraintSet::new(model);
    let l = set.add_level(threshold);
    for &(name, shape) in constraints {
        set.push(l, Analytic::constraint(name, shape)).unwrap();
    }
    set
}

fn random_point(rng: &mut ChaCha8Rng, half_width: f64) -> Vec<f64> {
    (0..3)
        .map(|_| rng.random_range(-half_width..half_width))
        .collect()
}

#[test]
fn circle_from_random_starts() {
    let model = point_robot(10.0);
    let set = one_level(&model, 1e-10, &[("circle", Shape::Circle(1.0))]);
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..50 {
        let mut q = random_point(&mut rng, 2.0);
        let z0 = q[2];
        let report = projector.project(&model, &mut data, &mut q).unwrap();
        assert!(report.success, "{report:?} from {q:?}");
        let r = (q[0] * q[0] + q[1] * q[1]).sqrt();
        assert!((r - 1.0).abs() < 1e-10);
        // The minimum-norm Newton step never moves z (its gradient component is zero).
        assert_eq!(q[2], z0);
        assert!(report.iterations <= 12, "{report:?}");
        assert!(projector.residuals()[0] <= 1e-10);
    }
}

#[test]
fn newton_converges_quadratically_near_the_sphere() {
    let model = point_robot(10.0);
    let set = one_level(&model, 1e-14, &[("sphere", Shape::Sphere(2.0))]);
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut data = Data::new(&model);
    // Start 1 % off the sphere along the radius: Newton on r² - 4 converges in a few steps.
    let mut q = vec![1.212, -0.808, 1.01];
    let report = projector.project(&model, &mut data, &mut q).unwrap();
    assert!(report.success && report.iterations <= 4, "{report:?}");
    let r = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    assert!((r - 2.0).abs() < 1e-14);
    // The step is along the gradient: the direction is unchanged.
    let dir = [1.212 / 1.802_2, -0.808 / 1.802_2, 1.01 / 1.802_2];
    let norm_start = (1.212f64.powi(2) + 0.808f64.powi(2) + 1.01f64.powi(2)).sqrt();
    for k in 0..3 {
        let expected = [1.212, -0.808, 1.01][k] / norm_start * 2.0;
        assert!((q[k] - expected).abs() < 1e-12, "{q:?}");
        let _ = dir;
    }
}

#[test]
fn intersection_of_sphere_and_plane_in_one_level() {
    let model = point_robot(10.0);
    let set = one_level(
        &model,
        1e-10,
        &[
            ("sphere", Shape::Sphere(1.0)),
            ("plane", Shape::Plane([0.0, 0.0, 1.0], 0.6)),
        ],
    );
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut successes = 0;
    for _ in 0..50 {
        let mut q = random_point(&mut rng, 2.0);
        let report = projector.project(&model, &mut data, &mut q).unwrap();
        if report.success {
            successes += 1;
            assert!((q[2] - 0.6).abs() < 1e-9);
            assert!(((q[0] * q[0] + q[1] * q[1]).sqrt() - 0.8).abs() < 1e-9);
        }
    }
    // Only starts on the z axis (measure zero) are singular.
    assert_eq!(successes, 50);
}

#[test]
fn lower_priority_level_is_solved_in_the_null_space_of_the_higher() {
    let model = point_robot(10.0);
    // Level 0: the sphere r = 1; level 1: the plane x = 2, which misses the sphere.
    let mut set = ConstraintSet::new(&model);
    let l0 = set.add_level(1e-10);
    let l1 = set.add_level(1e-10);
    set.push(l0, Analytic::constraint("sphere", Shape::Sphere(1.0)))
        .unwrap();
    set.push(
        l1,
        Analytic::constraint("x = 2", Shape::Plane([1.0, 0.0, 0.0], 2.0)),
    )
    .unwrap();
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut data = Data::new(&model);
    let mut q = vec![0.3, 0.5, -0.4];
    let report = projector.project(&model, &mut data, &mut q).unwrap();
    assert!(!report.success);
    assert_eq!(
        report.worst_level,
        Some(1),
        "{report:?} {q:?} {:?}",
        projector.residuals()
    );
    assert!(matches!(
        report.failure,
        Some(FailureReason::NoDescent | FailureReason::MaxIterations | FailureReason::Stalled)
    ));
    // The higher level holds whatever the lower asks.
    assert!(
        projector.residuals()[0] < 1e-8,
        "{:?}",
        projector.residuals()
    );
    assert!(q[0] > 0.9, "x pushed towards 2 along the sphere: {q:?}");

    // Compatible levels: sphere ≻ plane z = 0.6 ≻ plane x = y: solved exactly.
    let mut set = ConstraintSet::new(&model);
    for (name, shape) in [
        ("sphere", Shape::Sphere(1.0)),
        ("z = 0.6", Shape::Plane([0.0, 0.0, 1.0], 0.6)),
        ("x = y", Shape::Plane([1.0, -1.0, 0.0], 0.0)),
    ] {
        let l = set.add_level(1e-10);
        set.push(l, Analytic::constraint(name, shape)).unwrap();
    }
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut q = vec![0.9, 0.1, 0.1];
    let report = projector.project(&model, &mut data, &mut q).unwrap();
    assert!(report.success, "{report:?}");
    let s = 0.8 / 2f64.sqrt();
    assert!((q[0] - s).abs() < 1e-9 && (q[1] - s).abs() < 1e-9 && (q[2] - 0.6).abs() < 1e-9);
}

#[test]
fn joint_limits_are_respected() {
    // x ∈ [-0.5, 0.5]: the circle r = 1 is only reachable with |y| ≥ √0.75.
    let model = point_robot(0.5);
    let set = one_level(&model, 1e-10, &[("circle", Shape::Circle(1.0))]);
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..30 {
        // Starts to the right of the allowed strip, where the unconstrained Newton step would
        // push x beyond 0.5.
        let mut q = vec![rng.random_range(0.3..0.5), rng.random_range(-0.2..0.2), 0.0];
        let report = projector.project(&model, &mut data, &mut q).unwrap();
        assert!(report.success, "{report:?}");
        assert!(q[0] <= 0.5 && q[0] >= -0.5, "{q:?}");
        assert!((q[0] * q[0] + q[1] * q[1] - 1.0).abs() < 1e-9);
    }
    // A start outside the bounds is clamped first (not at y = 0, where the circle's
    // gradient is along x only and x is on its bound: no direction would be left).
    let mut q = vec![3.0, 0.1, 0.0];
    let report = projector.project(&model, &mut data, &mut q).unwrap();
    assert!(report.success && q[0] <= 0.5);
}

#[test]
fn a_step_pushing_a_joint_out_slides_along_its_bound() {
    // x + y = 1.25 from (0.5, 0, 0) with x ≤ 0.5: the minimum-norm step (0.375, 0.375, 0)
    // would push x out; held on its bound, the step is (0, 0.75, 0) and solves the linear
    // constraint at once. (Clamping the free step instead would leave y = 0.375 and need
    // more steps.)
    let model = point_robot(0.5);
    let set = one_level(
        &model,
        1e-12,
        &[("plane", Shape::Plane([1.0, 1.0, 0.0], 1.25))],
    );
    let mut projector = Projector::new(&model, &set).unwrap();
    let mut data = Data::new(&model);
    let mut q = vec![0.5, 0.0, 0.0];
    let report = projector.project(&model, &mut data, &mut q).unwrap();
    assert!(report.success, "{report:?}");
    assert_eq!(report.iterations, 1);
    assert_eq!(q[0], 0.5);
    assert!((q[1] - 0.75).abs() < 1e-12 && q[2] == 0.0, "{q:?}");
}

#[test]
fn path_projector_follows_a_circle() {
    let model = point_robot(10.0);
    let set = one_level(&model, 1e-10, &[("circle", Shape::Circle(1.0))]);
    let mut pp = PathProjector::new(&model, &set, PathProjectorSettings::default()).unwrap();
    let mut data = Data::new(&model);
    // A chord of the unit circle between angles 0 and 1 rad.
    let q0 = [1.0, 0.0, 0.0];
    let q1 = [1f64.cos(), 1f64.sin(), 0.0];
    let path = pp.project(&model, &mut data, &q0, &q1).unwrap();
    assert!(path.is_complete(), "{:?}", path.end);
    let chord = ((q1[0] - 1.0f64).powi(2) + q1[1].powi(2)).sqrt();
    assert_eq!(path.waypoints.len(), (chord / 0.01).ceil() as usize + 1);
    let mut previous = 0.0;
    for w in &path.waypoints {
        assert!((w[0] * w[0] + w[1] * w[1] - 1.0).abs() < 1e-9);
        let angle = w[1].atan2(w[0]);
        assert!(angle >= previous - 1e-12, "monotonic along the arc");
        previous = angle;
    }
    assert!((previous - 1.0).abs() < 1e-9);
}

#[test]
fn path_projector_detects_the_jump_at_a_fold() {
    // y² = 1/4 along the straight path from y = 1 to y = -0.903 (x = 0.3, z = 0): Newton
    // from a point with y > 0 lands on y = 1/2, from y < 0 on y = -1/2; the straight path
    // crosses the fold y = 0 at t* = 1 / 1.903 (between two samples), where the projected
    // path jumps by 1.
    let model = point_robot(10.0);
    let set = one_level(&model, 1e-10, &[("fold", Shape::Fold)]);
    let mut pp = PathProjector::new(&model, &set, PathProjectorSettings::default()).unwrap();
    let mut data = Data::new(&model);
    let path = pp
        .project(&model, &mut data, &[0.3, 1.0, 0.0], &[0.3, -0.903, 0.0])
        .unwrap();
    let t_star = 1.0 / 1.903;
    let n = (1.903f64 / 0.01).ceil();
    let h = 1.903 / n;
    match path.end {
        PathEnd::Discontinuity { t, distance, limit } => {
            assert!(
                t > t_star && t <= t_star + 1.0 / n + 1e-12,
                "stopped at t = {t}"
            );
            assert!((distance - 1.0).abs() < 1e-9, "jump {distance}");
            assert!((limit - 2.0 * h).abs() < 1e-12);
        }
        other => panic!("the fold was not detected: {other:?}"),
    }
    // The kept prefix: every point before the fold, all on the branch y = 1/2.
    assert_eq!(path.waypoints.len(), (t_star * n).floor() as usize + 1);
    for w in &path.waypoints {
        assert!((w[1] - 0.5).abs() < 1e-9 && w[0] == 0.3, "{w}");
    }
    assert!(path.reached() < t_star);
    // Visiting the points instead of collecting them: the same points, parameters and end.
    let mut visited = Vec::new();
    let end = pp
        .project_each(
            &model,
            &mut data,
            &[0.3, 1.0, 0.0],
            &[0.3, -0.903, 0.0],
            |t, q| visited.push((t, q.to_vec())),
        )
        .unwrap();
    assert_eq!(end, path.end);
    assert_eq!(visited.len(), path.waypoints.len());
    for ((t, q), (w, s)) in visited
        .iter()
        .zip(path.waypoints.iter().zip(&path.parameters))
    {
        assert_eq!((t, q.as_slice()), (s, w.as_slice()));
    }
}

#[test]
fn path_projector_detects_the_jump_across_a_singularity() {
    // A straight path passing 1 mm from the centre of the unit circle: its projection sweeps
    // a quarter of the circle within the step nearest the centre.
    let model = point_robot(10.0);
    let set = one_level(&model, 1e-10, &[("circle", Shape::Circle(1.0))]);
    let mut pp = PathProjector::new(&model, &set, PathProjectorSettings::default()).unwrap();
    let mut data = Data::new(&model);
    let path = pp
        .project(&model, &mut data, &[1.0, 0.001, 0.0], &[-1.0, 0.001, 0.0])
        .unwrap();
    match path.end {
        PathEnd::Discontinuity { t, .. } => assert!((t - 0.5).abs() < 0.02, "t = {t}"),
        other => panic!("not detected: {other:?}"),
    }
    assert!(path.waypoints.iter().all(|w| w[0] > 0.0));
}

#[test]
fn a_projection_crawling_into_a_local_minimum_stops_as_stalled() {
    // One level asks for the sphere r = 1 and the point (2, 0, 0) at once (four rows, three
    // unknowns): no point satisfies them, and the Gauss-Newton iterates approach the
    // least-squares point (on the x axis, between the sphere and x = 2) linearly, the
    // error's decrease soon less than the Armijo condition asks of it. Without the stall
    // rule every start spends the 40 iterations for the same error.
    let model = point_robot(10.0);
    let set = one_level(
        &model,
        1e-10,
        &[
            ("sphere", Shape::Sphere(1.0)),
            ("x = 2", Shape::Plane([1.0, 0.0, 0.0], 2.0)),
            ("y = 0", Shape::Plane([0.0, 1.0, 0.0], 0.0)),
            ("z = 0", Shape::Plane([0.0, 0.0, 1.0], 0.0)),
        ],
    );
    let mut data = Data::new(&model);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let starts: Vec<Vec<f64>> = (0..20).map(|_| random_point(&mut rng, 2.0)).collect();
    let run = |settings: ProjectorSettings, data: &mut Data| {
        let mut projector = Projector::with_settings(&model, &set, settings).unwrap();
        starts
            .iter()
            .map(|s| {
                let mut q = s.clone();
                let r = projector.project(&model, data, &mut q).unwrap();
                assert!(!r.success);
                (r.iterations, r.failure, r.error_norm)
            })
            .collect::<Vec<_>>()
    };
    let stopped = run(ProjectorSettings::default(), &mut data);
    let crawled = run(
        ProjectorSettings {
            max_stalled_steps: usize::MAX,
            ..ProjectorSettings::default()
        },
        &mut data,
    );
    let stalled = stopped
        .iter()
        .filter(|r| r.1 == Some(FailureReason::Stalled))
        .count();
    assert!(stalled > 0, "{stopped:?}");
    for (s, c) in stopped.iter().zip(&crawled) {
        assert!(s.0 <= c.0, "{s:?} {c:?}");
        assert_ne!(c.1, Some(FailureReason::Stalled));
        if s.1 == Some(FailureReason::Stalled) {
            // Stopping early gave up next to nothing: the error was at its plateau.
            assert!(s.0 < c.0, "{s:?} {c:?}");
            assert!(s.2 - c.2 < 1e-3 * c.2, "{s:?} {c:?}");
        }
    }
}
