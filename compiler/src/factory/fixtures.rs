//! Task IRs built in code, for tests, benches and examples: the HPP golden cases (UR5 with
//! one box; Talos with a four-handle box), the paper's Talos box flip (same-face pairs
//! refused, static balance) and synthetic grippers x objects x handles cases.
//!
//! Geometry is plausible but irrelevant to the graph's structure: names and orders are
//! what matter. Conventions as in [`crate::ir`].

use agimus_runtime::math::Pose;
use agimus_runtime::model::{BodyDescription, RootJoint, SystemDescription, UrdfSource};

use crate::ir::{
    BalanceIr, ContactIr, GraphSettings, GripperIr, HandleIr, ObjectIr, ProblemIr, RuleIr, TaskIr,
};

/// Builds a [`TaskIr`] piece by piece (names are qualified by their owner automatically).
#[derive(Clone, Debug)]
pub struct TaskIrBuilder {
    ir: TaskIr,
}

fn square(z: f64, half: f64, up: bool) -> Vec<[f64; 3]> {
    let mut p = vec![
        [-half, -half, z],
        [half, -half, z],
        [half, half, z],
        [-half, half, z],
    ];
    if !up {
        p.reverse();
    }
    p
}

fn body(name: &str, root_joint: RootJoint) -> BodyDescription {
    BodyDescription {
        name: name.to_owned(),
        urdf: UrdfSource::Text(format!(
            "<robot name=\"{name}\"><link name=\"base_link\"/></robot>"
        )),
        srdf: None,
        root_joint,
        base_pose: Pose::IDENTITY,
        extra_frames: Vec::new(),
        translation_bounds: None,
        collision: Default::default(),
    }
}

impl TaskIrBuilder {
    /// An empty task.
    pub fn new(name: &str) -> Self {
        TaskIrBuilder {
            ir: TaskIr {
                name: name.to_owned(),
                system: SystemDescription::default(),
                grippers: Vec::new(),
                objects: Vec::new(),
                handles: Vec::new(),
                environment_contacts: Vec::new(),
                rules: None,
                balance: Vec::new(),
                settings: GraphSettings::default(),
                problem: ProblemIr::default(),
                locked_joints: Vec::new(),
                joint_bounds: Vec::new(),
                planner: crate::ir::PlannerIr::default(),
                meshes: Vec::new(),
                convex_parts: Default::default(),
            },
        }
    }

    /// Adds a robot body.
    pub fn robot(mut self, name: &str, root_joint: RootJoint) -> Self {
        self.ir.system.bodies.push(body(name, root_joint));
        self
    }

    /// Adds a gripper `<robot>/<name>` on `<robot>/<link>`, clearance 0.
    pub fn gripper(mut self, robot: &str, name: &str, link: &str) -> Self {
        self.ir.grippers.push(GripperIr {
            name: format!("{robot}/{name}"),
            robot: robot.to_owned(),
            link: format!("{robot}/{link}"),
            placement: Pose::IDENTITY,
            clearance: 0.0,
            joints: vec![format!("{robot}/{name}_finger_joint")],
            possible_handles: None,
        });
        self
    }

    /// Restricts the last gripper to these handles (`possible_grasps`).
    pub fn possible_handles(mut self, handles: &[&str]) -> Self {
        if let Some(g) = self.ir.grippers.last_mut() {
            g.possible_handles = Some(handles.iter().map(|s| (*s).to_owned()).collect());
        }
        self
    }

    /// Adds a free-flyer object resting on a 0.1 m square bottom face.
    pub fn object(mut self, name: &str) -> Self {
        self.ir.system.bodies.push(body(name, RootJoint::Freeflyer));
        self.ir.objects.push(ObjectIr {
            name: name.to_owned(),
            handles: Vec::new(),
            contacts: Vec::new(),
            physics: None,
        });
        self
    }

    /// Adds a contact polygon to the last object (`up`: outward normal +z, else -z).
    pub fn object_contact(mut self, name: &str, z: f64, up: bool) -> Self {
        if let Some(o) = self.ir.objects.last_mut() {
            o.contacts.push(ContactIr {
                name: format!("{}/{name}", o.name),
                owner: o.name.clone(),
                link: format!("{}/base_link", o.name),
                points: square(z, 0.05, up),
            });
        }
        self
    }

    /// Adds a handle to the last object, with a mask and clearance 0.05 m.
    pub fn handle(mut self, name: &str, mask: [bool; 6]) -> Self {
        let index = self.ir.handles.len();
        if let Some(o) = self.ir.objects.last_mut() {
            self.ir.handles.push(HandleIr {
                name: format!("{}/{name}", o.name),
                object: o.name.clone(),
                link: format!("{}/base_link", o.name),
                placement: Pose {
                    xyz: [0.0, 0.0, 0.05],
                    quat_xyzw: [0.0, 0.0, 0.0, 1.0],
                },
                clearance: 0.05,
                mask,
            });
            o.handles.push(index);
        }
        self
    }

    /// Adds an environment body with a 1 m square top face `<name>/top`.
    pub fn environment(mut self, name: &str) -> Self {
        self.ir.system.bodies.push(body(name, RootJoint::Fixed));
        self.ir.environment_contacts.push(ContactIr {
            name: format!("{name}/top"),
            owner: name.to_owned(),
            link: format!("{name}/base_link"),
            points: square(0.8, 0.5, true),
        });
        self
    }

    /// Adds a rule (pairs of gripper pattern, handle pattern).
    pub fn rule(mut self, grasps: &[(&str, &str)], allow: bool) -> Self {
        self.ir.rules.get_or_insert_with(Vec::new).push(RuleIr {
            grasps: grasps
                .iter()
                .map(|(g, h)| ((*g).to_owned(), (*h).to_owned()))
                .collect(),
            allow,
        });
        self
    }

    /// Adds static balance of a robot on two feet links.
    pub fn balance(mut self, robot: &str, feet: &[&str]) -> Self {
        self.ir.balance.push(BalanceIr {
            robot: robot.to_owned(),
            feet: feet.iter().map(|f| format!("{robot}/{f}")).collect(),
        });
        self
    }

    /// The task.
    pub fn build(self) -> TaskIr {
        self.ir
    }
}

/// Full 6-DOF mask.
pub const FULL_MASK: [bool; 6] = [true; 6];

/// HPP golden `ur5_1g_1o_1h`: UR5 with one gripper, a box with one handle, a table.
pub fn ur5_one_box() -> TaskIr {
    TaskIrBuilder::new("ur5_1g_1o_1h")
        .robot("ur5", RootJoint::Fixed)
        .gripper("ur5", "gripper", "tool0")
        .object("box")
        .handle("handle", FULL_MASK)
        .object_contact("bottom", -0.05, false)
        .environment("table")
        .build()
}

fn talos_base(name: &str) -> TaskIrBuilder {
    TaskIrBuilder::new(name)
        .robot("talos", RootJoint::Freeflyer)
        .gripper("talos", "left_gripper", "gripper_left_base_link")
        .gripper("talos", "right_gripper", "gripper_right_base_link")
        .object("box")
        .handle("handle1", FULL_MASK)
        .handle("handle2", FULL_MASK)
        .handle("handle3", FULL_MASK)
        .handle("handle4", FULL_MASK)
        .object_contact("bottom", -0.075, false)
        .environment("table")
}

/// HPP golden `talos_norules`: Talos, a box with handle1..handle4, a table, no rules.
pub fn talos_no_rules() -> TaskIr {
    talos_base("talos_norules").build()
}

/// The paper's box flip: the four same-face pairs (handle1/2 top, handle3/4 bottom)
/// refused, static balance on both soles (17 grasp states, 57 states, 193 transitions).
pub fn talos_box_flip() -> TaskIr {
    talos_base("talos-box-flip")
        .rule(
            &[
                ("talos/left_gripper", "box/handle[12]"),
                ("talos/right_gripper", "box/handle[12]"),
            ],
            false,
        )
        .rule(
            &[
                ("talos/left_gripper", "box/handle[34]"),
                ("talos/right_gripper", "box/handle[34]"),
            ],
            false,
        )
        .rule(&[("talos/.*", ".*")], true)
        .balance("talos", &["left_sole_link", "right_sole_link"])
        .build()
}

/// `grippers` grippers on one robot, `objects` objects with `handles` full-mask handles
/// each, one contact per object, a table, no rules.
pub fn synthetic(grippers: usize, objects: usize, handles: usize) -> TaskIr {
    let mut b = TaskIrBuilder::new(&format!("synthetic_{grippers}x{objects}x{handles}"))
        .robot("robot", RootJoint::Fixed);
    for g in 0..grippers {
        b = b.gripper("robot", &format!("g{g}"), &format!("link{g}"));
    }
    for o in 0..objects {
        b = b
            .object(&format!("o{o}"))
            .object_contact("bottom", -0.05, false);
        for h in 0..handles {
            b = b.handle(&format!("h{h}"), FULL_MASK);
        }
    }
    b.environment("table").build()
}
