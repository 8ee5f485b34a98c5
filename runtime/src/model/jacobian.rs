//! Frame Jacobians: [`frame_jacobian`] and [`compute_frame_jacobian`].
//!
//! Conventions: the Jacobian is 6 × nv, rows (linear, angular), in the chosen
//! [`ReferenceFrame`]; column k is the velocity of frame F for a unit tangent velocity
//! `e_k`, i.e. the derivative of F's placement along `integrate(q, t e_k)` — for a
//! free-flyer, `v = (linear, angular)` of the root in its own frame, as Pinocchio. A mimic
//! joint's contribution (times its multiplier) is added to the mimicked joint's column.
//! Neither function allocates.

use nalgebra::{Dim, Matrix, StorageMut, Vector3};

use super::{forward_kinematics, Data, FrameId, JointKind, Model, ReferenceFrame};

/// Writes the Jacobian of `frame` into `j` (6 × nv), from the joint placements of the last
/// [`forward_kinematics`]; also stores `X_WF` in `data.frame_placements`.
///
/// # Panics
/// If `j` is not 6 × nv.
pub fn frame_jacobian<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    data: &mut Data,
    frame: FrameId,
    reference: ReferenceFrame,
    j: &mut Matrix<f64, R, C, S>,
) {
    assert!(
        j.nrows() == 6 && j.ncols() == model.nv(),
        "frame Jacobian must be 6 x nv"
    );
    j.fill(0.0);
    let x_wf = super::frame_placement(model, data, frame);
    let p_f = x_wf.translation;
    let mut write = |col: usize, lin: Vector3<f64>, ang: Vector3<f64>| {
        let (lin, ang) = match reference {
            ReferenceFrame::LocalWorldAligned => (lin, ang),
            ReferenceFrame::World => (lin + p_f.cross(&ang), ang),
            ReferenceFrame::Local => (x_wf.rotation.tr_mul(&lin), x_wf.rotation.tr_mul(&ang)),
        };
        for r in 0..3 {
            j[(r, col)] += lin[r];
            j[(r + 3, col)] += ang[r];
        }
    };
    let mut current = model.frame(frame).parent_joint;
    while let Some(id) = current {
        let joint = model.joint(id);
        let x_wj = &data.joint_placements[id.index()];
        let (col, scale) = model.velocity_column(joint);
        let arm = p_f - x_wj.translation;
        match joint.kind {
            JointKind::Revolute { axis } | JointKind::Continuous { axis } => {
                let w = x_wj.rotation * axis * scale;
                write(col, w.cross(&arm), w);
            }
            JointKind::Prismatic { axis } => {
                write(col, x_wj.rotation * axis * scale, Vector3::zeros());
            }
            JointKind::Planar => {
                for k in 0..2 {
                    write(
                        col + k,
                        x_wj.rotation.column(k).into_owned(),
                        Vector3::zeros(),
                    );
                }
                let w = x_wj.rotation.column(2).into_owned();
                write(col + 2, w.cross(&arm), w);
            }
            JointKind::FreeFlyer => {
                for k in 0..3 {
                    let e = x_wj.rotation.column(k).into_owned();
                    write(col + k, e, Vector3::zeros());
                    write(col + 3 + k, e.cross(&arm), e);
                }
            }
        }
        current = joint.parent;
    }
}

/// Runs [`forward_kinematics`] at `q`, then [`frame_jacobian`].
///
/// # Panics
/// If `q.len() != nq` or `j` is not 6 × nv.
pub fn compute_frame_jacobian<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    reference: ReferenceFrame,
    j: &mut Matrix<f64, R, C, S>,
) {
    forward_kinematics(model, data, q);
    frame_jacobian(model, data, frame, reference, j);
}
