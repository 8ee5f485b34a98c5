//! Unit tests of the planner on the mock world (see `mock_world.rs`). (Longer than most
//! files: one file of unit tests on the one mock world.)

use std::time::Duration;

use super::mock_world::{mock_graph, transition_named, MockWorld};
use super::*;

const Q_INIT: [f64; 4] = [0.0, 0.0, 0.5, -0.4];
const Q_GOAL: [f64; 4] = [0.0, 0.0, 0.5, 0.4];

fn walls() -> Vec<[f64; 4]> {
    vec![[0.3, 0.7, -0.05, 0.05]]
}

fn problem(m: &super::mock_world::MockGraph) -> PlanningProblem {
    PlanningProblem {
        q_init: Q_INIT.to_vec(),
        init_state: m.free,
        goal: Goal::Configuration {
            q: Q_GOAL.to_vec(),
            state: m.free,
        },
        must_visit: Vec::new(),
    }
}

fn settings() -> PlannerSettings {
    PlannerSettings {
        time_budget: Duration::from_secs(20),
        ..PlannerSettings::default()
    }
}

/// Checks a plan: a walk in the graph from the initial to the goal state, continuous, on
/// its leaves at every sample, collision-free densely, timed monotonically, at rest at the
/// ends of every segment.
fn check_plan(
    plan: &Plan,
    graph: &PlanGraph,
    world: &mut MockWorld,
    q_init: &[f64],
    q_goal: &[f64],
) {
    assert!(!plan.segments.is_empty());
    assert_eq!(plan.segments[0].from_state, "free");
    assert_eq!(plan.segments.last().unwrap().to_state, "free");
    assert_eq!(plan.segments[0].samples[0].q, q_init);
    assert_eq!(
        plan.segments.last().unwrap().samples.last().unwrap().q,
        q_goal
    );
    let mut t_prev = 0.0;
    for (i, seg) in plan.segments.iter().enumerate() {
        let t = transition_named(graph, &seg.transition);
        let tr = graph.transition(t);
        assert_eq!(graph.state(tr.from).name, seg.from_state);
        assert_eq!(graph.state(tr.to).name, seg.to_state);
        assert!(
            tr.weight >= 0 || tr.parent.is_some(),
            "{} chosen alone",
            tr.name
        );
        if i > 0 {
            let prev = &plan.segments[i - 1];
            assert_eq!(
                prev.to_state, seg.from_state,
                "walk broken at {}",
                seg.transition
            );
            assert_eq!(prev.samples.last().unwrap().q, seg.samples[0].q);
            assert!((prev.end_time_s - seg.start_time_s).abs() < 1e-12);
        }
        let q_from = seg.samples[0].q.clone();
        for s in &seg.samples {
            assert!(
                world.leaf_residual(t, &q_from, &s.q) < 1e-9,
                "{} off its leaf",
                seg.transition
            );
            assert!(s.t >= t_prev - 1e-12);
            t_prev = s.t;
        }
        for w in seg.samples.windows(2) {
            assert_eq!(
                world.validate_segment(t, &w[0].q, &w[1].q),
                SegmentValidity::Valid
            );
        }
        for s in [&seg.samples[0], seg.samples.last().unwrap()] {
            assert!(
                s.v.iter().all(|v| v.abs() < 1e-9),
                "not at rest at a segment end"
            );
        }
    }
    assert!((plan.duration_s - t_prev).abs() < 1e-9);
}

#[test]
fn mock_pick_and_place_is_planned_on_leaves_and_collision_free() {
    let m = mock_graph();
    let mut world = MockWorld::new(&m.graph, walls());
    let report = plan_with_context(&mut world, &m.graph, &problem(&m), &settings(), 7).unwrap();
    assert_eq!(report.diagnostics.stop_reason, Some(StopReason::Solved));
    let names: Vec<&str> = report
        .plan
        .segments
        .iter()
        .map(|s| s.transition.as_str())
        .collect();
    // It must grasp, transfer inside `held` (the last grasp sub-edge or a loop), release.
    assert!(names.contains(&"g > o | f_01"), "{names:?}");
    assert!(names.contains(&"g < o | 0_10"), "{names:?}");
    check_plan(&report.plan, &m.graph, &mut world, &Q_INIT, &Q_GOAL);
}

#[test]
fn same_seed_gives_byte_identical_plans_and_other_seeds_differ() {
    let m = mock_graph();
    let run = |seed| {
        let mut world = MockWorld::new(&m.graph, walls());
        plan_with_context(&mut world, &m.graph, &problem(&m), &settings(), seed)
            .unwrap()
            .plan
            .to_json()
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}

#[test]
fn a_search_on_three_contexts_gives_the_plan_of_one() {
    let m = mock_graph();
    for seed in 0..5 {
        let mut one = MockWorld::new(&m.graph, walls());
        let alone = plan_with_context(&mut one, &m.graph, &problem(&m), &settings(), seed)
            .unwrap()
            .plan
            .to_json();
        let mut worlds: Vec<MockWorld> =
            (0..3).map(|_| MockWorld::new(&m.graph, walls())).collect();
        let spread = plan_with_contexts(&mut worlds, &m.graph, &problem(&m), &settings(), seed)
            .unwrap()
            .plan
            .to_json();
        assert_eq!(alone, spread, "seed {seed}");
    }
}

#[test]
fn shortcut_never_lengthens_and_keeps_the_transition_sequence() {
    let m = mock_graph();
    for seed in 0..10 {
        let mut world = MockWorld::new(&m.graph, walls());
        let r = plan_with_context(&mut world, &m.graph, &problem(&m), &settings(), seed).unwrap();
        assert!(
            r.shortcut.length_after <= r.shortcut.length_before + 1e-12,
            "seed {seed}"
        );
        // The search's path with its detours cut (deterministic) is what the shortcut got.
        let mut raw = r.raw_path.clone();
        let _ = remove_detours(&mut MockWorld::new(&m.graph, walls()), &m.graph, &mut raw);
        raw.merge_runs();
        let seq = |p: &ManipulationPath| p.pieces.iter().map(|x| x.transition).collect::<Vec<_>>();
        assert_eq!(seq(&raw), seq(&r.path));
        assert!((r.path.length(&world) - r.shortcut.length_after).abs() < 1e-9);
        assert!((raw.length(&world) - r.shortcut.length_before).abs() < 1e-9);
    }
}

#[test]
fn shortcut_moves_the_junction_between_a_grasp_and_the_loop_of_its_state() {
    // The grasp's last sub-edge lifts the held object 0.75 m before the loop carries it
    // back down and across: the junction itself must move (a shortcut within each piece
    // keeps it at the top).
    let m = mock_graph();
    let g = &m.graph;
    let t = |name: &str| transition_named(g, name);
    let held = |x: f64, y: f64| [x, y, x, y];
    // Densely sampled, as projected pieces are.
    let piece = |name: &str, corners: &[[f64; 4]]| {
        let mut path = Polyline::new(4);
        path.push(&corners[0]);
        for w in corners.windows(2) {
            for i in 1..=20 {
                let s = f64::from(i) / 20.0;
                let q: Vec<f64> = (0..4).map(|k| w[0][k] + s * (w[1][k] - w[0][k])).collect();
                path.push(&q);
            }
        }
        PathPiece {
            transition: t(name),
            parent: g.transition(t(name)).parent,
            path,
        }
    };
    let top = held(1.3, 1.6);
    let mut path = ManipulationPath {
        pieces: vec![
            piece("g > o | f_23", &[held(1.0, 0.85), held(1.0, 1.6), top]),
            piece("Loop | 0", &[top, held(1.3, 0.9), held(1.6, 0.9)]),
        ],
    };
    let mut world = MockWorld::new(g, vec![]);
    let before = path.length(&world);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
    let report = random_shortcut(&mut world, g, &mut path, &settings(), &mut rng);
    assert!(report.length_after < before);
    assert_eq!(path.pieces.len(), 2);
    let junction = path.pieces[0].path.last().unwrap().to_vec();
    assert_eq!(path.pieces[1].path.first().unwrap(), junction.as_slice());
    assert!(
        junction[1] < 1.5,
        "the junction stayed at the top: {junction:?}"
    );
    assert!(world.satisfies_state(m.held, &junction));
    for p in &path.pieces {
        assert!(p.path.len() >= 2);
        let q_from = p.path.first().unwrap().to_vec();
        for q in p.path.points() {
            assert!(world.leaf_residual(p.transition, &q_from, q) < 1e-9);
        }
        assert_eq!(
            world.validate_polyline(p.transition, &p.path),
            PolylineValidity::Valid
        );
    }
}

#[test]
fn unreachable_goal_ends_within_budget_with_diagnostics_naming_failing_transitions() {
    let m = mock_graph();
    // The object sits in a closed box of walls: no pregrasp configuration is free.
    let mut cage = walls();
    cage.extend([
        [0.7, 1.1, 0.75, 0.78],
        [0.7, 1.1, 0.92, 0.95],
        [0.7, 0.78, 0.75, 0.95],
        [1.02, 1.1, 0.75, 0.95],
    ]);
    let mut world = MockWorld::new(&m.graph, cage);
    let p = PlanningProblem {
        q_init: vec![0.0, 0.0, 0.9, 0.85],
        init_state: m.free,
        goal: Goal::Configuration {
            q: vec![0.0, 0.0, 0.95, 0.85],
            state: m.free,
        },
        must_visit: Vec::new(),
    };
    let s = PlannerSettings {
        max_iterations: 1_000_000,
        time_budget: Duration::from_millis(300),
        ..PlannerSettings::default()
    };
    let start = std::time::Instant::now();
    let err = plan_with_context(&mut world, &m.graph, &p, &s, 1).unwrap_err();
    assert!(start.elapsed() < Duration::from_secs(3));
    let PlanFailure::NotFound { diagnostics } = err else {
        panic!("expected NotFound");
    };
    assert_eq!(diagnostics.stop_reason, Some(StopReason::TimeBudget));
    let failing: Vec<&str> = diagnostics
        .failing_transitions()
        .map(|t| t.transition.as_str())
        .collect();
    assert!(failing.contains(&"g > o | f"), "{failing:?}");
    let grasp = diagnostics.transition("g > o | f").unwrap();
    assert!(grasp.collision_failures > 0);
    assert!(grasp
        .colliding_pairs
        .iter()
        .any(|p| p.first.starts_with("env/wall")));
    assert_eq!(
        diagnostics.states_reached,
        vec!["free".to_owned(), "g grasps o".to_owned()][..1]
    );
    let table = diagnostics.to_string();
    assert!(
        table.contains("g > o | f") && table.contains("collides"),
        "{table}"
    );
    let back: Diagnostics = serde_json::from_str(&diagnostics.to_json()).unwrap();
    assert_eq!(back.transitions, diagnostics.transitions);
}

#[test]
fn iteration_budget_stops_the_search() {
    let m = mock_graph();
    let mut world = MockWorld::new(&m.graph, walls());
    let s = PlannerSettings {
        max_iterations: 0,
        ..settings()
    };
    let err = plan_with_context(&mut world, &m.graph, &problem(&m), &s, 1).unwrap_err();
    let PlanFailure::NotFound { diagnostics } = err else {
        panic!("expected NotFound");
    };
    assert_eq!(diagnostics.stop_reason, Some(StopReason::IterationBudget));
    assert_eq!(diagnostics.iterations, 0);
}

#[test]
fn same_leaf_goal_is_connected_directly_by_the_loop() {
    let m = mock_graph();
    let mut world = MockWorld::new(&m.graph, vec![]);
    let p = PlanningProblem {
        q_init: Q_INIT.to_vec(),
        init_state: m.free,
        goal: Goal::Configuration {
            q: vec![0.3, 0.2, 0.5, -0.4],
            state: m.free,
        },
        must_visit: Vec::new(),
    };
    let r = plan_with_context(&mut world, &m.graph, &p, &settings(), 1).unwrap();
    assert_eq!(r.diagnostics.iterations, 0);
    assert_eq!(r.plan.segments.len(), 1);
    assert_eq!(r.plan.segments[0].transition, "Loop | f");
    assert_eq!(r.plan.segments[0].controller.as_deref(), Some("Loop | f"));
}

/// The problem from [`Q_INIT`] to a partial goal in `state` with `values` given.
fn partial_goal(
    m: &super::mock_world::MockGraph,
    state: crate::graph::StateId,
    values: Vec<(usize, f64)>,
    frees_objects: bool,
    must_visit: Vec<Vec<crate::graph::StateId>>,
) -> PlanningProblem {
    PlanningProblem {
        q_init: Q_INIT.to_vec(),
        init_state: m.free,
        goal: Goal::Partial {
            state,
            values,
            guesses: vec![],
            tolerance: 0.0,
            frees_objects,
        },
        must_visit,
    }
}

#[test]
fn partial_goal_samples_goal_configurations_by_projection() {
    let m = mock_graph();
    let mut world = MockWorld::new(&m.graph, walls());
    let p = partial_goal(&m, m.free, vec![(2, 0.5), (3, 0.4)], false, Vec::new());
    let r = plan_with_context(&mut world, &m.graph, &p, &settings(), 5).unwrap();
    assert_eq!(r.diagnostics.goal_configurations, settings().goal_samples);
    let last = r.plan.segments.last().unwrap().samples.last().unwrap();
    assert_eq!(&last.q[2..], &[0.5, 0.4]);
}

/// A goal that leaves the object free (the robot at a posture, the object anywhere once it
/// has been held): the walk along the shortest state sequence grasps, puts the object down
/// and makes its goal configuration where it put it.
#[test]
fn a_goal_that_frees_the_object_is_reached_by_the_walk() {
    let m = mock_graph();
    let p = partial_goal(
        &m,
        m.free,
        vec![(0, 0.0), (1, 0.3)],
        true,
        vec![vec![m.held]],
    );
    for seed in 0..5 {
        let mut world = MockWorld::new(&m.graph, walls());
        let r = plan_with_context(&mut world, &m.graph, &p, &settings(), seed).unwrap();
        assert_eq!(r.diagnostics.solved_by, Some(SearchStage::SequenceWalk));
        let statistics = &r.plan.statistics;
        assert_eq!(statistics.solved_by, SearchStage::SequenceWalk);
        assert_eq!(statistics.sequence_walk, AUTO_SEQUENCE_WALK);
        assert!(statistics.state_sequence.iter().any(|s| s == "g grasps o"));
        let last = r.plan.segments.last().unwrap().samples.last().unwrap();
        assert_eq!(&last.q[..2], &[0.0, 0.3], "seed {seed}");
        check_plan(&r.plan, &m.graph, &mut world, &Q_INIT, &last.q);
    }
}

#[test]
fn held_goal_state_is_reached() {
    let m = mock_graph();
    let mut world = MockWorld::new(&m.graph, walls());
    let p = partial_goal(&m, m.held, vec![(2, 0.5), (3, 0.4)], false, Vec::new());
    let r = plan_with_context(&mut world, &m.graph, &p, &settings(), 2).unwrap();
    assert_eq!(r.plan.segments.last().unwrap().to_state, "g grasps o");
    let statistics = &r.plan.statistics;
    assert_eq!(statistics.shortest_state_sequence, ["free", "g grasps o"]);
    assert_eq!(statistics.state_sequence.first().unwrap(), "free");
    assert_eq!(statistics.state_sequence.last().unwrap(), "g grasps o");
    // Every extension drawn toward the goal's state: the same kind of plan, seeded.
    let guided = PlannerSettings {
        state_guidance: 1.0,
        ..settings()
    };
    let mut world = MockWorld::new(&m.graph, walls());
    let a = plan_with_context(&mut world, &m.graph, &p, &guided, 2).unwrap();
    let mut world = MockWorld::new(&m.graph, walls());
    let b = plan_with_context(&mut world, &m.graph, &p, &guided, 2).unwrap();
    assert_eq!(a.plan, b.plan);
    assert_eq!(a.plan.statistics.state_guidance, 1.0);
    assert_eq!(a.plan.segments.last().unwrap().to_state, "g grasps o");
}

#[test]
fn reverse_transitions_pair_grasps_with_releases_and_mirror_sub_edges() {
    let m = mock_graph();
    let g = &m.graph;
    let id = |n: &str| transition_named(g, n);
    let rev = |n: &str| {
        g.transition(g.transition(id(n)).reverse.unwrap())
            .name
            .clone()
    };
    assert_eq!(rev("g > o | f"), "g < o | 0");
    assert_eq!(rev("g < o | 0"), "g > o | f");
    assert_eq!(rev("g > o | f_01"), "g < o | 0_10");
    assert_eq!(rev("g > o | f_12"), "g < o | 0_21");
    assert_eq!(rev("g > o | f_23"), "g < o | 0_32");
    assert_eq!(rev("Loop | f"), "Loop | f");
    assert_eq!(
        g.transition(id("g > o | f_12")).parent,
        Some(id("g > o | f"))
    );
    let connecting: Vec<_> = g.connecting_transitions(m.free, m.free).collect();
    assert_eq!(connecting, vec![id("Loop | f")]);
}

#[test]
fn rest_to_rest_timing_of_a_straight_line_matches_the_trapezoid() {
    let m = mock_graph();
    let world = MockWorld::new(&m.graph, vec![]);
    let (v, a) = (1.0, 2.0);
    let limits = TimingLimits {
        velocity: &[v; 4],
        acceleration: &[a; 4],
        grid_step: 0.001,
    };
    // 1 m along one axis: accelerate 0.25 s to 1 m/s (0.25 m), cruise 0.5 m, brake: 1.5 s.
    let path = Polyline::from_points(4, [&[0.0, 0.0, 0.0, 0.0][..], &[1.0, 0.0, 0.0, 0.0]]);
    let timed = time_parameterize(&world, &path, limits);
    let t = *timed.times.last().unwrap();
    assert!((t - 1.5).abs() < 0.01, "{t}");
    // 0.2 m: triangular profile, 2 sqrt(0.2 / 2) = 0.632 s.
    let short = Polyline::from_points(4, [&[0.0, 0.0, 0.0, 0.0][..], &[0.0, 0.2, 0.0, 0.0]]);
    let t = *time_parameterize(&world, &short, limits)
        .times
        .last()
        .unwrap();
    assert!((t - 2.0 * 0.1f64.sqrt()).abs() < 0.01, "{t}");
}

#[test]
fn timing_respects_velocity_and_acceleration_limits_on_a_curve() {
    let m = mock_graph();
    let world = MockWorld::new(&m.graph, vec![]);
    let limits = TimingLimits {
        velocity: &[0.5, 0.8, 1.0, 1.0],
        acceleration: &[1.0, 1.5, 1.0, 1.0],
        grid_step: 0.05,
    };
    let pts: Vec<Vec<f64>> = (0..=100)
        .map(|i| {
            let s = i as f64 / 100.0 * std::f64::consts::PI;
            vec![s.cos(), s.sin(), 0.0, 0.0]
        })
        .collect();
    let path = Polyline::from_points(4, pts.iter().map(|p| p.as_slice()));
    let timed = time_parameterize(&world, &path, limits);
    let n = timed.times.len();
    for i in 0..n {
        for k in 0..4 {
            assert!(timed.velocities[i * 4 + k].abs() <= limits.velocity[k] * (1.0 + 1e-6));
        }
    }
    // Accelerations by finite differences of the velocities.
    for i in 1..n {
        let dt = timed.times[i] - timed.times[i - 1];
        assert!(dt > 0.0);
        for k in 0..2 {
            let acc = (timed.velocities[i * 4 + k] - timed.velocities[(i - 1) * 4 + k]) / dt;
            assert!(
                acc.abs() <= limits.acceleration[k] * 1.1,
                "joint {k} at {i}: {acc}"
            );
        }
    }
    // Positions agree with integrated velocities (trapezoidal rule).
    let mut x = timed.points.point(0)[0];
    for i in 1..n {
        let dt = timed.times[i] - timed.times[i - 1];
        x += 0.5 * dt * (timed.velocities[i * 4] + timed.velocities[(i - 1) * 4]);
    }
    assert!((x - timed.points.point(n - 1)[0]).abs() < 0.02, "{x}");
}

/// A path of straight pieces through the named transitions, `corners[k]` to
/// `corners[k + 1]` for piece k, densely sampled as projected pieces are.
fn pieces_through(g: &PlanGraph, names: &[&str], corners: &[[f64; 4]]) -> ManipulationPath {
    let pieces = names
        .iter()
        .zip(corners.windows(2))
        .map(|(name, w)| {
            let t = transition_named(g, name);
            let mut path = Polyline::new(4);
            for i in 0..=20 {
                let s = f64::from(i) / 20.0;
                let q: Vec<f64> = (0..4).map(|k| w[0][k] + s * (w[1][k] - w[0][k])).collect();
                path.push(&q);
            }
            PathPiece {
                transition: t,
                parent: g.transition(t).parent,
                path,
            }
        })
        .collect();
    ManipulationPath { pieces }
}

/// The transitions of a grasp, a lift, a put-back and a release, then the free loop.
const GRASP_AND_RELEASE: [&str; 7] = [
    "g > o | f_01",
    "g > o | f_12",
    "g > o | f_23",
    "g < o | 0_32",
    "g < o | 0_21",
    "g < o | 0_10",
    "Loop | f",
];

#[test]
fn an_object_grasped_and_put_back_where_it_was_is_a_detour_the_loop_cuts() {
    let m = mock_graph();
    let g = &m.graph;
    let o = [0.5, -0.4];
    let corners = [
        [0.0, 0.0, o[0], o[1]],
        [o[0] - 0.1, o[1], o[0], o[1]],
        [o[0], o[1], o[0], o[1]],
        [o[0], o[1] + 0.1, o[0], o[1] + 0.1],
        [o[0], o[1], o[0], o[1]],
        [o[0] - 0.1, o[1], o[0], o[1]],
        [0.2, -0.4, o[0], o[1]],
        [0.0, 0.3, o[0], o[1]],
    ];
    let mut path = pieces_through(g, &GRASP_AND_RELEASE, &corners);
    let end = path.pieces[6].path.last().unwrap().to_vec();
    let mut world = MockWorld::new(g, vec![]);
    let report = remove_detours(&mut world, g, &mut path);
    assert_eq!(report.cuts, 1, "{report:?}");
    assert_eq!(report.pieces_removed, 6);
    assert_eq!(path.pieces.len(), 1);
    let piece = &path.pieces[0];
    assert_eq!(g.transition(piece.transition).name, "Loop | f");
    assert_eq!(piece.path.first().unwrap(), corners[0].as_slice());
    assert_eq!(piece.path.last().unwrap(), end.as_slice());
    assert_eq!(
        world.validate_polyline(piece.transition, &piece.path),
        PolylineValidity::Valid
    );
    for q in piece.path.points() {
        assert!(world.leaf_residual(piece.transition, &corners[0], q) < 1e-9);
    }
}

#[test]
fn an_object_put_down_elsewhere_is_no_detour_and_a_wall_is_passed_on_the_leaf() {
    let m = mock_graph();
    let g = &m.graph;
    let o = [0.5, -0.4];
    // Put down 0.1 m further: the end is not on the start's leaf of the free loop.
    let moved = [
        [0.0, 0.0, o[0], o[1]],
        [o[0] - 0.1, o[1], o[0], o[1]],
        [o[0], o[1], o[0], o[1]],
        [o[0], o[1] + 0.1, o[0], o[1] + 0.1],
        [o[0], o[1] + 0.1, o[0], o[1] + 0.1],
        [o[0] - 0.1, o[1] + 0.1, o[0], o[1] + 0.1],
        [0.2, -0.3, o[0], o[1] + 0.1],
        [0.0, 0.3, o[0], o[1] + 0.1],
    ];
    let mut path = pieces_through(g, &GRASP_AND_RELEASE, &moved);
    let before = path.clone();
    let mut world = MockWorld::new(g, vec![]);
    assert_eq!(remove_detours(&mut world, g, &mut path).cuts, 0);
    assert_eq!(path, before);
    // Put back where it was, but a wall stands between the start and the end: the cut
    // goes through the first and last configurations between them on the leaf (the
    // approach of the grasp, the retreat of the release), which pass it.
    let o2 = [0.5, 0.6];
    let corners = [
        [0.0, 0.0, o2[0], o2[1]],
        [o2[0] - 0.1, o2[1], o2[0], o2[1]],
        [o2[0], o2[1], o2[0], o2[1]],
        [o2[0], o2[1] + 0.1, o2[0], o2[1] + 0.1],
        [o2[0], o2[1], o2[0], o2[1]],
        [o2[0] - 0.1, o2[1], o2[0], o2[1]],
        [0.35, 0.6, o2[0], o2[1]],
        [0.0, 1.0, o2[0], o2[1]],
    ];
    let mut path = pieces_through(g, &GRASP_AND_RELEASE, &corners);
    let (start, end) = (
        corners[0].to_vec(),
        path.pieces[6].path.last().unwrap().to_vec(),
    );
    let wall = [-0.2, 0.1, 0.3, 0.4];
    let mut world = MockWorld::new(g, vec![wall]);
    let report = remove_detours(&mut world, g, &mut path);
    assert_eq!(report.cuts, 1, "{report:?}");
    assert_eq!(path.pieces.len(), 1);
    let piece = &path.pieces[0];
    assert_eq!(g.transition(piece.transition).name, "Loop | f");
    assert_eq!(piece.path.first().unwrap(), start.as_slice());
    assert_eq!(piece.path.last().unwrap(), end.as_slice());
    assert!(piece.path.points().any(|q| q == corners[1].as_slice()));
    assert_eq!(
        world.validate_polyline(piece.transition, &piece.path),
        PolylineValidity::Valid
    );
    for q in piece.path.points() {
        assert!(world.leaf_residual(piece.transition, &start, q) < 1e-9);
    }
}

/// The transitions and corners of a put-down at `p` (from the lift above it), a walk
/// through `walk` and a re-grasp at `p` (up to its lift): what two relay tests share.
fn put_down_and_pick_up(p: [f64; 2], walk: [[f64; 2]; 2]) -> ([&'static str; 7], [[f64; 4]; 7]) {
    let names = [
        "g < o | 0_32",
        "g < o | 0_21",
        "g < o | 0_10",
        "Loop | f",
        "g > o | f_01",
        "g > o | f_12",
        "g > o | f_23",
    ];
    // Corners after each piece.
    let corners = [
        [p[0], p[1], p[0], p[1]],
        [p[0] - 0.1, p[1], p[0], p[1]],
        [walk[0][0], walk[0][1], p[0], p[1]],
        [walk[1][0], walk[1][1], p[0], p[1]],
        [p[0] - 0.1, p[1], p[0], p[1]],
        [p[0], p[1], p[0], p[1]],
        [p[0], p[1] + 0.1, p[0], p[1] + 0.1],
    ];
    (names, corners)
}

#[test]
fn a_put_down_and_re_grasp_on_the_way_to_a_held_end_is_relayed_by_one_grasp() {
    let m = mock_graph();
    let g = &m.graph;
    let (p0, p1) = ([0.5, -0.4], [0.5, 0.3]);
    // Grasp at p0, carry, put down at p1, walk, grasp again at p1, carry to the end.
    let (middle_names, middle) = put_down_and_pick_up(p1, [[0.2, p1[1]], [0.3, 0.5]]);
    let mut names = vec!["g > o | f_01", "g > o | f_12", "g > o | f_23", "Loop | 0"];
    names.extend(middle_names);
    names.push("Loop | 0");
    let mut corners = vec![
        [0.0, 0.0, p0[0], p0[1]],
        [p0[0] - 0.1, p0[1], p0[0], p0[1]],
        [p0[0], p0[1], p0[0], p0[1]],
        [p0[0], p0[1] + 0.1, p0[0], p0[1] + 0.1],
        [p1[0], p1[1] + 0.1, p1[0], p1[1] + 0.1],
    ];
    corners.extend(middle);
    corners.push([0.9, 0.9, 0.9, 0.9]);
    let (path, got) = relayed_once(g, &names, &corners);
    // The grasp's last sub-edge, in the held state, carries the object on to the end.
    assert_eq!(got, ["g > o | f_01", "g > o | f_12", "g > o | f_23"]);
    // The grasp is solved anew where the object lay at the start.
    assert!((path.pieces[1].path.last().unwrap().iter())
        .zip([p0[0], p0[1], p0[0], p0[1]])
        .all(|(a, b)| (a - b).abs() < 1e-9));
}

/// The path through `names` and `corners` after [`remove_detours`], which must cut one
/// detour by a relay, keep the path's ends, join its pieces and keep each on its leaf and
/// collision-free; with its transitions' names.
fn relayed_once(
    g: &PlanGraph,
    names: &[&str],
    corners: &[[f64; 4]],
) -> (ManipulationPath, Vec<String>) {
    let mut path = pieces_through(g, names, corners);
    let mut world = MockWorld::new(g, vec![]);
    let report = remove_detours(&mut world, g, &mut path);
    assert_eq!((report.cuts, report.relays), (1, 1), "{report:?}");
    let first = path.pieces.first().and_then(|p| p.path.first()).unwrap();
    let last = path.pieces.last().and_then(|p| p.path.last()).unwrap();
    assert_eq!(first, corners[0].as_slice());
    assert_eq!(last, corners[corners.len() - 1].as_slice());
    assert_joined_on_leaves(&mut world, &path);
    let got = (path.pieces.iter())
        .map(|p| g.transition(p.transition).name.clone())
        .collect();
    (path, got)
}

/// Consecutive pieces of `path` share their ends; each piece is on its leaf and
/// collision-free.
fn assert_joined_on_leaves(world: &mut MockWorld, path: &ManipulationPath) {
    for w in path.pieces.windows(2) {
        assert_eq!(w[0].path.last(), w[1].path.first());
    }
    for piece in &path.pieces {
        let q0 = piece.path.first().unwrap().to_vec();
        assert_eq!(
            world.validate_polyline(piece.transition, &piece.path),
            PolylineValidity::Valid
        );
        for q in piece.path.points() {
            assert!(world.leaf_residual(piece.transition, &q0, q) < 1e-9);
        }
    }
}

#[test]
fn a_put_down_exactly_where_the_other_release_put_it_is_relayed_backwards() {
    let m = mock_graph();
    let g = &m.graph;
    let (p1, p2) = ([0.5, -0.4], [0.5, 0.3]);
    // Held at the start: put down at p1, walk, grasp again, put down at p2 (the end).
    let (middle_names, middle) = put_down_and_pick_up(p1, [[0.2, p1[1]], [0.3, 0.5]]);
    let mut names = vec!["Loop | 0"];
    names.extend(middle_names);
    names.extend(["Loop | 0", "g < o | 0_32", "g < o | 0_21", "g < o | 0_10"]);
    let mut corners = vec![
        [0.2, -0.2, 0.2, -0.2],
        [p1[0], p1[1] + 0.1, p1[0], p1[1] + 0.1],
    ];
    corners.extend(middle);
    corners.extend([
        [p2[0], p2[1] + 0.1, p2[0], p2[1] + 0.1],
        [p2[0], p2[1], p2[0], p2[1]],
        [p2[0] - 0.1, p2[1], p2[0], p2[1]],
        [0.0, 0.5, p2[0], p2[1]],
    ]);
    // A release solved forward puts the object down where its projection lands, not at
    // p2: the grasp solved from the end and run backwards puts it at p2 exactly.
    let (_, got) = relayed_once(g, &names, &corners);
    assert_eq!(got, ["g < o | 0_32", "g < o | 0_21", "g < o | 0_10"]);
}

#[test]
fn shortest_state_sequences_count_a_waypoint_transition_once() {
    let m = mock_graph();
    let g = &m.graph;
    let names = |s: Vec<crate::graph::StateId>| -> Vec<String> {
        s.into_iter().map(|s| g.state(s).name.clone()).collect()
    };
    assert_eq!(
        names(g.shortest_state_sequence(m.free, m.held, &[]).unwrap()),
        ["free", "g grasps o"]
    );
    assert_eq!(
        names(g.shortest_state_sequence(m.held, m.held, &[]).unwrap()),
        ["g grasps o"]
    );
    // An object to move from free to free: it must be held on the way.
    assert_eq!(
        names(
            g.shortest_state_sequence(m.free, m.free, &[vec![m.held]])
                .unwrap()
        ),
        ["free", "g grasps o", "free"]
    );
    let to_held = g.state_distances(m.held, true);
    assert_eq!(to_held[m.free.index()], Some(1));
    assert_eq!(to_held[m.held.index()], Some(0));
    // Waypoint states are not reached by top-level transitions.
    let pre = (g.states()).find(|(_, s)| s.is_waypoint).unwrap().0;
    assert_eq!(to_held[pre.index()], None);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    let t = g
        .draw_closer_transition(m.free, &to_held, &mut rng)
        .unwrap();
    assert_eq!(g.transition(t).name, "g > o | f");
    assert_eq!(g.draw_closer_transition(m.held, &to_held, &mut rng), None);
}

#[test]
fn the_sequences_a_relay_may_take_and_the_objects_they_leave_down() {
    // One object, two grippers: free, held by L, by R, by both (a hand-over).
    let mut b = PlanGraphBuilder::new();
    let free = b.add_state("free", false, 1);
    let [l, r, lr] = ["L grasps o", "R grasps o", "L grasps o : R grasps o"]
        .map(|name| b.add_state(name, false, 1));
    for s in [l, r, lr] {
        b.set_held_objects(s, vec![0]);
    }
    let mut step = |name: &str, from, to| b.add_transition(name, from, to, 1, from, vec![], None);
    let _ = step("L > o", free, l);
    let l_free = step("L < o", l, free);
    let free_r = step("R > o", free, r);
    let r_free = step("R < o", r, free);
    let l_lr = step("R > o | L", l, lr);
    let _ = step("R < o | L", lr, l);
    let _ = step("L > o | R", r, lr);
    let lr_r = step("L < o | R", lr, r);
    let g = b.build();
    // From "held by L" to "free" in two or three steps without passing "free" on the way:
    // the hand-over then the release only.
    assert_eq!(
        state_sequences(&g, l, free, 3),
        vec![vec![l_lr, lr_r, r_free]]
    );
    assert!(state_sequences(&g, l, free, 2).is_empty());
    // From L to R: put down and picked up, or handed over.
    assert_eq!(
        state_sequences(&g, l, r, 3),
        vec![vec![l_free, free_r], vec![l_lr, lr_r]]
    );
    assert_eq!(g.objects_released(l, free), 1);
    assert_eq!(g.objects_released(lr, r), 0);
    assert!(g.leaves_an_object_down(&[l_lr, lr_r, r_free]));
    assert!(!g.leaves_an_object_down(&[l_lr, lr_r]));
    assert!(g.leaves_an_object_down(&[l_free]));
    assert!(!g.leaves_an_object_down(&[l_free, free_r]));
}
