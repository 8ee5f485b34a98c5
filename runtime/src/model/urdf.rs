//! The workspace's one URDF reader: [`read_urdf`] (urdf-rs) serves the model builder and,
//! through [`UrdfInfo`], the task compiler's validation.
//!
//! Contract: links and joints keep their file order; names are as written (local to the
//! body, no `<body>/` prefix); limits are in rad or m, a missing `lower`/`upper` is 0 (as
//! urdf-rs reads it). A text that is not XML, not a `<robot>`, or has an element urdf-rs
//! cannot read (a joint without a `type`, `parent` or `child`, an unknown joint type, a
//! number that does not parse) is a [`urdf_rs::UrdfError`], whose message names the
//! element and, for XML errors, the line and column.

/// A URDF as [`read_urdf`] reads it (urdf-rs's robot).
pub type UrdfRobot = urdf_rs::Robot;

/// Reads a URDF text (not a xacro file: expand it first).
pub fn read_urdf(text: &str) -> Result<UrdfRobot, urdf_rs::UrdfError> {
    urdf_rs::read_from_string(text)
}

/// The kind of a URDF joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfJointKind {
    /// Revolute, with limits.
    Revolute,
    /// Revolute without limits.
    Continuous,
    /// Prismatic, with limits.
    Prismatic,
    /// Rigid.
    Fixed,
    /// Free-flyer (6 dof).
    Floating,
    /// Planar (3 dof).
    Planar,
    /// Spherical (3 dof).
    Spherical,
}

impl UrdfJointKind {
    /// Whether the joint has exactly one coordinate.
    pub fn is_scalar(self) -> bool {
        matches!(
            self,
            UrdfJointKind::Revolute | UrdfJointKind::Continuous | UrdfJointKind::Prismatic
        )
    }
}

impl From<&urdf_rs::JointType> for UrdfJointKind {
    fn from(t: &urdf_rs::JointType) -> Self {
        match t {
            urdf_rs::JointType::Revolute => UrdfJointKind::Revolute,
            urdf_rs::JointType::Continuous => UrdfJointKind::Continuous,
            urdf_rs::JointType::Prismatic => UrdfJointKind::Prismatic,
            urdf_rs::JointType::Fixed => UrdfJointKind::Fixed,
            urdf_rs::JointType::Floating => UrdfJointKind::Floating,
            urdf_rs::JointType::Planar => UrdfJointKind::Planar,
            urdf_rs::JointType::Spherical => UrdfJointKind::Spherical,
        }
    }
}

/// One joint of a URDF, by name.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfJoint {
    /// Joint name.
    pub name: String,
    /// Joint kind.
    pub kind: UrdfJointKind,
    /// Position limits (rad or m), for revolute and prismatic joints.
    pub limits: Option<(f64, f64)>,
}

/// What a URDF declares by name: links, joints (with kinds and limits) and the collision
/// meshes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfInfo {
    /// Links, in file order.
    pub links: Vec<String>,
    /// Joints, in file order.
    pub joints: Vec<UrdfJoint>,
    /// Mesh file names of the `<collision>` geometries, as written, first use order, once.
    pub collision_meshes: Vec<String>,
}

impl UrdfInfo {
    /// The names of a URDF [`read_urdf`] read.
    pub fn of(robot: &UrdfRobot) -> Self {
        let mut collision_meshes: Vec<String> = Vec::new();
        let meshes = robot
            .links
            .iter()
            .flat_map(|l| &l.collision)
            .filter_map(|c| match &c.geometry {
                urdf_rs::Geometry::Mesh { filename, .. } => Some(filename),
                _ => None,
            });
        for file in meshes {
            if !collision_meshes.contains(file) {
                collision_meshes.push(file.clone());
            }
        }
        let joints = robot
            .joints
            .iter()
            .map(|j| {
                let kind = UrdfJointKind::from(&j.joint_type);
                let limits = matches!(kind, UrdfJointKind::Revolute | UrdfJointKind::Prismatic)
                    .then_some((j.limit.lower, j.limit.upper));
                UrdfJoint {
                    name: j.name.clone(),
                    kind,
                    limits,
                }
            })
            .collect();
        Self {
            links: robot.links.iter().map(|l| l.name.clone()).collect(),
            joints,
            collision_meshes,
        }
    }

    /// Whether there is a link of this name.
    pub fn has_link(&self, name: &str) -> bool {
        self.links.iter().any(|l| l == name)
    }

    /// The joint of this name.
    pub fn joint(&self, name: &str) -> Option<&UrdfJoint> {
        self.joints.iter().find(|j| j.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_links_joints_limits_and_collision_meshes() {
        let urdf = r#"<robot name="r">
          <link name="a"><collision><geometry><mesh filename="m.stl"/></geometry></collision>
            <collision><geometry><mesh filename="m.stl"/></geometry></collision></link>
          <link name="b"/>
          <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <limit lower="-1" upper="2" effort="1" velocity="1"/></joint></robot>"#;
        let info = UrdfInfo::of(&read_urdf(urdf).unwrap());
        assert_eq!(info.links, vec!["a", "b"]);
        assert_eq!(info.collision_meshes, vec!["m.stl"]);
        assert_eq!(info.joint("j").unwrap().limits, Some((-1.0, 2.0)));
        assert!(info.joint("j").unwrap().kind.is_scalar());
    }

    #[test]
    fn an_unknown_joint_type_is_an_error_that_names_it() {
        let urdf = r#"<robot name="r"><link name="a"/><link name="b"/>
          <joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint></robot>"#;
        let e = read_urdf(urdf).unwrap_err().to_string();
        assert!(e.contains("hinge"), "{e}");
    }

    #[test]
    fn text_that_is_not_xml_is_an_error() {
        let e = read_urdf("<robot name=\"r\"><link name=\"a\">").unwrap_err();
        assert!(!e.to_string().is_empty());
    }
}
