//! What validation needs from the models: link and joint names of a URDF, and the HPP
//! elements (`<gripper>`, `<handle>`, `<contact>`) and `<group_state>`s of an SRDF.
//!
//! Conventions: names are local to the body (no `<body>/` prefix); SRDF positions are read
//! from the attributes `xyz="x y z"` with `xyzw="qx qy qz qw"` or `rpy="r p y"`, or from the
//! text `x y z qw qx qy qz` (HPP's form, scalar first); quaternions are returned (x, y, z,
//! w). Joint limits are in rad or m.

use agimus_runtime::math::Pose;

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

/// One joint of a URDF.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfJoint {
    /// Joint name.
    pub name: String,
    /// Joint kind.
    pub kind: UrdfJointKind,
    /// Position limits (rad or m), for revolute and prismatic joints.
    pub limits: Option<(f64, f64)>,
}

/// Link and joint names of a URDF.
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
    /// Whether there is a link of this name.
    pub fn has_link(&self, name: &str) -> bool {
        self.links.iter().any(|l| l == name)
    }

    /// The joint of this name.
    pub fn joint(&self, name: &str) -> Option<&UrdfJoint> {
        self.joints.iter().find(|j| j.name == name)
    }
}

/// Reads link and joint names (and limits) of a URDF text.
pub fn read_urdf(text: &str) -> Result<UrdfInfo, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| e.to_string())?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(format!(
            "the root element is <{}>, expected <robot>",
            root.tag_name().name()
        ));
    }
    let mut info = UrdfInfo::default();
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => {
                let name = node.attribute("name").ok_or("a <link> has no name")?;
                info.links.push(name.to_string());
                let meshes = node
                    .children()
                    .filter(|c| c.has_tag_name("collision"))
                    .flat_map(|c| c.descendants())
                    .filter(|m| m.has_tag_name("mesh"))
                    .filter_map(|m| m.attribute("filename"));
                for file in meshes {
                    if !info.collision_meshes.iter().any(|f| f == file) {
                        info.collision_meshes.push(file.to_string());
                    }
                }
            }
            "joint" => {
                let name = node.attribute("name").ok_or("a <joint> has no name")?;
                let kind = match node.attribute("type") {
                    Some("revolute") => UrdfJointKind::Revolute,
                    Some("continuous") => UrdfJointKind::Continuous,
                    Some("prismatic") => UrdfJointKind::Prismatic,
                    Some("fixed") => UrdfJointKind::Fixed,
                    Some("floating") => UrdfJointKind::Floating,
                    Some("planar") => UrdfJointKind::Planar,
                    Some(other) => {
                        return Err(format!("joint `{name}` has an unknown type `{other}`"))
                    }
                    None => return Err(format!("joint `{name}` has no type")),
                };
                let limits = match kind {
                    UrdfJointKind::Revolute | UrdfJointKind::Prismatic => {
                        let limit = node.children().find(|c| c.has_tag_name("limit"));
                        let read = |attr: &str| -> Result<f64, String> {
                            match limit.and_then(|l| l.attribute(attr)) {
                                None => Ok(0.0),
                                Some(v) => v.trim().parse().map_err(|_| {
                                    format!("joint `{name}`: limit {attr}=\"{v}\" is not a number")
                                }),
                            }
                        };
                        Some((read("lower")?, read("upper")?))
                    }
                    _ => None,
                };
                info.joints.push(UrdfJoint {
                    name: name.to_string(),
                    kind,
                    limits,
                });
            }
            _ => {}
        }
    }
    Ok(info)
}

/// An HPP `<gripper>` element.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfGripper {
    /// Name.
    pub name: String,
    /// Link.
    pub link: String,
    /// `X_LG`.
    pub pose: Pose,
    /// Clearance (m).
    pub clearance: f64,
    /// Finger joints.
    pub joints: Vec<String>,
    /// Line of the element in the SRDF (1-based).
    pub line: u32,
}

/// An HPP `<handle>` element.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfHandle {
    /// Name.
    pub name: String,
    /// Link.
    pub link: String,
    /// `X_LH`.
    pub pose: Pose,
    /// Clearance (m).
    pub clearance: f64,
    /// Mask (x, y, z, rx, ry, rz).
    pub mask: [bool; 6],
    /// `<mask_complement>`, when written.
    pub mask_complement: Option<[bool; 6]>,
    /// `approaching_direction`, when written.
    pub approaching_direction: Option<[f64; 3]>,
    /// Line of the element in the SRDF (1-based).
    pub line: u32,
}

/// An HPP `<contact>` element.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfContact {
    /// Name.
    pub name: String,
    /// Link.
    pub link: String,
    /// The polygon's vertices in the link frame (m), in `<shape>` order.
    pub points: Vec<[f64; 3]>,
    /// Line of the element in the SRDF (1-based).
    pub line: u32,
}

/// A `<group_state>`: joint name -> values (one for 1-dof joints, 7 for a free-flyer
/// `x y z qx qy qz qw`).
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfGroupState {
    /// Name.
    pub name: String,
    /// Joint values, in file order.
    pub joints: Vec<(String, Vec<f64>)>,
}

/// A `<disable_collisions>` pair of an SRDF, with its line.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfDisabledPair {
    /// The two link names, as written.
    pub links: [String; 2],
    /// Line of the element (1-based).
    pub line: u32,
}

/// What an SRDF holds that the task needs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SrdfInfo {
    /// Link pairs never checked for collision.
    pub disabled_pairs: Vec<SrdfDisabledPair>,
    /// Grippers.
    pub grippers: Vec<SrdfGripper>,
    /// Handles.
    pub handles: Vec<SrdfHandle>,
    /// Contacts.
    pub contacts: Vec<SrdfContact>,
    /// Group states.
    pub group_states: Vec<SrdfGroupState>,
}

/// Reads the HPP elements and group states of an SRDF text, with the runtime's SRDF
/// reader ([`agimus_runtime::model::srdf::parse_srdf`]). A contact with several `<shape>`
/// polygons gives one contact per polygon, named `<name>`, `<name>_1`, `<name>_2`, ...
pub fn read_srdf(text: &str) -> Result<SrdfInfo, String> {
    let srdf = agimus_runtime::model::srdf::parse_srdf(text).map_err(|e| e.to_string())?;
    let mut info = SrdfInfo::default();
    for g in srdf.grippers {
        info.grippers.push(SrdfGripper {
            pose: g.placement.to_pose(),
            name: g.name,
            link: g.link,
            clearance: g.clearance,
            joints: g.joints,
            line: g.position.line,
        });
    }
    for h in srdf.handles {
        info.handles.push(SrdfHandle {
            pose: h.placement.to_pose(),
            name: h.name,
            link: h.link,
            clearance: h.clearance,
            mask: h.mask,
            mask_complement: h.mask_complement,
            approaching_direction: h.approaching_direction,
            line: h.position.line,
        });
    }
    for c in srdf.contacts {
        let all: Vec<[f64; 3]> = c.points.iter().map(|p| [p.x, p.y, p.z]).collect();
        let shapes = if c.shapes.is_empty() {
            vec![(0..all.len()).collect()]
        } else {
            c.shapes.clone()
        };
        for (k, shape) in shapes.iter().enumerate() {
            let points = shape
                .iter()
                .map(|&i| {
                    all.get(i).copied().ok_or_else(|| {
                        format!("contact `{}`: shape index {i} names no point", c.name)
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            info.contacts.push(SrdfContact {
                name: if k == 0 {
                    c.name.clone()
                } else {
                    format!("{}_{k}", c.name)
                },
                link: c.link.clone(),
                points,
                line: c.position.line,
            });
        }
    }
    for s in srdf.group_states {
        info.group_states.push(SrdfGroupState {
            name: s.name,
            joints: s.joints.into_iter().map(|j| (j.joint, j.values)).collect(),
        });
    }
    for d in srdf.disabled_collisions {
        info.disabled_pairs.push(SrdfDisabledPair {
            links: [d.link1, d.link2],
            line: d.position.line,
        });
    }
    Ok(info)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_hpp_elements_in_both_position_forms() {
        let srdf = r#"<robot name="r">
          <gripper name="g" clearance="0.03"><position>0 0 0.1 1 0 0 0</position><link name="tool0"/><joint name="f"/></gripper>
          <handle name="h" clearance="0.05"><position xyz="1 2 3" xyzw="0 0 1 0"/><link name="base_link"/><mask>1 1 1 0 0 1</mask></handle>
          <contact name="c"><link name="base_link"/><point>0 0 0 1 0 0 1 1 0 0 1 0</point><shape>4 0 1 2 3</shape></contact>
          <group_state name="home" group="all"><joint name="j" value="0.5"/></group_state>
        </robot>"#;
        let info = read_srdf(srdf).unwrap();
        assert_eq!(info.grippers[0].line, 2);
        assert_eq!(info.grippers[0].pose.quat_xyzw, [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(info.grippers[0].pose.xyz, [0.0, 0.0, 0.1]);
        assert_eq!(info.grippers[0].joints, vec!["f"]);
        let q = info.handles[0].pose.quat_xyzw;
        assert!(
            (q[2].abs() - 1.0).abs() < 1e-12 && q[0].abs() + q[1].abs() + q[3].abs() < 1e-12,
            "{q:?}"
        );
        assert_eq!(info.handles[0].mask, [true, true, true, false, false, true]);
        assert_eq!(info.contacts[0].points.len(), 4);
        assert_eq!(
            info.group_states[0].joints,
            vec![("j".to_string(), vec![0.5])]
        );
    }

    #[test]
    fn reads_urdf_links_joints_and_limits() {
        let urdf = r#"<robot name="r"><link name="a"/><link name="b"/>
          <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="2" effort="1" velocity="1"/></joint></robot>"#;
        let info = read_urdf(urdf).unwrap();
        assert_eq!(info.links, vec!["a", "b"]);
        assert!(info.collision_meshes.is_empty());
        assert_eq!(info.joint("j").unwrap().limits, Some((-1.0, 2.0)));
    }
}
