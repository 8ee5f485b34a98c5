//! The constraint graph of the gantry (one gripper, one handle, HPP names), its controller
//! definitions, and a straight-line planner through it that stands in for
//! Manipulation-RRT: pick from where the box is, carry at 10 cm, place at the goal.

use agimus_runtime::artifact::{
    Artifact, ControllerDef, EndCondition, GripperDef, HandleDef, ProblemDef, Reference,
    RuleStatistics, StateDef, StepKind, TaskDef, TaskKind, TransitionDef, TransitionKind,
    WaypointDef, WaypointKind, FORMAT_VERSION,
};
use agimus_runtime::exec::{ConfigLayout, ExecError, PlanRequest, PlannerPort, PlanningFailure};
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::math::{JointSpace, Pose, Se3};
use agimus_runtime::model::SystemDescription;
use agimus_runtime::planner::{
    Plan, PlanSample, PlanSegment, PlanStatistics, SearchStage, PLAN_FORMAT_VERSION,
};
use nalgebra::Vector3;

use super::{box_on_table, config, gripper_at_handle, x_oh, HALF};

pub const FREE: &str = "free";
pub const GRASP: &str = "robot/gripper grasps box/handle";
pub const EDGE: &str = "robot/gripper > box/handle | f";
pub const BACK: &str = "robot/gripper < box/handle | 0-0";

fn wp(kind: &str) -> String {
    format!("{EDGE}_{kind}")
}

/// The gantry's artifact, as far as its constraint graph goes: the gripper, the handle, the
/// states and transitions of one grasp (HPP names) and their controllers.
pub fn artifact() -> Artifact {
    let state = |name: &str, grasp: bool, waypoint: Option<(&str, WaypointKind)>| StateDef {
        name: name.into(),
        grasps: vec![grasp.then(|| "box/handle".to_string())],
        constraints: vec![],
        is_waypoint: waypoint.is_some(),
        waypoint: waypoint.map(|(transition, kind)| WaypointDef {
            transition: transition.into(),
            kind,
        }),
    };
    let (pregrasp, intersec, preplace) = (wp("pregrasp"), wp("intersec"), wp("preplace"));
    let transition =
        |name: String, from: &str, to: &str, containing: &str, grasp: bool| TransitionDef {
            kind: if grasp {
                TransitionKind::Step
            } else {
                TransitionKind::Loop
            },
            from: from.into(),
            to: to.into(),
            weight: 1,
            containing_state: containing.into(),
            short: false,
            waypoints: vec![],
            path_constraints: vec![],
            level_set: None,
            gripper: grasp.then(|| "robot/gripper".to_string()),
            handle: grasp.then(|| "box/handle".to_string()),
            controller: Some(name.clone()),
            name,
        };
    let transitions = vec![
        transition(format!("{EDGE}_01"), FREE, &pregrasp, FREE, true),
        transition(format!("{EDGE}_12"), &pregrasp, &intersec, FREE, true),
        transition(format!("{EDGE}_23"), &intersec, &preplace, GRASP, true),
        transition(format!("{EDGE}_34"), &preplace, GRASP, GRASP, true),
        transition(format!("{BACK}_43"), GRASP, &preplace, GRASP, true),
        transition(format!("{BACK}_32"), &preplace, &intersec, GRASP, true),
        transition(format!("{BACK}_21"), &intersec, &pregrasp, FREE, true),
        transition(format!("{BACK}_10"), &pregrasp, FREE, FREE, true),
        transition("Loop | f".into(), FREE, FREE, FREE, false),
        transition("Loop | 0-0".into(), GRASP, GRASP, GRASP, false),
    ];
    Artifact {
        format_version: FORMAT_VERSION,
        name: "gantry pick-and-place".into(),
        system: SystemDescription { bodies: vec![] },
        model_hashes: vec![],
        meshes: vec![],
        convex_parts: Default::default(),
        locked_joints: vec![],
        joint_bounds: vec![],
        planner: Default::default(),
        grippers: vec![GripperDef {
            name: "robot/gripper".into(),
            robot: "robot".into(),
            link: "tool".into(),
            placement: Pose::IDENTITY,
            clearance_m: 0.05,
            joints: vec!["robot/finger".into()],
        }],
        handles: vec![HandleDef {
            name: "box/handle".into(),
            object: "box".into(),
            link: "base_link".into(),
            placement: Pose::from_se3(&x_oh()),
            clearance_m: 0.05,
            mask: [true; 6],
        }],
        objects: vec![],
        contacts: vec![],
        constraints: vec![],
        states: vec![
            state(FREE, false, None),
            state(GRASP, true, None),
            state(&pregrasp, false, Some((EDGE, WaypointKind::Pregrasp))),
            state(&intersec, true, Some((EDGE, WaypointKind::Intersec))),
            state(&preplace, true, Some((EDGE, WaypointKind::Preplace))),
        ],
        transitions,
        controllers: controllers(),
        problem: ProblemDef::default(),
        rule_statistics: RuleStatistics::default(),
        pruning: None,
    }
}

/// The gantry's constraint graph, built from [`artifact`] as `agimus run` builds it.
pub fn graph() -> ConstraintGraph {
    ConstraintGraph::from_artifact(&artifact()).expect("the gantry's graph resolves")
}

fn task(name: &str, task: TaskKind, end: EndCondition) -> TaskDef {
    TaskDef {
        name: name.into(),
        task,
        gain: 10.0,
        end,
        reference: Reference::PlannedPath,
    }
}

pub fn controllers() -> Vec<ControllerDef> {
    let posture = || {
        task(
            "posture",
            TaskKind::Posture {
                robots: vec!["robot".into()],
            },
            EndCondition::PathEnd {
                error_threshold: 1e-3,
                timeout_s: 2.0,
            },
        )
    };
    let hold = || {
        task(
            "robot/gripper holds box/handle",
            TaskKind::RelativePose {
                frame: "robot/gripper".into(),
                relative_to: "box/handle".into(),
                mask: [true; 6],
                gripper: "robot/gripper".into(),
                handle: "box/handle".into(),
            },
            EndCondition::Persistent,
        )
    };
    let close = || {
        task(
            "close robot/gripper on box/handle",
            TaskKind::GripperClose {
                gripper: "robot/gripper".into(),
                handle: "box/handle".into(),
                joints: vec!["robot/finger".into()],
            },
            EndCondition::Contact {
                force_threshold_n: 5.0,
                timeout_s: 1.0,
            },
        )
    };
    let open = || {
        task(
            "open robot/gripper",
            TaskKind::GripperOpen {
                gripper: "robot/gripper".into(),
                handle: "box/handle".into(),
                joints: vec!["robot/finger".into()],
                object: "box".into(),
            },
            EndCondition::ContactBreak {
                force_threshold_n: 1.0,
                timeout_s: 2.0,
            },
        )
    };
    let def = |name: String, step, levels| ControllerDef {
        name: name.clone(),
        transition: name,
        step,
        levels,
    };
    vec![
        def("Loop | f".into(), StepKind::Transit, vec![vec![posture()]]),
        def(
            "Loop | 0-0".into(),
            StepKind::Transit,
            vec![vec![hold()], vec![posture()]],
        ),
        def(
            format!("{EDGE}_01"),
            StepKind::ToPregrasp,
            vec![vec![posture()]],
        ),
        def(
            format!("{EDGE}_12"),
            StepKind::Approach,
            vec![vec![close()], vec![posture()]],
        ),
        def(
            format!("{EDGE}_23"),
            StepKind::Lift,
            vec![vec![hold()], vec![posture()]],
        ),
        def(
            format!("{EDGE}_34"),
            StepKind::Depart,
            vec![vec![hold()], vec![posture()]],
        ),
        def(
            format!("{BACK}_43"),
            StepKind::ToPreplace,
            vec![vec![hold()], vec![posture()]],
        ),
        def(
            format!("{BACK}_32"),
            StepKind::Lower,
            vec![vec![hold()], vec![posture()]],
        ),
        def(
            format!("{BACK}_21"),
            StepKind::Release,
            vec![vec![open()], vec![posture()]],
        ),
        def(
            format!("{BACK}_10"),
            StepKind::Retreat,
            vec![vec![posture()]],
        ),
    ]
}

/// Straight-line planner of the gantry, believing its gripper frame is `model · correction`.
pub struct LinePlanner {
    pub goal: Se3,
    pub correction: Se3,
    pub speed: f64,
    pub calls: usize,
}

impl LinePlanner {
    pub fn new(goal: Se3) -> LinePlanner {
        LinePlanner {
            goal,
            correction: Se3::identity(),
            speed: 0.2,
            calls: 0,
        }
    }

    /// The robot configuration putting the believed gripper frame at `x_wg`.
    fn robot_at(&self, x_wg: &Se3, finger: f64, x_wo: &Se3) -> Vec<f64> {
        config(&(x_wg * self.correction.inverse()), finger, x_wo)
    }
}

fn on_table(x: &Se3) -> bool {
    (0.0..=1.0).contains(&x.translation.x) && x.translation.y.abs() <= 0.5
}

impl PlannerPort for LinePlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanningFailure> {
        self.calls += 1;
        if !on_table(&self.goal) {
            return Err(PlanningFailure::Other(
                "the goal pose lies on no support: no path found within 2000 iterations".into(),
            ));
        }
        let q0 = request.q_start.to_vec();
        let x_wo = Se3::from_quaternion_xyzw(
            [q0[11], q0[12], q0[13], q0[14]],
            Vector3::new(q0[8], q0[9], q0[10]),
        );
        let goal = self.goal;
        let lift =
            |x: &Se3, h: f64| Se3::new(x.rotation, x.translation + Vector3::new(0.0, 0.0, h));
        let f = q0[7];
        // Waypoints: (transition, from, to, configuration at the end).
        let mut steps: Vec<(String, &str, String, Vec<f64>)> = vec![];
        let held_box = |x_wg: &Se3| x_wg * x_oh().inverse();
        let mut cur_box = x_wo;
        if request.start_state == FREE {
            let pre = gripper_at_handle(&x_wo, 0.05);
            let at = gripper_at_handle(&x_wo, 0.0);
            steps.push((
                format!("{EDGE}_01"),
                FREE,
                wp("pregrasp"),
                self.robot_at(&pre, f, &x_wo),
            ));
            steps.push((
                format!("{EDGE}_12"),
                "pre",
                wp("intersec"),
                self.robot_at(&at, f, &x_wo),
            ));
            let g1 = lift(&at, 0.05);
            steps.push((
                format!("{EDGE}_23"),
                "int",
                wp("preplace"),
                self.robot_at(&g1, f, &held_box(&g1)),
            ));
            let g2 = lift(&at, 0.10);
            steps.push((
                format!("{EDGE}_34"),
                "pp",
                GRASP.into(),
                self.robot_at(&g2, f, &held_box(&g2)),
            ));
            cur_box = held_box(&g2);
        } else if request.start_state != GRASP {
            return Err(PlanningFailure::UnknownStartState {
                state: request.start_state.to_string(),
            });
        }
        let _ = HALF;
        let g_goal = gripper_at_handle(&goal, 0.0);
        let above = lift(&g_goal, cur_box.translation.z - goal.translation.z);
        steps.push((
            "Loop | 0-0".into(),
            GRASP,
            GRASP.into(),
            self.robot_at(&above, f, &held_box(&above)),
        ));
        let pp = lift(&g_goal, 0.05);
        steps.push((
            format!("{BACK}_43"),
            GRASP,
            wp("preplace"),
            self.robot_at(&pp, f, &held_box(&pp)),
        ));
        steps.push((
            format!("{BACK}_32"),
            "pp",
            wp("intersec"),
            self.robot_at(&g_goal, f, &goal),
        ));
        let back = gripper_at_handle(&goal, 0.05);
        steps.push((
            format!("{BACK}_21"),
            "int",
            wp("pregrasp"),
            self.robot_at(&back, f, &goal),
        ));
        let home = lift(&back, 0.1);
        steps.push((
            format!("{BACK}_10"),
            "pre",
            FREE.into(),
            self.robot_at(&home, f, &goal),
        ));
        // Time-parameterise each straight segment with a smooth step.
        let layout = ConfigLayout::new(&[
            JointSpace::FreeFlyer,
            JointSpace::Scalar,
            JointSpace::FreeFlyer,
        ]);
        let mut segments = vec![];
        let mut from_state = request.start_state.to_string();
        let mut q = q0.clone();
        let mut t = 0.0;
        for (transition, _, to_state, q1) in steps {
            let mut d = vec![0.0; 13];
            layout.difference(&q, &q1, &mut d);
            let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
                + 0.1 * (d[3] * d[3] + d[4] * d[4] + d[5] * d[5]).sqrt();
            let duration = (1.5 * dist / self.speed).max(0.2);
            let n = 20;
            let mut samples = vec![];
            for k in 0..=n {
                let s = k as f64 / n as f64;
                let alpha = 3.0 * s * s - 2.0 * s * s * s;
                let dalpha = (6.0 * s - 6.0 * s * s) / duration;
                let mut qs = vec![0.0; 15];
                layout.interpolate(&q, &q1, alpha, &mut qs);
                let v: Vec<f64> = d.iter().map(|x| x * dalpha).collect();
                samples.push(PlanSample {
                    t: t + s * duration,
                    q: qs,
                    v,
                });
            }
            segments.push(PlanSegment {
                transition: transition.clone(),
                waypoint_transition: None,
                controller: Some(transition),
                from_state: from_state.clone(),
                to_state: to_state.clone(),
                start_time_s: t,
                end_time_s: t + duration,
                length: dist,
                samples,
            });
            t += duration;
            from_state = to_state;
            q = q1;
        }
        Ok(Plan {
            format_version: PLAN_FORMAT_VERSION,
            seed: request.attempt as u64,
            nq: 15,
            nv: 13,
            q_names: Vec::new(),
            duration_s: t,
            statistics: PlanStatistics {
                iterations: 1,
                roadmap_nodes: 2,
                length_before_shortcut: 0.0,
                length_after_shortcut: 0.0,
                shortcuts_accepted: 0,
                detours_cut: 0,
                state_guidance: 0.0,
                sequence_walk: 0.0,
                solved_by: SearchStage::ManipulationRrt,
                state_sequence: Vec::new(),
                shortest_state_sequence: Vec::new(),
            },
            segments,
        })
    }

    fn apply_calibration(&mut self, _gripper: &str, correction: &Se3) -> Result<(), ExecError> {
        self.correction = self.correction * correction;
        Ok(())
    }
}

/// The default goal: 40 cm further along +y, rotated 90° about z.
pub fn default_goal() -> Se3 {
    box_on_table(0.5, 0.2, std::f64::consts::FRAC_PI_2)
}
