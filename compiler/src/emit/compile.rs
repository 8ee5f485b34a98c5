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
    /// The initial grasp state, if the task names one (`initial.grasps`; without them the
    /// start's state is the one its configuration implies, usually `free`).
    pub initial_state: Option<crate::factory::StateId>,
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
    compile_task(task.get(), options)
}

/// Compiles a task IR built without `spec` (the workspace's tests and benches, feature
/// `test-support`). The factory re-checks the invariants it relies on (unique names, handle
/// ownership, patterns) and reports a [`CompileError`] instead of failing later.
#[cfg(feature = "test-support")]
pub fn compile_ir(task: &TaskIr, options: &CompileOptions) -> Result<Compiled, CompileError> {
    compile_task(task, options)
}

/// [`compile`] of the IR inside a validated task (or, for `compile_ir`, any IR).
pub(crate) fn compile_task(
    task: &TaskIr,
    options: &CompileOptions,
) -> Result<Compiled, CompileError> {
    let graph = build_graph_pruned(task, &options.pruned)?;
    let initial_state = match &task.problem.initial_grasps {
        Some(pairs) => Some(named_state(task, &graph, "initial", pairs)?),
        None => None,
    };
    let goal_state = match &task.problem.goal_grasps {
        None => None,
        Some(pairs) => Some(named_state(task, &graph, "goal", pairs)?),
    };
    let controllers = generate_controllers(task, &graph);
    let summary = CompileSummary::new(task, &graph, &controllers);
    Ok(Compiled {
        task: task.clone(),
        graph,
        controllers,
        initial_state,
        goal_state,
        summary,
        options: options.clone(),
        pruning: None,
    })
}

/// The state of the grasps `pairs` (gripper, handle names; grippers not named hold nothing)
/// of the problem's `which` (`"initial"` or `"goal"`) state.
fn named_state(
    task: &TaskIr,
    graph: &Graph,
    which: &'static str,
    pairs: &[(String, String)],
) -> Result<crate::factory::StateId, CompileError> {
    let mut vector = vec![NO_HANDLE; task.grippers.len()];
    for (gripper, handle) in pairs {
        let g = task
            .grippers
            .iter()
            .position(|x| &x.name == gripper)
            .ok_or_else(|| CompileError::UnknownProblemGripper {
                which,
                gripper: gripper.clone(),
            })?;
        let h = task
            .handles
            .iter()
            .position(|x| &x.name == handle)
            .ok_or_else(|| CompileError::UnknownProblemHandle {
                which,
                gripper: gripper.clone(),
                handle: handle.clone(),
            })?;
        vector[g] = h as u16;
    }
    let name = state_name_of(task, &vector);
    graph.find_state(&name).ok_or_else(|| {
        let reason = match crate::explain::explain_absent(task, &vector) {
            Ok(absence) => absence.to_string(),
            Err(e) => e.to_string(),
        };
        CompileError::ProblemStateAbsent {
            which,
            state: name,
            reason,
        }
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
