//! [`ModelKinematics`]: the [`KinematicsPort`] of a system [`Model`] (forward kinematics
//! over a scratch [`Data`], re-run only when `q` changes).
//!
//! Conventions: those of `crate::model`: frames `<body>/<name>`, placements `X_WF`,
//! free-flyer coordinates x y z qx qy qz qw.

use std::sync::Arc;

use super::super::{BodyRoot, ConfigLayout, KinematicsPort, ScalarJoint};
use crate::math::{JointSpace, Se3};
use crate::model::{forward_kinematics, frame_placement, Data, FrameId, Model};

/// Kinematics of a system model.
pub struct ModelKinematics {
    model: Arc<Model>,
    data: Data,
    layout: ConfigLayout,
    last_q: Vec<f64>,
}

impl ModelKinematics {
    /// Kinematics over `model`.
    pub fn new(model: Arc<Model>) -> ModelKinematics {
        let layout = ConfigLayout::of_model(&model);
        ModelKinematics {
            data: Data::new(&model),
            layout,
            last_q: Vec::new(),
            model,
        }
    }

    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }
}

impl Clone for ModelKinematics {
    fn clone(&self) -> Self {
        ModelKinematics::new(self.model.clone())
    }
}

impl KinematicsPort for ModelKinematics {
    fn layout(&self) -> &ConfigLayout {
        &self.layout
    }

    fn frame_index(&self, name: &str) -> Option<usize> {
        self.model.frame_id(name).map(FrameId::index)
    }

    fn frame_placement(&mut self, q: &[f64], frame: usize) -> Se3 {
        if self.last_q.as_slice() != q {
            forward_kinematics(&self.model, &mut self.data, q);
            self.last_q.clear();
            self.last_q.extend_from_slice(q);
        }
        frame_placement(&self.model, &mut self.data, FrameId::new(frame))
    }

    fn body_root(&self, body: &str) -> Option<BodyRoot> {
        let b = self.model.body(self.model.body_id(body)?);
        let free_flyer_q = b.root_joint.and_then(|j| {
            let joint = self.model.joint(j);
            (joint.kind.space() == JointSpace::FreeFlyer).then_some(joint.idx_q)
        });
        Some(BodyRoot {
            free_flyer_q,
            base_pose: b.base_pose,
        })
    }

    fn scalar_joint(&self, name: &str) -> Option<ScalarJoint> {
        let j = self.model.joint(self.model.joint_id(name)?);
        if j.kind.space() != JointSpace::Scalar {
            return None;
        }
        Some(ScalarJoint {
            idx_q: j.idx_q,
            idx_v: j.idx_v,
            lower: self.model.lower_limits()[j.idx_q],
            upper: self.model.upper_limits()[j.idx_q],
        })
    }
}
