//! [`parse_srdf`]: the SRDF reader (MoveIt semantic description plus HPP's elements).
//!
//! Read: `<disable_collisions link1 link2 reason>`, `<group>` (joints, links, chains,
//! subgroups), `<group_state>` (named joint values; a free-flyer value is
//! `x y z qx qy qz qw`), and HPP's `<gripper>`, `<handle>` and `<contact>`. Other elements
//! are ignored. Names are the body's local URDF names (no `<body>/` prefix).
//!
//! Conventions of the HPP elements, every form HPP's SRDF reader accepts: a `<position>`
//! given as text is `x y z qw qx qy qz` (scalar FIRST); given as attributes it is
//! `xyz="x y z"` (default 0) with at most one rotation, `wxyz="qw qx qy qz"`,
//! `xyzw="qx qy qz qw"` (scalar last) or `rpy="roll pitch yaw"` (default identity);
//! quaternions are normalised. HPP's older element names `<local_position>` (handles) and
//! `<handle_position_in_joint>` (grippers) are read as `<position>`. The placement is that
//! of the gripper/handle frame in its link frame, `X_LG`, in metres. A handle `<mask>` has
//! 6 flags (x y z rx ry rz; 1 = constrained); `<mask_complement>` and
//! `approaching_direction` are read and reported to the caller. A `<contact>` lists
//! `<point>` xyz triples in the link frame and `<shape>` polygons `n i0 .. i(n-1)`
//! (possibly several in one `<shape>`), or HPP's older `<triangle>` index triples.
//! Every item keeps its [`SrdfPosition`] so callers can report it.

use nalgebra::Vector3;

use super::ModelError;
use crate::math::Se3;

/// Where an element starts in the SRDF text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct SrdfPosition {
    /// Byte offset of the element's `<`.
    pub offset: usize,
    /// Line (1-based).
    pub line: u32,
    /// Column (1-based).
    pub column: u32,
}

/// `<disable_collisions>`: a link pair never checked for collision.
#[derive(Clone, Debug, PartialEq)]
pub struct DisabledCollision {
    /// First link.
    pub link1: String,
    /// Second link.
    pub link2: String,
    /// The `reason` attribute (Adjacent, Never, ...), if any.
    pub reason: Option<String>,
    /// Where it is.
    pub position: SrdfPosition,
}

/// `<chain base_link tip_link>` inside a group.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SrdfChain {
    /// Base link.
    pub base_link: String,
    /// Tip link.
    pub tip_link: String,
}

/// `<group>`: joints, links, chains and subgroups.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfGroup {
    /// Group name.
    pub name: String,
    /// `<joint name>` children.
    pub joints: Vec<String>,
    /// `<link name>` children.
    pub links: Vec<String>,
    /// `<chain>` children.
    pub chains: Vec<SrdfChain>,
    /// `<group name>` children (subgroups).
    pub subgroups: Vec<String>,
    /// Where it is.
    pub position: SrdfPosition,
}

/// One `<joint name value>` of a group state.
#[derive(Clone, Debug, PartialEq)]
pub struct JointValue {
    /// Joint name.
    pub joint: String,
    /// Values (1 for a scalar joint; 7 for a free-flyer `x y z qx qy qz qw`).
    pub values: Vec<f64>,
}

/// `<group_state name group>`: named joint values.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupState {
    /// State name (e.g. `half_sitting`).
    pub name: String,
    /// The group it is for.
    pub group: String,
    /// Joint values in document order.
    pub joints: Vec<JointValue>,
    /// Where it is.
    pub position: SrdfPosition,
}

/// HPP `<gripper name clearance>`.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfGripper {
    /// Gripper name.
    pub name: String,
    /// Link the gripper frame is attached to.
    pub link: String,
    /// Placement of the gripper frame in the link frame, `X_LG`.
    pub placement: Se3,
    /// Clearance (m), 0 when absent.
    pub clearance: f64,
    /// Joints of the gripper's fingers (`<joint name>` children).
    pub joints: Vec<String>,
    /// Where it is.
    pub position: SrdfPosition,
}

/// HPP `<handle name clearance>`.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfHandle {
    /// Handle name.
    pub name: String,
    /// Link the handle frame is attached to.
    pub link: String,
    /// Placement of the handle frame in the link frame, `X_LH`.
    pub placement: Se3,
    /// Clearance (m), 0 when absent.
    pub clearance: f64,
    /// Constrained degrees of freedom (x y z rx ry rz); all true when absent.
    pub mask: [bool; 6],
    /// `<mask_complement>`: the degrees of freedom the grasp complement holds, when written
    /// (HPP's default is the negation of `mask`).
    pub mask_complement: Option<[bool; 6]>,
    /// `approaching_direction` (handle frame), when written (HPP's default is x).
    pub approaching_direction: Option<[f64; 3]>,
    /// Where it is.
    pub position: SrdfPosition,
}

/// HPP `<contact name>`: convex polygons on a link.
#[derive(Clone, Debug, PartialEq)]
pub struct SrdfContact {
    /// Contact name.
    pub name: String,
    /// Link.
    pub link: String,
    /// Vertices (m) in the link frame.
    pub points: Vec<Vector3<f64>>,
    /// Polygons as indices into `points`; outward normal `(p1 - p0) × (p2 - p1)`.
    pub shapes: Vec<Vec<usize>>,
    /// Where it is.
    pub position: SrdfPosition,
}

/// What an SRDF says.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Srdf {
    /// The `<robot name>` attribute.
    pub robot_name: Option<String>,
    /// Disabled collision pairs.
    pub disabled_collisions: Vec<DisabledCollision>,
    /// Groups.
    pub groups: Vec<SrdfGroup>,
    /// Group states.
    pub group_states: Vec<GroupState>,
    /// HPP grippers.
    pub grippers: Vec<SrdfGripper>,
    /// HPP handles.
    pub handles: Vec<SrdfHandle>,
    /// HPP contact surfaces.
    pub contacts: Vec<SrdfContact>,
}

/// Parses an SRDF document.
pub fn parse_srdf(text: &str) -> Result<Srdf, ModelError> {
    let doc = roxmltree::Document::parse(text).map_err(|source| ModelError::SrdfXml { source })?;
    let root = doc.root_element();
    let mut srdf = Srdf {
        robot_name: root.attribute("name").map(str::to_owned),
        ..Srdf::default()
    };
    let ctx = Ctx { doc: &doc };
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "disable_collisions" => srdf.disabled_collisions.push(DisabledCollision {
                link1: ctx.attr(node, "link1")?.to_owned(),
                link2: ctx.attr(node, "link2")?.to_owned(),
                reason: node.attribute("reason").map(str::to_owned),
                position: ctx.pos(node),
            }),
            "group" => srdf.groups.push(ctx.group(node)?),
            "group_state" => srdf.group_states.push(ctx.group_state(node)?),
            "gripper" => srdf.grippers.push(SrdfGripper {
                name: ctx.attr(node, "name")?.to_owned(),
                link: ctx.child_link(node)?,
                placement: ctx.placement(node, "handle_position_in_joint")?,
                clearance: ctx.clearance(node)?,
                joints: elements(node, "joint")
                    .map(|j| ctx.attr(j, "name").map(str::to_owned))
                    .collect::<Result<_, _>>()?,
                position: ctx.pos(node),
            }),
            "handle" => srdf.handles.push(SrdfHandle {
                name: ctx.attr(node, "name")?.to_owned(),
                link: ctx.child_link(node)?,
                placement: ctx.placement(node, "local_position")?,
                clearance: ctx.clearance(node)?,
                mask: ctx.flags(node, "mask")?.unwrap_or([true; 6]),
                mask_complement: ctx.flags(node, "mask_complement")?,
                approaching_direction: ctx.direction(node)?,
                position: ctx.pos(node),
            }),
            "contact" => srdf.contacts.push(ctx.contact(node)?),
            _ => {}
        }
    }
    Ok(srdf)
}

type Node<'a, 'i> = roxmltree::Node<'a, 'i>;

fn elements<'a, 'i>(node: Node<'a, 'i>, tag: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |n| n.is_element() && n.tag_name().name() == tag)
}

struct Ctx<'a, 'i> {
    doc: &'a roxmltree::Document<'i>,
}

impl<'a, 'i> Ctx<'a, 'i> {
    fn pos(&self, node: Node) -> SrdfPosition {
        let offset = node.range().start;
        let p = self.doc.text_pos_at(offset);
        SrdfPosition {
            offset,
            line: p.row,
            column: p.col,
        }
    }

    fn attr<'n>(&self, node: Node<'n, 'i>, attribute: &'static str) -> Result<&'n str, ModelError> {
        node.attribute(attribute).ok_or_else(|| {
            let p = self.pos(node);
            ModelError::SrdfMissingAttribute {
                element: node.tag_name().name().to_owned(),
                attribute,
                line: p.line,
                column: p.column,
            }
        })
    }

    fn child<'n>(
        &self,
        node: Node<'n, 'i>,
        child: &'static str,
    ) -> Result<Node<'n, 'i>, ModelError> {
        elements(node, child).next().ok_or_else(|| {
            let p = self.pos(node);
            ModelError::SrdfMissingChild {
                element: node.tag_name().name().to_owned(),
                child,
                line: p.line,
                column: p.column,
            }
        })
    }

    fn numbers(&self, node: Node, text: &str) -> Result<Vec<f64>, ModelError> {
        text.split_whitespace()
            .map(|t| {
                t.parse::<f64>().map_err(|_| {
                    let p = self.pos(node);
                    ModelError::SrdfInvalidNumber {
                        element: node.tag_name().name().to_owned(),
                        text: t.to_owned(),
                        line: p.line,
                        column: p.column,
                    }
                })
            })
            .collect()
    }

    fn exactly(
        &self,
        node: Node,
        values: Vec<f64>,
        n: usize,
        expected: &'static str,
    ) -> Result<Vec<f64>, ModelError> {
        if values.len() == n {
            Ok(values)
        } else {
            let p = self.pos(node);
            Err(ModelError::SrdfValueCount {
                element: node.tag_name().name().to_owned(),
                expected,
                found: values.len(),
                line: p.line,
                column: p.column,
            })
        }
    }

    fn child_link(&self, node: Node) -> Result<String, ModelError> {
        let link = self.child(node, "link")?;
        Ok(self.attr(link, "name")?.to_owned())
    }

    fn clearance(&self, node: Node) -> Result<f64, ModelError> {
        match node.attribute("clearance") {
            None => Ok(0.0),
            Some(t) => {
                let v = self.numbers(node, t)?;
                Ok(self.exactly(node, v, 1, "1 value (clearance, m)")?[0])
            }
        }
    }

    /// The placement of a gripper or handle: its `<position>` child (HPP's older names
    /// `<handle_position_in_joint>` for grippers and `<local_position>` for handles are read
    /// too); identity when there is none.
    fn placement(&self, node: Node, legacy: &'static str) -> Result<Se3, ModelError> {
        let mut positions = elements(node, "position");
        let Some(pos) = positions.next().or_else(|| elements(node, legacy).next()) else {
            return Ok(Se3::identity());
        };
        if positions.next().is_some() {
            let p = self.pos(node);
            return Err(ModelError::SrdfValueCount {
                element: node.tag_name().name().to_owned(),
                expected: "exactly one <position>",
                found: 2,
                line: p.line,
                column: p.column,
            });
        }
        self.position(pos)
    }

    /// A `<position>` element, in every form HPP reads: text `x y z qw qx qy qz` (scalar
    /// first), or attributes `xyz="x y z"` (default 0) with at most one of `rpy="r p y"`,
    /// `wxyz="qw qx qy qz"` and `xyzw="qx qy qz qw"` (default identity). Quaternions are
    /// normalised, as HPP does.
    fn position(&self, pos: Node) -> Result<Se3, ModelError> {
        let text = pos.text().unwrap_or("");
        if !text.trim().is_empty() {
            let v = self.numbers(pos, text)?;
            let v = self.exactly(pos, v, 7, "7 values (x y z qw qx qy qz, scalar first)")?;
            let q = [v[4], v[5], v[6], v[3]];
            return self.checked(
                pos,
                Se3::from_quaternion_xyzw(q, Vector3::new(v[0], v[1], v[2])),
                q,
            );
        }
        let t = match pos.attribute("xyz") {
            Some(xyz) => {
                let t = self.exactly(pos, self.numbers(pos, xyz)?, 3, "3 values (xyz, m)")?;
                Vector3::new(t[0], t[1], t[2])
            }
            None => Vector3::zeros(),
        };
        let rotations: Vec<&str> = ["rpy", "wxyz", "xyzw"]
            .into_iter()
            .filter(|a| pos.attribute(*a).is_some())
            .collect();
        if rotations.len() > 1 {
            let p = self.pos(pos);
            return Err(ModelError::SrdfValueCount {
                element: "position".to_owned(),
                expected: "at most one of the rotation attributes rpy, wxyz, xyzw",
                found: rotations.len(),
                line: p.line,
                column: p.column,
            });
        }
        if let Some(r) = pos.attribute("rpy") {
            let r = self.exactly(pos, self.numbers(pos, r)?, 3, "3 values (rpy, rad)")?;
            return Ok(Se3::from_rpy(r[0], r[1], r[2], t));
        }
        if let Some(q) = pos.attribute("wxyz") {
            let q = self.exactly(pos, self.numbers(pos, q)?, 4, "4 values (wxyz quaternion)")?;
            let q = [q[1], q[2], q[3], q[0]];
            return self.checked(pos, Se3::from_quaternion_xyzw(q, t), q);
        }
        if let Some(q) = pos.attribute("xyzw") {
            let q = self.exactly(pos, self.numbers(pos, q)?, 4, "4 values (xyzw quaternion)")?;
            let q = [q[0], q[1], q[2], q[3]];
            return self.checked(pos, Se3::from_quaternion_xyzw(q, t), q);
        }
        Ok(Se3::from_translation(t))
    }

    fn checked(&self, node: Node, x: Se3, q: [f64; 4]) -> Result<Se3, ModelError> {
        let n2: f64 = q.iter().map(|c| c * c).sum();
        if n2 > 1e-12 && n2.is_finite() {
            Ok(x)
        } else {
            let p = self.pos(node);
            Err(ModelError::SrdfInvalidNumber {
                element: node.tag_name().name().to_owned(),
                text: "zero quaternion".to_owned(),
                line: p.line,
                column: p.column,
            })
        }
    }

    /// Six flags (x y z rx ry rz) of the first `<tag>` child (`1`/`0`, `true`/`false`).
    fn flags(&self, node: Node, tag: &'static str) -> Result<Option<[bool; 6]>, ModelError> {
        let Some(m) = elements(node, tag).next() else {
            return Ok(None);
        };
        let text = m.text().unwrap_or("");
        let mut flags = Vec::new();
        for t in text.split_whitespace() {
            flags.push(match t {
                "1" | "true" | "True" => true,
                "0" | "false" | "False" => false,
                _ => {
                    let p = self.pos(m);
                    return Err(ModelError::SrdfInvalidNumber {
                        element: tag.to_owned(),
                        text: t.to_owned(),
                        line: p.line,
                        column: p.column,
                    });
                }
            });
        }
        if flags.len() != 6 {
            let p = self.pos(m);
            return Err(ModelError::SrdfValueCount {
                element: tag.to_owned(),
                expected: "6 flags (x y z rx ry rz)",
                found: flags.len(),
                line: p.line,
                column: p.column,
            });
        }
        let mut out = [true; 6];
        out.copy_from_slice(&flags);
        Ok(Some(out))
    }

    /// The `approaching_direction="x y z"` attribute of a handle, if written.
    fn direction(&self, node: Node) -> Result<Option<[f64; 3]>, ModelError> {
        let Some(text) = node.attribute("approaching_direction") else {
            return Ok(None);
        };
        let v = self.exactly(node, self.numbers(node, text)?, 3, "3 values (direction)")?;
        Ok(Some([v[0], v[1], v[2]]))
    }

    fn group(&self, node: Node) -> Result<SrdfGroup, ModelError> {
        let mut g = SrdfGroup {
            name: self.attr(node, "name")?.to_owned(),
            joints: Vec::new(),
            links: Vec::new(),
            chains: Vec::new(),
            subgroups: Vec::new(),
            position: self.pos(node),
        };
        for c in node.children().filter(|n| n.is_element()) {
            match c.tag_name().name() {
                "joint" => g.joints.push(self.attr(c, "name")?.to_owned()),
                "link" => g.links.push(self.attr(c, "name")?.to_owned()),
                "group" => g.subgroups.push(self.attr(c, "name")?.to_owned()),
                "chain" => g.chains.push(SrdfChain {
                    base_link: self.attr(c, "base_link")?.to_owned(),
                    tip_link: self.attr(c, "tip_link")?.to_owned(),
                }),
                _ => {}
            }
        }
        Ok(g)
    }

    fn group_state(&self, node: Node) -> Result<GroupState, ModelError> {
        let mut joints = Vec::new();
        for j in elements(node, "joint") {
            joints.push(JointValue {
                joint: self.attr(j, "name")?.to_owned(),
                values: self.numbers(j, self.attr(j, "value")?)?,
            });
        }
        Ok(GroupState {
            name: self.attr(node, "name")?.to_owned(),
            group: self.attr(node, "group")?.to_owned(),
            joints,
            position: self.pos(node),
        })
    }

    fn contact(&self, node: Node) -> Result<SrdfContact, ModelError> {
        let name = self.attr(node, "name")?.to_owned();
        let link = self.child_link(node)?;
        let pnode = self.child(node, "point")?;
        let flat = self.numbers(pnode, pnode.text().unwrap_or(""))?;
        if flat.len() % 3 != 0 || flat.is_empty() {
            let p = self.pos(pnode);
            return Err(ModelError::SrdfValueCount {
                element: "point".to_owned(),
                expected: "a non-empty list of x y z triples",
                found: flat.len(),
                line: p.line,
                column: p.column,
            });
        }
        let points: Vec<Vector3<f64>> = flat
            .chunks_exact(3)
            .map(|c| Vector3::new(c[0], c[1], c[2]))
            .collect();
        let mut shapes = Vec::new();
        for snode in elements(node, "shape") {
            let values = self.numbers(snode, snode.text().unwrap_or(""))?;
            let mut k = 0;
            while k < values.len() {
                let n = values[k];
                let p = self.pos(snode);
                let count_error = ModelError::SrdfValueCount {
                    element: "shape".to_owned(),
                    expected: "polygons written n i0 .. i(n-1), n >= 3",
                    found: values.len(),
                    line: p.line,
                    column: p.column,
                };
                if n.fract() != 0.0 || n < 3.0 || k + 1 + n as usize > values.len() {
                    return Err(count_error);
                }
                let n = n as usize;
                shapes.push(polygon(&values[k + 1..k + 1 + n], &name, points.len(), p)?);
                k += 1 + n;
            }
        }
        if shapes.is_empty() {
            // HPP's older form: `<triangle>` index triples.
            for tnode in elements(node, "triangle") {
                let values = self.numbers(tnode, tnode.text().unwrap_or(""))?;
                let p = self.pos(tnode);
                if values.len() % 3 != 0 || values.is_empty() {
                    return Err(ModelError::SrdfValueCount {
                        element: "triangle".to_owned(),
                        expected: "index triples i0 i1 i2",
                        found: values.len(),
                        line: p.line,
                        column: p.column,
                    });
                }
                for tri in values.chunks_exact(3) {
                    shapes.push(polygon(tri, &name, points.len(), p)?);
                }
            }
        }
        Ok(SrdfContact {
            name,
            link,
            points,
            shapes,
            position: self.pos(node),
        })
    }
}

/// The point indices of one contact polygon, each checked to name one of `points` points.
fn polygon(
    indices: &[f64],
    contact: &str,
    points: usize,
    at: SrdfPosition,
) -> Result<Vec<usize>, ModelError> {
    indices
        .iter()
        .map(|&i| {
            if i.fract() != 0.0 || i < 0.0 || i as usize >= points {
                Err(ModelError::SrdfContactIndex {
                    contact: contact.to_owned(),
                    index: i.max(0.0) as usize,
                    points,
                    line: at.line,
                    column: at.column,
                })
            } else {
                Ok(i as usize)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::parse_srdf;
    use crate::math::Se3;
    use nalgebra::Vector3;

    fn handle_placement(position: &str) -> Se3 {
        let text = format!(
            r#"<robot name="box"><handle name="h" clearance="0.01">{position}<link name="base_link"/></handle></robot>"#
        );
        parse_srdf(&text).expect("valid SRDF").handles[0].placement
    }

    fn close(a: &Se3, b: &Se3) -> bool {
        (a.translation - b.translation).norm() < 1e-12 && (a.rotation - b.rotation).norm() < 1e-12
    }

    #[test]
    fn reads_every_position_form_hpp_reads() {
        // 90 degrees about z, in each notation.
        let c = std::f64::consts::FRAC_1_SQRT_2;
        let expected = Se3::from_quaternion_xyzw([0.0, 0.0, c, c], Vector3::new(1.0, 2.0, 3.0));
        for form in [
            format!("<position>1 2 3 {c} 0 0 {c}</position>"),
            format!(r#"<position xyz="1 2 3" wxyz="{c} 0 0 {c}"/>"#),
            format!(r#"<position xyz="1 2 3" xyzw="0 0 {c} {c}"/>"#),
            r#"<position xyz="1 2 3" rpy="0 0 1.5707963267948966"/>"#.to_string(),
            // HPP normalises: a non-unit quaternion gives the same rotation.
            r#"<position xyz="1 2 3" wxyz="2 0 0 2"/>"#.to_string(),
            format!("<local_position>1 2 3 {c} 0 0 {c}</local_position>"),
        ] {
            assert!(close(&handle_placement(&form), &expected), "{form}");
        }
        // A rotation without a translation, and nothing at all.
        let rotation_only = handle_placement(&format!(r#"<position wxyz="{c} 0 0 {c}"/>"#));
        assert!(close(
            &rotation_only,
            &Se3::from_quaternion_xyzw([0.0, 0.0, c, c], Vector3::zeros())
        ));
        assert!(close(&handle_placement(""), &Se3::identity()));
    }

    #[test]
    fn refuses_two_rotations_and_reads_hpp_handle_extras() {
        let text = r#"<robot name="b"><handle name="h"><position xyz="0 0 0" rpy="0 0 0" wxyz="1 0 0 0"/><link name="l"/></handle></robot>"#;
        let e = parse_srdf(text).unwrap_err().to_string();
        assert!(e.contains("rpy, wxyz, xyzw"), "{e}");
        let text = r#"<robot name="b"><handle name="h" approaching_direction="0 0 1"><position>0 0 0 1 0 0 0</position><link name="l"/>
            <mask>1 1 1 0 0 0</mask><mask_complement>0 0 0 1 1 0</mask_complement></handle></robot>"#;
        let h = &parse_srdf(text).unwrap().handles[0];
        assert_eq!(h.mask, [true, true, true, false, false, false]);
        assert_eq!(
            h.mask_complement,
            Some([false, false, false, true, true, false])
        );
        assert_eq!(h.approaching_direction, Some([0.0, 0.0, 1.0]));
    }

    #[test]
    fn reads_triangle_contacts_and_gripper_legacy_position() {
        let text = r#"<robot name="b">
          <contact name="c"><link name="l"/><point>0 0 0 1 0 0 0 1 0 1 1 0</point><triangle>0 1 2 1 3 2</triangle></contact>
          <gripper name="g"><handle_position_in_joint>0 0 0.1 1 0 0 0</handle_position_in_joint><link name="l"/></gripper>
        </robot>"#;
        let s = parse_srdf(text).unwrap();
        assert_eq!(s.contacts[0].shapes, vec![vec![0, 1, 2], vec![1, 3, 2]]);
        assert!((s.grippers[0].placement.translation - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-12);
    }
}
