//! What validation needs from the models: link and joint names of a URDF, and the HPP
//! elements (`<gripper>`, `<handle>`, `<contact>`) and `<group_state>`s of an SRDF.
//!
//! Conventions: names are local to the body (no `<body>/` prefix); SRDF positions are read
//! from the attributes `xyz="x y z"` with `xyzw="qx qy qz qw"` or `rpy="r p y"`, or from the
//! text `x y z qw qx qy qz` (HPP's form, scalar first); quaternions are returned (x, y, z,
//! w). Joint limits are in rad or m.

use agimus_runtime::math::Pose;

use super::pose::quat_from_rpy;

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

/// Whether a text is a xacro file (uses the xacro namespace or `xacro:` elements).
pub fn is_xacro(text: &str) -> bool {
    text.contains("xmlns:xacro") || text.contains("<xacro:")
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

/// What an SRDF holds that the task needs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SrdfInfo {
    /// Grippers.
    pub grippers: Vec<SrdfGripper>,
    /// Handles.
    pub handles: Vec<SrdfHandle>,
    /// Contacts.
    pub contacts: Vec<SrdfContact>,
    /// Group states.
    pub group_states: Vec<SrdfGroupState>,
}

fn numbers(text: &str, what: &str) -> Result<Vec<f64>, String> {
    text.split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("{what}: `{t}` is not a number"))
        })
        .collect()
}

fn fixed<const N: usize>(text: &str, what: &str) -> Result<[f64; N], String> {
    let v = numbers(text, what)?;
    v.try_into()
        .map_err(|v: Vec<f64>| format!("{what}: expected {N} numbers, found {}", v.len()))
}

fn element_name(node: roxmltree::Node<'_, '_>, what: &str) -> Result<String, String> {
    node.attribute("name")
        .map(str::to_string)
        .ok_or_else(|| format!("a <{what}> has no name"))
}

fn child_name(node: roxmltree::Node<'_, '_>, child: &str, owner: &str) -> Result<String, String> {
    node.children()
        .find(|c| c.has_tag_name(child))
        .and_then(|c| c.attribute("name"))
        .map(str::to_string)
        .ok_or_else(|| format!("`{owner}` has no <{child} name=...>"))
}

fn position(node: roxmltree::Node<'_, '_>, owner: &str) -> Result<Pose, String> {
    let Some(p) = node.children().find(|c| c.has_tag_name("position")) else {
        return Ok(Pose::IDENTITY);
    };
    let what = format!("position of `{owner}`");
    if let Some(xyz) = p.attribute("xyz") {
        let xyz = fixed::<3>(xyz, &what)?;
        let quat = match (p.attribute("xyzw"), p.attribute("rpy")) {
            (Some(q), _) => fixed::<4>(q, &what)?,
            (None, Some(rpy)) => quat_from_rpy(fixed::<3>(rpy, &what)?),
            (None, None) => [0.0, 0.0, 0.0, 1.0],
        };
        return Ok(Pose {
            xyz,
            quat_xyzw: quat,
        });
    }
    let v = fixed::<7>(p.text().unwrap_or(""), &what)?;
    Ok(Pose {
        xyz: [v[0], v[1], v[2]],
        quat_xyzw: [v[4], v[5], v[6], v[3]],
    })
}

fn clearance(node: roxmltree::Node<'_, '_>, owner: &str) -> Result<f64, String> {
    match node.attribute("clearance") {
        None => Ok(0.0),
        Some(c) => c
            .trim()
            .parse()
            .map_err(|_| format!("clearance of `{owner}`: `{c}` is not a number")),
    }
}

/// Reads the HPP elements and group states of an SRDF text.
pub fn read_srdf(text: &str) -> Result<SrdfInfo, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| e.to_string())?;
    let root = doc.root_element();
    let mut info = SrdfInfo::default();
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "gripper" => {
                let name = element_name(node, "gripper")?;
                info.grippers.push(SrdfGripper {
                    link: child_name(node, "link", &name)?,
                    pose: position(node, &name)?,
                    clearance: clearance(node, &name)?,
                    joints: node
                        .children()
                        .filter(|c| c.has_tag_name("joint"))
                        .filter_map(|c| c.attribute("name").map(str::to_string))
                        .collect(),
                    name,
                });
            }
            "handle" => {
                let name = element_name(node, "handle")?;
                let mask = match node.children().find(|c| c.has_tag_name("mask")) {
                    None => [true; 6],
                    Some(m) => fixed::<6>(m.text().unwrap_or(""), &format!("mask of `{name}`"))?
                        .map(|v| v != 0.0),
                };
                info.handles.push(SrdfHandle {
                    link: child_name(node, "link", &name)?,
                    pose: position(node, &name)?,
                    clearance: clearance(node, &name)?,
                    mask,
                    name,
                });
            }
            "contact" => {
                let name = element_name(node, "contact")?;
                let link = child_name(node, "link", &name)?;
                let what = format!("points of `{name}`");
                let raw = numbers(
                    node.children()
                        .find(|c| c.has_tag_name("point"))
                        .and_then(|c| c.text())
                        .unwrap_or(""),
                    &what,
                )?;
                if raw.len() % 3 != 0 {
                    return Err(format!(
                        "{what}: {} numbers is not a multiple of 3",
                        raw.len()
                    ));
                }
                let all: Vec<[f64; 3]> = raw.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                let points = match node.children().find(|c| c.has_tag_name("shape")) {
                    None => all,
                    Some(shape) => {
                        let idx =
                            numbers(shape.text().unwrap_or(""), &format!("shape of `{name}`"))?;
                        let count = idx.first().copied().unwrap_or(0.0) as usize;
                        idx.iter()
                            .skip(1)
                            .take(count)
                            .map(|&i| {
                                all.get(i as usize)
                                    .copied()
                                    .ok_or_else(|| format!("shape of `{name}`: no point {i}"))
                            })
                            .collect::<Result<_, _>>()?
                    }
                };
                info.contacts.push(SrdfContact { name, link, points });
            }
            "group_state" => {
                let name = element_name(node, "group_state")?;
                let mut joints = Vec::new();
                for j in node.children().filter(|c| c.has_tag_name("joint")) {
                    let jn = element_name(j, "joint")?;
                    let values = numbers(
                        j.attribute("value").unwrap_or(""),
                        &format!("value of `{jn}` in `{name}`"),
                    )?;
                    joints.push((jn, values));
                }
                info.group_states.push(SrdfGroupState { name, joints });
            }
            _ => {}
        }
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
        assert_eq!(info.grippers[0].pose.quat_xyzw, [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(info.grippers[0].pose.xyz, [0.0, 0.0, 0.1]);
        assert_eq!(info.grippers[0].joints, vec!["f"]);
        assert_eq!(info.handles[0].pose.quat_xyzw, [0.0, 0.0, 1.0, 0.0]);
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
        assert_eq!(info.joint("j").unwrap().limits, Some((-1.0, 2.0)));
        assert!(is_xacro(
            r#"<robot xmlns:xacro="http://www.ros.org/wiki/xacro">"#
        ));
    }
}
