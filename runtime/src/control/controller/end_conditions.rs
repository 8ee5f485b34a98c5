//! The end conditions of a [`Controller`] (see its module documentation): evaluated after
//! every tick from the task errors, the contact forces of [`References`] and the path's end;
//! they decide when the fingers may close and whether the controller is done or timed out.

use crate::artifact::EndCondition;
use crate::model::{frame_placement, Data, Model};

use super::super::Task;
use super::{Controller, ControllerStatus, ReferenceSource, References};

impl Controller {
    pub(super) fn end_status(
        &mut self,
        model: &Model,
        data: &mut Data,
        t: f64,
        references: &References<'_>,
    ) -> ControllerStatus {
        let mut closes = false;
        let mut contacts_met = true;
        let mut path_tasks_met = true;
        let mut timed_out = None;
        let window = self.settings.settle_window_s;
        for (index, task) in self.levels.iter().flatten().enumerate() {
            let state = &mut self.states[index];
            let gripper = match task.reference {
                ReferenceSource::Finger { gripper, .. } => Some(gripper),
                _ => None,
            };
            let force = gripper
                .and_then(|g| references.contact_forces_n.get(g).copied())
                .unwrap_or(0.0);
            match task.end {
                EndCondition::Persistent => {}
                EndCondition::PathEnd {
                    error_threshold,
                    timeout_s,
                } => {
                    if references.path_finished
                        && matches!(task.task, Task::Posture(_))
                        && task.reference.follows_path()
                    {
                        // Settled: over the last window the error decayed at less than half
                        // the task's gain (the levels above hold it where it is).
                        match state.window_start {
                            Some(t0) if t - t0 >= window => {
                                let decay = (-0.5 * task.gain_per_s * (t - t0)).exp();
                                state.settled = state.error_norm > state.window_error * decay;
                                state.window_error = state.error_norm;
                                state.window_start = Some(t);
                            }
                            Some(_) => {}
                            None => {
                                state.window_error = state.error_norm;
                                state.window_start = Some(t);
                            }
                        }
                    }
                    state.met = references.path_finished
                        && (state.error_norm <= error_threshold || state.settled);
                    if !state.met {
                        path_tasks_met = false;
                        if let Some(t_end) = self.t_path_end {
                            if t - t_end > timeout_s && timed_out.is_none() {
                                timed_out = Some(index);
                            }
                        }
                    }
                }
                EndCondition::Contact {
                    force_threshold_n,
                    timeout_s,
                } => {
                    closes = true;
                    if !state.latched && force >= force_threshold_n {
                        state.latched = true;
                    }
                    if !state.latched {
                        contacts_met = false;
                        if t - self.t_start > timeout_s && timed_out.is_none() {
                            timed_out = Some(index);
                        }
                    }
                }
                EndCondition::ContactBreak {
                    force_threshold_n,
                    timeout_s,
                } => {
                    if !state.latched && force < force_threshold_n {
                        state.latched = true;
                        if let Some(Some((g, o))) = self.record_frames.get(index) {
                            let x_wg = frame_placement(model, data, *g);
                            let x_wo = frame_placement(model, data, *o);
                            self.recorded = Some((index, x_wg.inverse_mul(&x_wo)));
                        }
                    }
                    if !state.latched {
                        contacts_met = false;
                        if t - self.t_start > timeout_s && timed_out.is_none() {
                            timed_out = Some(index);
                        }
                    }
                }
            }
        }
        // Fingers close once the path is finished and every measured task has converged.
        self.closing_allowed = references.path_finished
            && self
                .levels
                .iter()
                .flatten()
                .zip(&self.states)
                .all(|(task, state)| {
                    task.reference != ReferenceSource::MeasuredPath
                        || !matches!(task.end, EndCondition::PathEnd { .. })
                        || state.met
                });
        if let Some(task) = timed_out {
            return ControllerStatus::TimedOut { task };
        }
        // Closing on contact is the last phase of its segment (the path was finished before
        // the fingers moved); after a contact break the path is still to be tracked.
        let done = contacts_met && (closes || (references.path_finished && path_tasks_met));
        if done {
            ControllerStatus::Done
        } else {
            ControllerStatus::Running
        }
    }
}
