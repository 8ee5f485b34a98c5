//! [`ComBetweenFeet`]: static balance of a legged robot, its centre of mass over the middle
//! of its feet.
//!
//! Value (2 rows, m): `c_xy - (1/n) Σ_f p_f,xy`, with `c` the robot's centre of mass in the
//! world and `p_f` the origins of its n foot frames; world z is vertical. The right-hand side
//! is zero: the centre of mass projects on the mean of the feet, which lies inside the
//! support polygon of two flat feet (the polygon is the convex hull of the soles, and it
//! contains the segment between their centres).
//!
//! Jacobian: the centre of mass of the robot's joints J (subtree masses `m_J` and
//! mass-weighted centres `s_J` from [`super::update_kinematics`]) moves, for a velocity
//! coordinate of joint K with world twist `(v_o, ω)` (velocity of the point at the world
//! origin, angular velocity), by `(m_K v_o + ω × s_K) / M`; a foot origin moves by
//! `R_WF · (linear rows of J_F)`.

use nalgebra::{DMatrixViewMut, Vector3};

use super::{
    zero_column, zero_columns, AttachedFrame, ConstraintError, DifferentiableFunction,
    Requirements, Workspace,
};
use crate::model::{subtree_moment_columns, BodyId, Data, JointId, Model};

/// A robot's centre of mass over the mean of its feet; see the module doc.
#[derive(Clone, Debug)]
pub struct ComBetweenFeet {
    name: String,
    nv: usize,
    /// The robot's joints (indices into the model's joints).
    joints: std::ops::Range<usize>,
    /// Its top joints (no parent within the robot).
    roots: Vec<JointId>,
    mass: f64,
    feet: Vec<AttachedFrame>,
}

impl ComBetweenFeet {
    /// The centre of mass of `robot` over the mean of `feet` (at least one). Fails if the
    /// robot has no moving mass.
    pub fn new(
        name: &str,
        model: &Model,
        robot: BodyId,
        feet: Vec<AttachedFrame>,
    ) -> Result<ComBetweenFeet, ConstraintError> {
        let body = model.body(robot);
        if feet.is_empty() {
            return Err(ConstraintError::Empty {
                constraint: name.to_owned(),
                what: "feet",
            });
        }
        let joints = body.joints.clone();
        let roots: Vec<JointId> = joints
            .clone()
            .filter(|&j| {
                model.joints()[j]
                    .parent
                    .is_none_or(|p| !joints.contains(&p.index()))
            })
            .map(JointId::new)
            .collect();
        let mass: f64 = joints.clone().map(|j| model.joints()[j].inertia.mass).sum();
        if mass <= 0.0 || !mass.is_finite() {
            return Err(ConstraintError::Massless {
                constraint: name.to_owned(),
                body: body.name.clone(),
            });
        }
        Ok(ComBetweenFeet {
            name: name.to_owned(),
            nv: model.nv(),
            joints,
            roots,
            mass,
            feet,
        })
    }

    /// The robot's centre of mass (m, world) from an up-to-date `data`.
    pub fn center_of_mass(&self, data: &Data) -> Vector3<f64> {
        let mut s = Vector3::zeros();
        for r in &self.roots {
            s += data.subtree_mass_com[r.index()];
        }
        s / self.mass
    }
}

impl DifferentiableFunction for ComBetweenFeet {
    fn name(&self) -> &str {
        &self.name
    }

    fn value_size(&self) -> usize {
        2
    }

    fn error_size(&self) -> usize {
        2
    }

    fn nv(&self) -> usize {
        self.nv
    }

    fn depends_on(&self, model: &Model, joint: JointId) -> bool {
        // The robot's joints (and mimic joints among them), the joints it hangs from, and
        // those that move a foot.
        let moves_mass = self.joints.clone().any(|j| {
            j == joint.index() || model.joints()[j].mimic.is_some_and(|m| m.joint == joint)
        });
        let carries = self.roots.iter().any(|&r| {
            let mut k = model.joint(r).parent;
            while let Some(id) = k {
                if id == joint {
                    return true;
                }
                k = model.joint(id).parent;
            }
            false
        });
        moves_mass || carries || self.feet.iter().any(|f| f.moves_with(model, joint))
    }

    fn requirements(&self) -> Requirements {
        Requirements {
            kinematics: true,
            center_of_mass: true,
        }
    }

    fn value(&self, model: &Model, data: &Data, _q: &[f64], value: &mut [f64]) {
        let c = self.center_of_mass(data);
        let mut mid = Vector3::zeros();
        for f in &self.feet {
            mid += f.pose(model, data).translation;
        }
        mid /= self.feet.len() as f64;
        value[0] = c.x - mid.x;
        value[1] = c.y - mid.y;
    }

    fn jacobian(
        &self,
        model: &Model,
        data: &Data,
        _q: &[f64],
        _rhs: &[f64],
        workspace: &mut Workspace,
        mut jacobian: DMatrixViewMut<'_, f64>,
    ) {
        zero_columns(&mut jacobian);
        // Centre of mass: each joint's columns of the subtree's mass-weighted centre.
        for j in self.joints.clone() {
            let (column, scale) = model.velocity_column(&model.joints()[j]);
            let factor = scale / self.mass;
            subtree_moment_columns(model, data, j, |c, d| {
                jacobian[(0, column + c)] += d.x * factor;
                jacobian[(1, column + c)] += d.y * factor;
            });
        }
        // Feet.
        let share = 1.0 / self.feet.len() as f64;
        for f in &self.feet {
            let r = f.pose(model, data).rotation;
            f.local_jacobian(model, data, &mut workspace.jacobian_a);
            for k in 0..self.nv {
                if zero_column(&workspace.jacobian_a, k) {
                    continue;
                }
                let lin = Vector3::new(
                    workspace.jacobian_a[(0, k)],
                    workspace.jacobian_a[(1, k)],
                    workspace.jacobian_a[(2, k)],
                );
                let dp = r * lin;
                jacobian[(0, k)] -= share * dp.x;
                jacobian[(1, k)] -= share * dp.y;
            }
        }
    }
}
