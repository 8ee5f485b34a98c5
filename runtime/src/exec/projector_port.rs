//! [`ProjectorPort`]: projection of a configuration onto the constraints of a state, and
//! [`ClosedFormProjector`], a closed-form projector for grasp and placement states.
//!
//! One concept, two methods: a configuration projector moves `q` onto the constraints of a
//! state. [`crate::solver::Projector`] does it by Newton-Raphson on any constraint set (the
//! planner's); [`ClosedFormProjector`] solves the same constraints in closed form when they
//! are full grasps (object frame from the gripper frame) and placements (object face snapped
//! flat onto the support under it), which is what the estimator needs for objects. (The
//! control layer's null-space projector matrices are a different thing.)
//!
//! Conventions: poses `X_WF`, lengths in metres.

use nalgebra::DVector;

use super::{
    rest_on_support, set_free_flyer_pose, state_grasps, ExecError, KinematicsPort,
    RestingTolerances, Scene,
};
use crate::geometry::ConvexPolygon;
use crate::graph::ConstraintGraph;
use crate::math::Se3;

/// The result of a projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectionOutcome {
    /// Whether the constraints hold at the result within the solver's thresholds.
    pub converged: bool,
    /// Norm of the remaining constraint error.
    pub residual: f64,
    /// Iterations used (0 for a closed-form projection).
    pub iterations: usize,
}

/// Projection onto a state's constraints.
pub trait ProjectorPort {
    /// Projects `q` in place onto the constraints of state `state`.
    fn project(&mut self, q: &mut [f64], state: &str) -> Result<ProjectionOutcome, ExecError>;
    /// Corrects the model's placement of gripper `gripper` by `correction`
    /// (`X_WG := X_WG · correction`) for all later projections.
    fn apply_calibration(&mut self, gripper: &str, correction: &Se3);
}

/// Closed-form projector: held objects are put on their gripper (full grasp), the others
/// are rested on the support under them ([`rest_on_support`]).
pub struct ClosedFormProjector {
    kin: Box<dyn KinematicsPort>,
    scene: Scene,
    graph: ConstraintGraph,
    tolerances: RestingTolerances,
    supports: Vec<ConvexPolygon>,
}

impl ClosedFormProjector {
    /// A projector over `scene` (its gripper frames define where grippers are believed to
    /// be), onto the states of `graph` (whose grippers and handles are the scene's,
    /// [`Scene::check_graph`]).
    pub fn new(
        kin: Box<dyn KinematicsPort>,
        scene: Scene,
        graph: ConstraintGraph,
    ) -> Result<Self, ExecError> {
        scene.check_graph(&graph)?;
        Ok(ClosedFormProjector {
            kin,
            scene,
            graph,
            tolerances: RestingTolerances {
                max_drop_m: 0.05,
                max_penetration_m: 0.05,
                max_tilt_rad: 0.35,
            },
            supports: Vec::new(),
        })
    }
}

impl ProjectorPort for ClosedFormProjector {
    fn project(&mut self, q: &mut [f64], state: &str) -> Result<ProjectionOutcome, ExecError> {
        let grasps = state_grasps(&self.graph, state).ok_or_else(|| ExecError::UnknownState {
            state: state.to_string(),
        })?;
        let nq = self.kin.layout().nq();
        if q.len() != nq {
            return Err(ExecError::DimensionMismatch {
                what: "configuration to project",
                got: q.len(),
                expected: nq,
            });
        }
        let mut held = vec![false; self.scene.objects.len()];
        for (g, h) in grasps.iter().enumerate() {
            let Some(h) = *h else { continue };
            let handle = &self.scene.handles[h];
            if held[handle.object] {
                continue; // the first gripper holding an object places it
            }
            held[handle.object] = true;
            let x_wg = self.scene.grippers[g].frame.placement(self.kin.as_mut(), q);
            let x_wo = x_wg * handle.x_oh.inverse();
            let obj = &self.scene.objects[handle.object];
            set_free_flyer_pose(q, obj.idx_q, &obj.base, &x_wo);
        }
        let q_snapshot = DVector::from_column_slice(q);
        let mut supports = std::mem::take(&mut self.supports);
        self.scene
            .world_supports(self.kin.as_mut(), q_snapshot.as_slice(), &mut supports);
        let mut residual: f64 = 0.0;
        let mut converged = true;
        for (oi, obj) in self.scene.objects.iter().enumerate() {
            if held[oi] || obj.faces.is_empty() {
                continue;
            }
            let x_wo = obj.pose(q);
            match rest_on_support(&x_wo, &obj.faces, &supports, &self.tolerances) {
                Some(s) => set_free_flyer_pose(q, obj.idx_q, &obj.base, &s.pose),
                None => {
                    converged = false;
                    residual = residual.max(f64::INFINITY);
                }
            }
        }
        self.supports = supports;
        Ok(ProjectionOutcome {
            converged,
            residual: if converged { 0.0 } else { residual },
            iterations: 0,
        })
    }

    fn apply_calibration(&mut self, gripper: &str, correction: &Se3) {
        if let Some(g) = self.scene.gripper_index(gripper) {
            let f = &mut self.scene.grippers[g].frame;
            f.offset = f.offset * correction;
        }
    }
}
