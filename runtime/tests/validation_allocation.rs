//! No allocation per check after set-up: configuration validation (forward kinematics,
//! placements, broad and narrow phase, distances) and certified segment validation, counted
//! by a global allocator wrapper.

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_during;

#[path = "geometry_common.rs"]
mod common;

use agimus_runtime::model::configuration::interpolate;
use agimus_runtime::planner::{
    ConfigurationValidator, ContinuousOptions, ContinuousValidator, Polyline,
};
use common::*;

#[test]
fn checks_do_not_allocate_after_set_up() {
    let m = arm_obstacle_and_cube();
    let (g, _, pairs) = geometry(&m);
    let mut checker = ConfigurationValidator::new(&m, &g);
    let mut validator =
        ContinuousValidator::new(&m, &g, &pairs, ContinuousOptions::default()).unwrap();
    let mut distances = Vec::new();
    let mut collisions = Vec::new();
    let q0 = [0.3, -0.4, 0.5, -0.6, 0.1, 0.0, 0.0, 0.0, 1.0];
    let (s, c) = 0.4f64.sin_cos();
    let q1 = [2.0, 1.0, -0.5, 0.6, 0.15, 0.0, s, 0.0, c];
    // A polyline of 21 points from q0 to q1.
    let mut polyline = Polyline::new(m.nq());
    let mut q = vec![0.0; m.nq()];
    for i in 0..=20 {
        interpolate(&m, &q0, &q1, i as f64 / 20.0, &mut q);
        polyline.push(&q);
    }
    // Warm-up: output vectors grow once, the validator's per-piece scratch to the longest
    // polyline.
    checker.distances(&m, &g, &pairs, &q0, &mut distances);
    let _ = checker.colliding_pairs(&m, &g, &pairs, &q1, &mut collisions);
    let _ = validator.validate_polyline(&m, &g, &pairs, &polyline);
    let mut outcomes = 0;
    let allocations = allocations_during(|| {
        for k in 0..50 {
            let t = k as f64 / 50.0;
            outcomes += usize::from(checker.validate(&m, &g, &pairs, &q0).is_ok());
            checker.distances(&m, &g, &pairs, &q1, &mut distances);
            let _ = checker.colliding_pairs(&m, &g, &pairs, &q1, &mut collisions);
            let result = validator.validate_segment(&m, &g, &pairs, &q0, &q1);
            outcomes += usize::from(result.valid_until >= t);
            let result = validator.validate_polyline(&m, &g, &pairs, &polyline);
            outcomes += usize::from(result.valid_until >= t);
        }
    });
    assert!(outcomes > 0);
    assert_eq!(allocations, 0, "{} allocations in 50 rounds", allocations);
}
