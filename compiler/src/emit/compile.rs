//! [`compile`]: validated task -> graph + controllers + summary.

use super::{CompileError, CompileSummary};
use crate::controllers::{generate_controllers, ControllerSet, ControllerSettings};
use crate::factory::{build_graph_pruned, Graph, NO_HANDLE};
use crate::ir::{TaskIr, Validated};

/// Options of the compilation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CompileOptions {
    /// Gains, thresholds and time-outs of the generated tasks.
    pub controllers: ControllerSettings,
    /// Grasp sets (gripper, handle names) found infeasible: states holding all the grasps
    /// of one are left out of the graph (what `--prune auto` feeds back).
    pub pruned: Vec<Vec<(String, String)>>,
}

/// A compiled task: what `emit` writes.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The task it was compiled from.
    pub task: TaskIr,
    /// The constraint graph.
    pub graph: Graph,
    /// One controller per executable transition.
    pub controllers: ControllerSet,
    /// The goal state, if the task names one.
    pub goal_state: Option<crate::factory::StateId>,
    /// Counts.
    pub summary: CompileSummary,
    /// The options used.
    pub options: CompileOptions,
    /// The evidence of automatic pruning, when it ran (recorded in the artifact).
    pub pruning: Option<agimus_runtime::artifact::PruningReport>,
}

/// Compiles a validated task.
pub fn compile(
    task: &Validated<TaskIr>,
    options: &CompileOptions,
) -> Result<Compiled, CompileError> {
    compile_ir(task.get(), options)
}

/// Compiles a task IR built without `spec` (tests, benches, programmatic use). The factory
/// re-checks the invariants it relies on (unique names, handle ownership, patterns) and
/// reports a [`CompileError`] instead of failing later.
pub fn compile_ir(task: &TaskIr, options: &CompileOptions) -> Result<Compiled, CompileError> {
    let graph = build_graph_pruned(task, &options.pruned)?;
    let goal_state = match &task.problem.goal_grasps {
        None => None,
        Some(pairs) => {
            let mut vector = vec![NO_HANDLE; task.grippers.len()];
            for (gripper, handle) in pairs {
                let g = task
                    .grippers
                    .iter()
                    .position(|x| &x.name == gripper)
                    .ok_or_else(|| CompileError::UnknownGoalGripper {
                        gripper: gripper.clone(),
                    })?;
                let h = task
                    .handles
                    .iter()
                    .position(|x| &x.name == handle)
                    .ok_or_else(|| CompileError::UnknownGoalHandle {
                        gripper: gripper.clone(),
                        handle: handle.clone(),
                    })?;
                vector[g] = h as u16;
            }
            let name = state_name_of(task, &vector);
            match graph.find_state(&name) {
                Some(s) => Some(s),
                None => {
                    let reason = match crate::explain::explain_absent(task, &vector) {
                        Ok(absence) => absence.to_string(),
                        Err(e) => e.to_string(),
                    };
                    return Err(CompileError::GoalStateAbsent {
                        state: name,
                        reason,
                    });
                }
            }
        }
    };
    let controllers = generate_controllers(task, &graph);
    let summary = CompileSummary::new(task, &graph, &controllers);
    Ok(Compiled {
        task: task.clone(),
        graph,
        controllers,
        goal_state,
        summary,
        options: options.clone(),
        pruning: None,
    })
}

/// The name of the grasp state of a grasp vector (`"free"` when nothing is held).
pub fn state_name_of(task: &TaskIr, vector: &[u16]) -> String {
    let parts: Vec<String> = vector
        .iter()
        .enumerate()
        .filter(|(_, &h)| h != NO_HANDLE)
        .map(|(g, &h)| {
            format!(
                "{} grasps {}",
                task.grippers[g].name, task.handles[h as usize].name
            )
        })
        .collect();
    if parts.is_empty() {
        "free".to_owned()
    } else {
        parts.join(" : ")
    }
}
