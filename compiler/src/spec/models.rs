//! What validation needs from the models: link and joint names of a URDF (the runtime's
//! reader, [`UrdfInfo`]), and the HPP elements (`<gripper>`, `<handle>`, `<contact>`) and
//! `<group_state>`s of an SRDF.
//!
//! Conventions: names are local to the body (no `<body>/` prefix); SRDF positions are read
//! from the attributes `xyz="x y z"` with `xyzw="qx qy qz qw"` or `rpy="r p y"`, or from the
//! text `x y z qw qx qy qz` (HPP's form, scalar first); quaternions are returned (x, y, z,
//! w). Joint limits are in rad or m.

use agimus_runtime::math::Pose;

pub use agimus_runtime::model::urdf::UrdfInfo;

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
    /// Name: the `<contact>`'s for its first polygon, `<name>_<k>` for polygon `k`.
    pub name: String,
    /// The `<contact>` element's name, shared by all its polygons.
    pub element: String,
    /// The polygon's index among the element's `<shape>` polygons (0-based).
    pub polygon: usize,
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

/// Why an SRDF could not be read for validation.
#[derive(Debug, thiserror::Error)]
pub enum SrdfReadError {
    /// The runtime's SRDF reader refused the text.
    #[error(transparent)]
    Srdf(#[from] agimus_runtime::model::ModelError),
    /// A `<shape>` of a contact names a point index the contact does not have.
    #[error("contact `{contact}`: shape index {index} names no point")]
    ShapeIndex {
        /// The contact's name.
        contact: String,
        /// The index, 0-based.
        index: usize,
    },
}

/// Reads the HPP elements and group states of an SRDF text, with the runtime's SRDF
/// reader ([`agimus_runtime::model::srdf::parse_srdf`]). A contact with several `<shape>`
/// polygons gives one contact per polygon, named `<name>`, `<name>_1`, `<name>_2`, ...
pub fn read_srdf(text: &str) -> Result<SrdfInfo, SrdfReadError> {
    let srdf = agimus_runtime::model::srdf::parse_srdf(text)?;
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
                    all.get(i)
                        .copied()
                        .ok_or_else(|| SrdfReadError::ShapeIndex {
                            contact: c.name.clone(),
                            index: i,
                        })
                })
                .collect::<Result<Vec<_>, _>>()?;
            info.contacts.push(SrdfContact {
                name: if k == 0 {
                    c.name.clone()
                } else {
                    format!("{}_{k}", c.name)
                },
                element: c.name.clone(),
                polygon: k,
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
}
