//! [`ExplicitConstraints`]: the constraints of a set that the projector solves by
//! substitution instead of by Newton steps, as HPP's explicit constraints.
//!
//! Which: every constraint whose function has an [`ExplicitForm`], in two passes: first the
//! locked joints ([`ExplicitForm::Locked`]: the joint's coordinates are its right-hand side),
//! then the full-mask relative transformations whose frame 2 moves with a world-attached
//! free-flyer ([`ExplicitForm::Attached`]: an object held in a gripper; its root pose is the
//! gripper's pose times `exp6(rhs)` times the handle's offset, inverted). A joint is set by
//! at most one explicit constraint (a second grasp of the same object stays implicit, as in
//! a hand-over), and an attached joint may not move a frame 1 of another attached one.
//!
//! The explicit coordinates are outputs: the Newton step is solved for the other velocity
//! coordinates only (the *free* columns), on the rows of the implicit constraints only, with
//! the chain rule through the attached joints: for an attached joint J held by frame 1 with
//! `X_WJ = X_W1 · C`, `C = exp6(rhs) · X_J2⁻¹` constant, the joint's body velocity is
//! `Ad(C⁻¹) V_1`, so `J_reduced = J[:, free] + J[:, J's columns] · Ad(C⁻¹) · J_1[:, free]`
//! with `J_1` frame 1's local Jacobian. On the Talos box set this removes 12 of the 31 rows
//! and 12 of the 50 columns.
//!
//! Explicit coordinates are not clamped to the joint bounds (an object held in a hand follows
//! the hand; the bounds of an object's root bound where it is sampled).

use nalgebra::{DMatrix, Vector6};

use crate::constraints::{AttachedFrame, ConstraintSet, ExplicitForm};
use crate::math::{exp6, Se3};
use crate::model::{forward_kinematics, forward_kinematics_of_joints, Data, JointId, Model};

#[derive(Clone, Debug)]
struct Locked {
    constraint: usize,
    joint: JointId,
    idx_q: usize,
    nq: usize,
    /// The joint and the joints after it in its body (its descendants among them): the
    /// placements its value changes.
    downstream: std::ops::Range<usize>,
}

#[derive(Clone, Debug)]
struct Attached {
    constraint: usize,
    joint: JointId,
    frame1: AttachedFrame,
    /// `X_J2⁻¹`: the inverse of frame 2's placement in the joint frame.
    frame2_in_joint_inv: Se3,
    /// The inverse of the joint's placement in the world, `X_WP⁻¹`.
    placement_inv: Se3,
    idx_q: usize,
    idx_v: usize,
    /// The joints of the object's body (recomputed after the root is set).
    body_joints: std::ops::Range<usize>,
}

/// The explicit constraints of a set and the reduced problem they leave; see the module doc.
#[derive(Clone, Debug)]
pub(crate) struct ExplicitConstraints {
    locked: Vec<Locked>,
    attached: Vec<Attached>,
    /// Per constraint of the set (stacking order), whether it is explicit.
    is_explicit: Vec<bool>,
    /// Per constraint of the set, whether its value may depend on an explicit coordinate
    /// ([`crate::constraints::DifferentiableFunction::depends_on`]): only those change when
    /// the explicit coordinates are set.
    affected: Vec<bool>,
    /// The velocity coordinates solved for, ascending.
    free: Vec<usize>,
    /// Whether each velocity coordinate is free.
    is_free: Vec<bool>,
    /// The error rows of the implicit constraints, ascending.
    rows: Vec<usize>,
    /// Frame 1's local Jacobian (6 × nv).
    frame_jacobian: DMatrix<f64>,
    /// Per implicit row, its derivative along an attached joint's body velocity.
    through: Vec<[f64; 6]>,
    /// The implicit rows (indices into `rows`) whose `through` is nonzero (a held object
    /// moves few constraints: the others need no chain-rule term).
    through_rows: Vec<usize>,
}

impl ExplicitConstraints {
    /// The explicit constraints of `set` (none when `enabled` is false).
    pub(crate) fn new(model: &Model, set: &ConstraintSet, enabled: bool) -> Self {
        let forms: Vec<Option<ExplicitForm>> = set
            .constraints()
            .map(|(_, c)| enabled.then(|| c.function().explicit_form(model)).flatten())
            .collect();
        let mut taken = vec![false; model.joints().len()];
        let mut locked = Vec::new();
        for (i, form) in forms.iter().enumerate() {
            if let Some(ExplicitForm::Locked { joint }) = form {
                let j = model.joint(*joint);
                if !taken[joint.index()] && j.nq > 0 {
                    taken[joint.index()] = true;
                    locked.push(Locked {
                        constraint: i,
                        joint: *joint,
                        idx_q: j.idx_q,
                        nq: j.nq,
                        downstream: joint.index()..model.body(j.body).joints.end,
                    });
                }
            }
        }
        let mut candidates = Vec::new();
        for (i, form) in forms.iter().enumerate() {
            if let Some(ExplicitForm::Attached {
                frame1,
                frame2,
                joint,
            }) = form
            {
                if !taken[joint.index()] {
                    taken[joint.index()] = true;
                    candidates.push((i, frame1.clone(), frame2.clone(), *joint));
                }
            }
        }
        // An attached joint may not move another one's frame 1 (its pose would depend on
        // an output).
        let joints: Vec<JointId> = candidates.iter().map(|c| c.3).collect();
        let attached: Vec<Attached> = candidates
            .into_iter()
            .filter(|(_, frame1, _, _)| !joints.iter().any(|&j| frame1.moves_with(model, j)))
            .map(|(constraint, frame1, frame2, joint)| {
                let j = model.joint(joint);
                let in_joint = match frame2.frame() {
                    Some(f) => model.frame(f).placement * *frame2.offset(),
                    None => *frame2.offset(),
                };
                Attached {
                    constraint,
                    joint,
                    frame1,
                    frame2_in_joint_inv: in_joint.inverse(),
                    placement_inv: j.placement.inverse(),
                    idx_q: j.idx_q,
                    idx_v: j.idx_v,
                    body_joints: model.body(j.body).joints.clone(),
                }
            })
            .collect();
        let nv = model.nv();
        let mut is_free = vec![true; nv];
        let mut is_explicit = vec![false; forms.len()];
        for l in &locked {
            is_explicit[l.constraint] = true;
        }
        for a in &attached {
            is_explicit[a.constraint] = true;
        }
        for j in model.joints() {
            let explicit_joint = locked.iter().any(|l| l.idx_q == j.idx_q && j.nq > 0)
                || attached.iter().any(|a| a.idx_q == j.idx_q && j.nq > 0);
            if explicit_joint {
                is_free[j.idx_v..j.idx_v + j.nv].fill(false);
            }
        }
        let free = (0..nv).filter(|&k| is_free[k]).collect();
        let mut rows = Vec::new();
        for (r, explicit) in set.constraint_rows().into_iter().zip(&is_explicit) {
            if !explicit {
                rows.extend(r);
            }
        }
        let implicit_rows = rows.len();
        let outputs: Vec<JointId> = locked
            .iter()
            .map(|l| l.joint)
            .chain(attached.iter().map(|a| a.joint))
            .collect();
        let affected = set
            .constraints()
            .map(|(_, c)| outputs.iter().any(|&j| c.function().depends_on(model, j)))
            .collect();
        ExplicitConstraints {
            locked,
            attached,
            is_explicit,
            affected,
            free,
            is_free,
            rows,
            frame_jacobian: DMatrix::zeros(6, nv),
            through: vec![[0.0; 6]; implicit_rows],
            through_rows: Vec::with_capacity(implicit_rows),
        }
    }

    /// Per constraint of the set, whether its value may depend on an explicit coordinate
    /// (the others keep their errors when [`Self::apply`] sets them).
    pub(crate) fn affected(&self) -> &[bool] {
        &self.affected
    }

    /// Per constraint of the set, whether it is explicit.
    pub(crate) fn is_explicit(&self) -> &[bool] {
        &self.is_explicit
    }

    /// The free velocity coordinates (the columns of the reduced problem), ascending.
    pub(crate) fn free(&self) -> &[usize] {
        &self.free
    }

    /// Whether velocity coordinate `k` is free.
    pub(crate) fn is_free(&self, k: usize) -> bool {
        self.is_free[k]
    }

    /// Per velocity coordinate, whether it is free (not set by substitution).
    pub(crate) fn free_mask(&self) -> &[bool] {
        &self.is_free
    }

    /// The error rows of the implicit constraints (the rows of the reduced problem).
    pub(crate) fn rows(&self) -> &[usize] {
        &self.rows
    }

    /// Whether any constraint is explicit.
    pub(crate) fn any(&self) -> bool {
        !self.locked.is_empty() || !self.attached.is_empty()
    }

    /// Sets the explicit coordinates of `q` from the other ones. Returns whether `data`'s
    /// forward kinematics is then up to date at the new `q` (it is when an attached joint
    /// was set: its pose needed the kinematics; otherwise `data` is untouched).
    /// `kinematics_current`: `data`'s forward kinematics is up to date at `q` as given
    /// (then only the placements the locked joints change are recomputed).
    pub(crate) fn apply(
        &self,
        model: &Model,
        data: &mut Data,
        set: &ConstraintSet,
        q: &mut [f64],
        kinematics_current: bool,
    ) -> bool {
        if !self.any() {
            return false;
        }
        let mut next_locked = self.locked.iter().peekable();
        for (i, (_, c)) in set.constraints().enumerate() {
            if let Some(l) = next_locked.next_if(|l| l.constraint == i) {
                q[l.idx_q..l.idx_q + l.nq].copy_from_slice(&c.rhs()[..l.nq]);
            }
        }
        if self.attached.is_empty() {
            return false;
        }
        if kinematics_current {
            for l in &self.locked {
                forward_kinematics_of_joints(model, data, q, l.downstream.clone());
            }
        } else {
            forward_kinematics(model, data, q);
        }
        let mut next = self.attached.iter().peekable();
        for (i, (_, c)) in set.constraints().enumerate() {
            if let Some(a) = next.next_if(|a| a.constraint == i) {
                let x_w1 = a.frame1.pose(model, data);
                let x_wj = x_w1 * Self::offset(a, c.rhs());
                let m = a.placement_inv * x_wj;
                q[a.idx_q..a.idx_q + 3].copy_from_slice(m.translation.as_slice());
                q[a.idx_q + 3..a.idx_q + 7].copy_from_slice(&m.quaternion_xyzw());
                // Frame 1 does not move with the object: only its joints change.
                forward_kinematics_of_joints(model, data, q, a.body_joints.clone());
            }
        }
        true
    }

    /// `C = exp6(rhs) · X_J2⁻¹`: the attached joint's frame in frame 1.
    fn offset(a: &Attached, rhs: &[f64]) -> Se3 {
        let xi = Vector6::from_column_slice(&rhs[..6]);
        exp6(&xi) * a.frame2_in_joint_inv
    }

    /// Writes the transpose of the reduced Jacobian (free columns × implicit rows: column t
    /// is implicit row t) of the full stacked Jacobian `jacobian` (`m × nv`, `data` up to
    /// date at the configuration) into `out`, as the hierarchical least squares factors it;
    /// see the module doc.
    pub(crate) fn reduce(
        &mut self,
        model: &Model,
        data: &Data,
        set: &ConstraintSet,
        jacobian: &DMatrix<f64>,
        out: &mut DMatrix<f64>,
    ) {
        let (m, n) = (jacobian.nrows(), out.nrows());
        let (source, target) = (jacobian.as_slice(), out.as_mut_slice());
        for (to, &row) in target.chunks_exact_mut(n).zip(&self.rows) {
            for (t, &k) in to.iter_mut().zip(&self.free) {
                *t = source[k * m + row];
            }
        }
        if self.attached.is_empty() {
            return;
        }
        let mut next = 0;
        for (i, (_, constraint)) in set.constraints().enumerate() {
            let Some(a) = self.attached.get(next).filter(|a| a.constraint == i) else {
                continue;
            };
            next += 1;
            let offset = Self::offset(a, constraint.rhs());
            a.frame1
                .local_jacobian(model, data, &mut self.frame_jacobian);
            // The implicit rows' derivatives along the attached joint's body velocity.
            self.through_rows.clear();
            for (r, (t, &row)) in self.through.iter_mut().zip(&self.rows).enumerate() {
                for (l, x) in t.iter_mut().enumerate() {
                    *x = source[(a.idx_v + l) * m + row];
                }
                if t.iter().any(|&x| x != 0.0) {
                    self.through_rows.push(r);
                }
            }
            if self.through_rows.is_empty() {
                continue;
            }
            let target = out.as_mut_slice();
            for (c, &k) in self.free.iter().enumerate() {
                let v1 =
                    Vector6::from_column_slice(&self.frame_jacobian.as_slice()[k * 6..k * 6 + 6]);
                if v1.iter().all(|&x| x == 0.0) {
                    continue;
                }
                let vj = offset.inverse_act_motion(&v1);
                for &r in &self.through_rows {
                    let t = &self.through[r];
                    target[r * n + c] += t[0] * vj[0]
                        + t[1] * vj[1]
                        + t[2] * vj[2]
                        + t[3] * vj[3]
                        + t[4] * vj[4]
                        + t[5] * vj[5];
                }
            }
        }
    }
}
