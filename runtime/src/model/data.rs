//! [`Data`]: the preallocated scratch of the algorithms over one [`Model`].
//!
//! Conventions: `joint_placements[i]` is `X_WJ` of joint i (world ← joint), valid after
//! [`super::forward_kinematics`]; `frame_placements[f]` is `X_WF`, valid after
//! [`super::update_frame_placements`]. One `Data` per thread; it is tied to the model it was
//! made for (sizes are checked by the algorithms).

use nalgebra::Vector3;

use super::Model;
use crate::math::Se3;

/// Scratch buffers and results of the kinematic algorithms.
#[derive(Clone, Debug)]
pub struct Data {
    /// `X_WJ` of every joint (after forward kinematics).
    pub joint_placements: Vec<Se3>,
    /// `X_WF` of every frame (after [`super::update_frame_placements`]).
    pub frame_placements: Vec<Se3>,
    /// The value of every joint's scalar coordinate, mimic joints included (after forward
    /// kinematics; 0 for planar and free-flyer joints).
    pub joint_values: Vec<f64>,
    /// Mass of the subtree of every joint (kg), after a centre-of-mass Jacobian.
    pub subtree_mass: Vec<f64>,
    /// Mass-weighted sum of the world centres of mass of every joint's subtree (kg·m),
    /// after a centre-of-mass computation.
    pub subtree_mass_com: Vec<Vector3<f64>>,
    /// The last centre of mass computed (m, world).
    pub com: Vector3<f64>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
}

impl Data {
    /// Allocates every buffer for `model`.
    pub fn new(model: &Model) -> Data {
        let nj = model.joints().len();
        let nf = model.frames().len();
        let mut d = Data {
            joint_placements: vec![Se3::identity(); nj],
            frame_placements: vec![Se3::identity(); nf],
            joint_values: vec![0.0; nj],
            subtree_mass: vec![0.0; nj],
            subtree_mass_com: vec![Vector3::zeros(); nj],
            com: Vector3::zeros(),
            nq: model.nq(),
            nv: model.nv(),
        };
        // Frames fixed in the world never move.
        for (k, f) in model.frames().iter().enumerate() {
            if f.parent_joint.is_none() {
                d.frame_placements[k] = f.placement;
            }
        }
        d
    }

    pub(crate) fn check(&self, model: &Model, q: &[f64]) {
        assert!(
            self.nq == model.nq()
                && self.nv == model.nv()
                && self.joint_placements.len() == model.joints().len(),
            "Data was made for another model"
        );
        assert_eq!(q.len(), model.nq(), "q must have length model.nq()");
    }
}
