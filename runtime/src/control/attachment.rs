//! [`Attachment`]: an object held rigidly by a gripper, for the controller's Jacobians.
//!
//! A held object is not actuated: its free-flyer coordinates are fixed in the stack (zero
//! velocity) and its pose is a function of the robot's, `X_WO = X_WG(q) · X_GO`. A task whose
//! value depends on the object's pose therefore depends on the robot joints through the
//! gripper: with local (body) Jacobians and the free-flyer velocity being the body twist of
//! the object's root joint frame, `V_O = Ad(X_GO⁻¹) V_G = Ad(X_GO⁻¹) J_G q̇`, so a task
//! Jacobian `J` becomes `J + J[:, O] Ad(X_GO⁻¹) J_G` on the robot columns (the chain rule of
//! HPP's explicit grasp constraints). A grasp task of the holding gripper on its own object
//! then has a zero Jacobian: the controller cannot change, only observe, that relative pose.
//!
//! Conventions: `X_GO` is the object's root joint frame in the gripper frame; twists are
//! (linear, angular) in local axes; the caller keeps the object's coordinates in `q` at
//! `X_WG(q) · X_GO` (the controller reads, not writes, the configuration).

use nalgebra::{DMatrix, Matrix6};

use crate::math::Se3;
use crate::model::{frame_jacobian, Data, FrameId, Model, ReferenceFrame};

/// An object held rigidly by a gripper frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment {
    /// First velocity coordinate of the object's free-flyer (6 coordinates).
    pub object_v: usize,
    /// The frame carrying it (a gripper).
    pub carrier: FrameId,
    /// Pose of the object's root joint frame in the carrier frame, `X_GO`.
    pub x_go: Se3,
}

/// The attachments of a controller and, per attachment, `M = Ad(X_GO⁻¹) J_G` (6 × nv) at the
/// current configuration. Preallocated; growing past the capacity given at set-up allocates.
#[derive(Clone, Debug)]
pub(crate) struct Attachments {
    list: Vec<Attachment>,
    maps: Vec<DMatrix<f64>>,
    jac: DMatrix<f64>,
}

impl Attachments {
    pub(crate) fn new(nv: usize, capacity: usize) -> Self {
        Attachments {
            list: Vec::with_capacity(capacity),
            maps: (0..capacity).map(|_| DMatrix::zeros(6, nv)).collect(),
            jac: DMatrix::zeros(6, nv),
        }
    }

    pub(crate) fn set(&mut self, attachments: &[Attachment]) {
        self.list.clear();
        self.list.extend_from_slice(attachments);
        let nv = self.jac.ncols();
        while self.maps.len() < self.list.len() {
            self.maps.push(DMatrix::zeros(6, nv));
        }
    }

    pub(crate) fn list(&self) -> &[Attachment] {
        &self.list
    }

    /// Computes every `M` at the kinematics in `data` (forward kinematics already run).
    pub(crate) fn update(&mut self, model: &Model, data: &mut Data) {
        for (a, m) in self.list.iter().zip(&mut self.maps) {
            frame_jacobian(model, data, a.carrier, ReferenceFrame::Local, &mut self.jac);
            let ad: Matrix6<f64> = a.x_go.inverse().action_matrix();
            for c in 0..self.jac.ncols() {
                let col = self.jac.column(c);
                if col.iter().all(|&x| x == 0.0) {
                    m.column_mut(c).fill(0.0);
                } else {
                    m.set_column(c, &(ad * col));
                }
            }
        }
    }

    /// Folds the object columns of `jacobian` (m × nv, column-major slice) into the robot
    /// columns through every attachment, then zeroes them. An object carried by another
    /// object's gripper folds into the carrier object's columns, which are folded in turn:
    /// the attachments are taken in reverse order, carriers listed first.
    pub(crate) fn fold(&self, jacobian: &mut [f64], m: usize) {
        if m == 0 {
            return;
        }
        for (a, map) in self.list.iter().zip(&self.maps).rev() {
            let o = a.object_v;
            let object_cols = &jacobian[o * m..(o + 6) * m];
            if object_cols.iter().all(|&x| x == 0.0) {
                continue;
            }
            let nv = map.ncols();
            for c in 0..nv {
                if (o..o + 6).contains(&c) {
                    continue;
                }
                let mc = map.column(c);
                if mc.iter().all(|&x| x == 0.0) {
                    continue;
                }
                for k in 0..6 {
                    let w = mc[k];
                    if w == 0.0 {
                        continue;
                    }
                    for r in 0..m {
                        jacobian[c * m + r] += jacobian[(o + k) * m + r] * w;
                    }
                }
            }
            jacobian[o * m..(o + 6) * m].fill(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, Vector3};

    use super::{Attachment, Attachments};
    use crate::math::{quaternion_from_rotation, Pose, Se3};
    use crate::model::{
        forward_kinematics, frame_jacobian, frame_placement, BodyCollision, BodyDescription, Data,
        ExtraFrame, Model, PackageResolver, ReferenceFrame, RootJoint, SystemDescription,
        UrdfSource,
    };

    fn body(name: &str, urdf: &str, root_joint: RootJoint, frame: (&str, Pose)) -> BodyDescription {
        BodyDescription {
            name: name.into(),
            urdf: UrdfSource::Text(urdf.into()),
            srdf: None,
            root_joint,
            base_pose: Pose::default(),
            extra_frames: vec![ExtraFrame {
                name: frame.0.into(),
                link: "base_link".into(),
                placement: frame.1,
            }],
            translation_bounds: None,
            collision: BodyCollision::default(),
        }
    }

    fn pose(xyz: [f64; 3], quat_xyzw: [f64; 4]) -> Pose {
        Pose { xyz, quat_xyzw }
    }

    /// A two-joint arm whose gripper carries a cylinder, whose magnet carries a sphere.
    fn chain() -> Model {
        let arm = r#"<robot name="arm">
            <link name="root"/><link name="upper"/><link name="base_link"/>
            <joint name="j1" type="revolute"><parent link="root"/><child link="upper"/>
              <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
            <joint name="j2" type="revolute"><parent link="upper"/><child link="base_link"/>
              <origin xyz="0.3 0 0.1"/><axis xyz="0 1 0"/>
              <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
            </robot>"#;
        let object = |name: &str| {
            format!(
                r#"<robot name="{name}"><link name="base_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#
            )
        };
        let q = |a: f64| [0.0, (a / 2.0).sin(), 0.0, (a / 2.0).cos()];
        let system = SystemDescription {
            bodies: vec![
                body(
                    "arm",
                    arm,
                    RootJoint::Fixed,
                    ("gripper", pose([0.2, 0.0, 0.0], q(0.3))),
                ),
                body(
                    "cylinder",
                    &object("cylinder"),
                    RootJoint::Freeflyer,
                    ("magnet", pose([0.05, 0.02, 0.1], q(-0.7))),
                ),
                body(
                    "sphere",
                    &object("sphere"),
                    RootJoint::Freeflyer,
                    ("tip", pose([0.03, -0.04, 0.02], q(1.1))),
                ),
            ],
        };
        Model::build(&system, &PackageResolver::default()).unwrap()
    }

    fn set_free_flyer(q: &mut [f64], idx_q: usize, x: &Se3) {
        q[idx_q..idx_q + 3].copy_from_slice(x.translation.as_slice());
        q[idx_q + 3..idx_q + 7].copy_from_slice(&quaternion_from_rotation(&x.rotation));
    }

    /// The robot's joints at `arm`, the cylinder at `x_gc` in the gripper, the sphere at
    /// `x_ms` on the magnet; returns the world position of the sphere's tip.
    fn tip(model: &Model, arm: [f64; 2], x_gc: &Se3, x_ms: &Se3, q: &mut [f64]) -> Vector3<f64> {
        let mut data = Data::new(model);
        let frame = |name: &str| model.frame_id(name).unwrap();
        let root = |body: &str| {
            model
                .joint(model.joint_id(&format!("{body}/root_joint")).unwrap())
                .idx_q
        };
        q[0] = arm[0];
        q[1] = arm[1];
        forward_kinematics(model, &mut data, q);
        let x_wc = frame_placement(model, &mut data, frame("arm/gripper")) * *x_gc;
        set_free_flyer(q, root("cylinder"), &x_wc);
        forward_kinematics(model, &mut data, q);
        let x_ws = frame_placement(model, &mut data, frame("cylinder/magnet")) * *x_ms;
        set_free_flyer(q, root("sphere"), &x_ws);
        forward_kinematics(model, &mut data, q);
        frame_placement(model, &mut data, frame("sphere/tip")).translation
    }

    /// A task on the sphere, folded through the magnet into the cylinder and through the
    /// gripper into the arm, has the arm's finite-difference Jacobian (the attachments
    /// listed carriers first, as the executor lists them).
    #[test]
    fn a_chain_of_carriers_folds_into_the_robot_joints() {
        let model = chain();
        let nv = model.nv();
        let x_gc = Se3::from_quaternion_xyzw([0.1, -0.2, 0.3, 0.9], Vector3::new(0.0, 0.01, 0.05));
        let x_ms = Se3::from_quaternion_xyzw([0.4, 0.1, -0.1, 0.8], Vector3::new(0.02, 0.0, 0.03));
        let arm = [0.4, -0.6];
        let mut q = model.neutral().as_slice().to_vec();
        tip(&model, arm, &x_gc, &x_ms, &mut q);

        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q);
        let v = |name: &str| {
            model
                .joint(model.joint_id(&format!("{name}/root_joint")).unwrap())
                .idx_v
        };
        let frame = |name: &str| model.frame_id(name).unwrap();
        let mut attachments = Attachments::new(nv, 2);
        let list = [
            Attachment {
                object_v: v("cylinder"),
                carrier: frame("arm/gripper"),
                x_go: x_gc,
            },
            Attachment {
                object_v: v("sphere"),
                carrier: frame("cylinder/magnet"),
                x_go: x_ms,
            },
        ];
        attachments.set(&list);
        attachments.update(&model, &mut data);
        let mut j6 = DMatrix::zeros(6, nv);
        frame_jacobian(
            &model,
            &mut data,
            frame("sphere/tip"),
            ReferenceFrame::LocalWorldAligned,
            &mut j6,
        );
        let mut j = j6.rows(0, 3).into_owned();
        attachments.fold(j.as_mut_slice(), 3);

        let h = 1e-6;
        for k in 0..2 {
            let (mut plus, mut minus) = (arm, arm);
            plus[k] += h;
            minus[k] -= h;
            let mut qq = q.clone();
            let d = (tip(&model, plus, &x_gc, &x_ms, &mut qq)
                - tip(&model, minus, &x_gc, &x_ms, &mut qq))
                / (2.0 * h);
            let column = j.column(k);
            assert!(
                (column - d).norm() < 1e-7,
                "joint {k}: {column} against {d}"
            );
        }
        assert!(j.columns(2, nv - 2).iter().all(|&x| x == 0.0), "{j}");
    }
}
