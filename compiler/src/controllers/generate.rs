//! [`generate_controllers`]: the stack of every executable transition of a graph.

use agimus_runtime::artifact::StepKind;

use super::TaskSpec;
use crate::factory::{Graph, GripperId, HandleId, PoolRange, TransitionId, NO_HANDLE};
use crate::ir::TaskIr;

/// The controller of one transition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Controller {
    /// The transition it executes (its name is the controller's name).
    pub transition: TransitionId,
    /// The step.
    pub step: StepKind,
    /// Its levels (ranges into [`ControllerSet::levels`]), highest priority first.
    pub levels: PoolRange,
}

/// All controllers of a graph, in transition order, with their task pools.
#[derive(Clone, Debug, Default)]
pub struct ControllerSet {
    /// The controllers.
    pub controllers: Vec<Controller>,
    /// Levels: ranges into [`ControllerSet::tasks`].
    pub levels: Vec<PoolRange>,
    /// Tasks.
    pub tasks: Vec<TaskSpec>,
    by_transition: Vec<u32>,
}

impl ControllerSet {
    /// The controller of a transition, if it has one.
    pub fn of_transition(&self, t: TransitionId) -> Option<&Controller> {
        match self.by_transition.get(t.index()) {
            Some(&i) if i != u32::MAX => Some(&self.controllers[i as usize]),
            _ => None,
        }
    }

    /// The levels of a controller, each a slice of tasks.
    pub fn levels_of<'a>(&'a self, c: &Controller) -> impl Iterator<Item = &'a [TaskSpec]> + 'a {
        self.levels[c.levels.range()]
            .iter()
            .map(move |r| &self.tasks[r.range()])
    }

    /// Number of controllers.
    pub fn len(&self) -> usize {
        self.controllers.len()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.controllers.is_empty()
    }
}

struct Gen {
    set: ControllerSet,
    level: Vec<PoolRange>,
}

impl Gen {
    fn open(&mut self) -> u32 {
        self.set.tasks.len() as u32
    }

    fn close(&mut self, start: u32) {
        let len = self.set.tasks.len() as u32 - start;
        if len > 0 {
            self.level.push(PoolRange { start, len });
        }
    }
}

/// Generates the controllers of every transition that has a step (loops and
/// sub-transitions; waypoint transitions are executed through their sub-transitions).
pub fn generate_controllers(ir: &TaskIr, graph: &Graph) -> ControllerSet {
    let executable = graph
        .transitions
        .iter()
        .filter(|t| t.step.is_some())
        .count();
    let mut gen = Gen {
        set: ControllerSet {
            controllers: Vec::with_capacity(executable),
            levels: Vec::with_capacity(executable * 4),
            tasks: Vec::with_capacity(executable * 6),
            by_transition: vec![u32::MAX; graph.transitions.len()],
        },
        level: Vec::with_capacity(8),
    };
    let mut first_holder: Vec<Option<GripperId>> = vec![None; ir.objects.len()];
    for (ti, t) in graph.transitions.iter().enumerate() {
        let Some(step) = t.step else { continue };
        gen.level.clear();
        // 1. Balance.
        let start = gen.open();
        for (bi, b) in ir.balance.iter().enumerate() {
            gen.set
                .tasks
                .push(TaskSpec::CenterOfMass { balance: bi as u16 });
            for f in 0..b.feet.len() {
                gen.set.tasks.push(TaskSpec::FootPose {
                    balance: bi as u16,
                    foot: f as u16,
                });
            }
        }
        gen.close(start);
        // 2. Held grasps of the containing state.
        let start = gen.open();
        first_holder.fill(None);
        for (gi, &h) in graph.state_grasps(t.containing).iter().enumerate() {
            if h == NO_HANDLE {
                continue;
            }
            let o = graph.handle_object[h as usize].index();
            let relative_to = first_holder[o];
            if relative_to.is_none() {
                first_holder[o] = Some(GripperId(gi as u16));
            }
            gen.set.tasks.push(TaskSpec::HoldGrasp {
                gripper: GripperId(gi as u16),
                handle: HandleId(h),
                relative_to,
            });
        }
        gen.close(start);
        // 3. The step's own task.
        let start = gen.open();
        if let Some((gripper, handle)) = t.grasp {
            match step {
                StepKind::Approach => {
                    gen.set.tasks.push(TaskSpec::Approach { gripper, handle });
                    gen.set
                        .tasks
                        .push(TaskSpec::GripperClose { gripper, handle });
                }
                StepKind::Release => {
                    gen.set.tasks.push(TaskSpec::Retreat { gripper, handle });
                    gen.set
                        .tasks
                        .push(TaskSpec::GripperOpen { gripper, handle });
                }
                StepKind::Lift | StepKind::Lower => {
                    // The measured object pose first; the motion along the support normal,
                    // which the pose already contains, below it.
                    gen.set.tasks.push(TaskSpec::ObjectPose { gripper, handle });
                    gen.close(start);
                    let normal = gen.open();
                    gen.set.tasks.push(TaskSpec::ContactNormal {
                        gripper,
                        handle,
                        away: step == StepKind::Lift,
                    });
                    gen.close(normal);
                }
                _ => {}
            }
        }
        if !matches!(step, StepKind::Lift | StepKind::Lower) || t.grasp.is_none() {
            gen.close(start);
        }
        // 4. Posture.
        let start = gen.open();
        gen.set.tasks.push(TaskSpec::Posture);
        gen.close(start);

        let levels_start = gen.set.levels.len() as u32;
        gen.set.levels.extend_from_slice(&gen.level);
        gen.set.by_transition[ti] = gen.set.controllers.len() as u32;
        gen.set.controllers.push(Controller {
            transition: TransitionId(ti as u32),
            step,
            levels: PoolRange {
                start: levels_start,
                len: gen.level.len() as u32,
            },
        });
    }
    gen.set
}
