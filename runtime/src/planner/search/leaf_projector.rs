//! [`LeafProjector`]: what the planner needs of the constraints of the graph.
//!
//! A transition `e` of the graph defines, through a configuration `q_from` where it starts,
//! a *leaf*: the configurations satisfying the constraints of its containing state and its
//! path constraints with their right-hand sides computed at `q_from` (foliation: the
//! complements stay constant along the edge). Its *target* set is the leaf intersected with
//! the constraints of its target state. Distances and thresholds are those of the
//! implementor's projector.

use crate::graph::{StateId, TransitionId};

use crate::planner::Polyline;

/// Projection of configurations and straight paths onto the leaves of the graph.
pub trait LeafProjector {
    /// Projects `q` (in place) onto the target set of `transition` through `q_from`: the
    /// constraints of its target state and its path constraints with right-hand sides from
    /// `q_from`. Returns whether the projection converged.
    fn project_target(&mut self, transition: TransitionId, q_from: &[f64], q: &mut [f64]) -> bool;

    /// [`Self::project_target`] for a level-set sub-edge (crossed foliation): the parameter
    /// constraints of its foliation are added to the target set with their right-hand sides
    /// from `q_leaf`, so that the result lies on the leaf `q_leaf` lies on (as far as those
    /// parameters go), the other path constraints through `q_from`. A context without
    /// foliations projects as [`Self::project_target`].
    fn project_target_on_leaf(
        &mut self,
        transition: TransitionId,
        q_from: &[f64],
        q_leaf: &[f64],
        q: &mut [f64],
    ) -> bool {
        let _ = q_leaf;
        self.project_target(transition, q_from, q)
    }

    /// Projects `q` (in place) onto the constraints of `state`, keeping the coordinates of
    /// q listed in `locked` at their values. Parametric constraints of the state (the feet
    /// of a balancing robot, environment bodies) take their right-hand side from the
    /// planning start, so that every configuration found this way (goals) lies on the
    /// start's leaf of them: a robot that does not walk keeps its feet where they are.
    /// Returns whether the projection converged.
    fn project_state(&mut self, state: StateId, locked: &[usize], q: &mut [f64]) -> bool;

    /// Whether `q` satisfies the constraints of `state`.
    fn satisfies_state(&mut self, state: StateId, q: &[f64]) -> bool;

    /// Whether `q` lies on the leaf of `transition` through `q_from`.
    fn on_leaf(&mut self, transition: TransitionId, q_from: &[f64], q: &[f64]) -> bool;

    /// Projects the straight path `q0 → q1` onto the leaf of `transition` through `q_from`
    /// (both ends are expected on the leaf), writing the projected path into `out` (cleared
    /// first; it starts at `q0`). Returns `true` when the whole path was projected, `false`
    /// when the projection failed or found a discontinuity: `out` then holds the valid
    /// prefix.
    fn project_path(
        &mut self,
        transition: TransitionId,
        q_from: &[f64],
        q0: &[f64],
        q1: &[f64],
        out: &mut Polyline,
    ) -> bool;

    /// The largest residual (in the projector's error units) of the leaf constraints of
    /// `transition` through `q_from` at `q`; used to check plans.
    fn leaf_residual(&mut self, transition: TransitionId, q_from: &[f64], q: &[f64]) -> f64;
}
