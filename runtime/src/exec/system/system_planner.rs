//! [`SystemPlanner`]: the [`PlannerPort`] over `crate::planner` (Manipulation-RRT with its
//! system context: the artifact's constraints, projectors and collision checking).
//!
//! Each request plans from the given configuration and state to the artifact's goal; the
//! seed of request `attempt` is `seed + attempt`. A calibration correction is applied to the
//! artifact's gripper placement and the model is rebuilt, so later plans use it.
//! Conventions: those of `crate::planner`.

use std::sync::Arc;

use super::super::{ExecError, PlanRequest, PlannerPort, PlanningFailure};
use super::corrected_model;
use crate::artifact::Artifact;
use crate::graph::ConstraintGraph;
use crate::math::Se3;
use crate::model::Model;
use crate::planner::{
    plan_with_contexts, planning_problem, search_contexts, Plan, PlanGraph, PlannerSettings,
};

/// The system planner.
pub struct SystemPlanner {
    model: Arc<Model>,
    artifact: Artifact,
    graph: ConstraintGraph,
    settings: PlannerSettings,
    seed: u64,
}

impl SystemPlanner {
    /// A planner for `artifact` on `model` (built from that artifact's system).
    pub fn new(
        model: Arc<Model>,
        artifact: Artifact,
        graph: ConstraintGraph,
        settings: PlannerSettings,
        seed: u64,
    ) -> SystemPlanner {
        SystemPlanner {
            model,
            artifact,
            graph,
            settings,
            seed,
        }
    }

    /// The artifact as corrected so far.
    pub fn artifact(&self) -> &Artifact {
        &self.artifact
    }
}

impl PlannerPort for SystemPlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanningFailure> {
        let start = self
            .graph
            .state_by_name(request.start_state)
            .ok_or_else(|| PlanningFailure::UnknownStartState {
                state: request.start_state.to_string(),
            })?;
        let mut contexts = search_contexts(
            &self.model,
            &self.artifact,
            &self.graph,
            request.q_start,
            &self.settings,
        )?;
        let plan_graph = PlanGraph::from_constraint_graph(&self.graph);
        let (mut problem, settled) = planning_problem(
            &mut contexts[0],
            &self.graph,
            &self.artifact,
            request.q_start,
        )?;
        if settled.is_none() {
            problem.init_state = start;
            problem.q_init = request.q_start.to_vec();
        }
        let report = plan_with_contexts(
            &mut contexts,
            &plan_graph,
            &problem,
            &self.settings,
            self.seed.wrapping_add(request.attempt as u64),
        )?;
        Ok(report.plan)
    }

    fn apply_calibration(&mut self, gripper: &str, correction: &Se3) -> Result<(), ExecError> {
        self.model = Arc::new(corrected_model(&mut self.artifact, gripper, correction)?);
        Ok(())
    }
}
