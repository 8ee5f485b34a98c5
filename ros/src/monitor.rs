//! [`Monitor`]: what `agimus serve` publishes for a user watching the run — an
//! [`ExecObserver`] that writes the world the node believes on tf, the active transition,
//! the active controller's task errors and the supervisor's events.
//!
//! Topics (deployment names): believed tf (`tf2_msgs/TFMessage`: every object where the
//! node sees it, child of the world frame, at most every 1/30 s); transition
//! (`std_msgs/String`, at every segment start); task errors (`std_msgs/Float64MultiArray`,
//! one value per task of the active controller, the dimension labelled with the task names
//! joined by `,`, at most every 1/50 s); events (`std_msgs/String`, one JSON object each:
//! `{"event": "stage"|"plan"|"segment_start"|"segment_end"|"world"|"failure"|"finish", …}`).
//! A failed write is ignored: monitoring never stops the run.

use agimus_runtime::exec::{
    ControlStatus, ExecObserver, FailureRecord, RunReport, Stage, TickRecord, WorldEvent,
};
use agimus_runtime::planner::{Plan, PlanSegment};
use ros2_client::Publisher;
use serde_json::json;

use crate::deployment::Wiring;
use crate::msg::{
    tf_message_type, type_name, Float64MultiArray, Header, StringMsg, TfMessage, Time, Transform,
    TransformStamped, FLOAT64_MULTI_ARRAY, STRING,
};
use crate::transport::Transport;
use crate::RosError;

/// Shortest interval between two believed-tf messages (s).
const TF_PERIOD_S: f64 = 1.0 / 30.0;
/// Shortest interval between two task-error messages (s).
const ERRORS_PERIOD_S: f64 = 1.0 / 50.0;

/// The monitoring publishers (see the module documentation).
pub struct Monitor {
    tf: Publisher<TfMessage>,
    transition: Publisher<StringMsg>,
    errors: Publisher<Float64MultiArray>,
    events: Publisher<StringMsg>,
    world_frame: String,
    object_frames: Vec<String>,
    next_tf_s: f64,
    next_errors_s: f64,
    errors_msg: Float64MultiArray,
}

impl Monitor {
    /// The publishers on `transport`.
    pub fn new(transport: &mut Transport, wiring: &Wiring) -> Result<Monitor, RosError> {
        let d = &wiring.deployment;
        let q = &d.qos.monitoring;
        Ok(Monitor {
            tf: transport.publisher(&d.topics.believed_tf, tf_message_type(), q)?,
            transition: transport.publisher(&d.topics.transition, type_name(STRING), q)?,
            errors: transport.publisher(
                &d.topics.task_errors,
                type_name(FLOAT64_MULTI_ARRAY),
                q,
            )?,
            events: transport.publisher(&d.topics.events, type_name(STRING), q)?,
            world_frame: d.world_frame.clone(),
            object_frames: wiring.object_frames.clone(),
            next_tf_s: 0.0,
            next_errors_s: 0.0,
            errors_msg: Float64MultiArray::default(),
        })
    }

    fn event(&mut self, value: serde_json::Value) {
        let _ = self.events.publish(StringMsg {
            data: value.to_string(),
        });
    }
}

impl ExecObserver for Monitor {
    fn on_stage(&mut self, stage: Stage, attempt: usize) {
        self.event(json!({"event": "stage", "stage": stage, "attempt": attempt}));
    }

    fn on_plan(&mut self, plan: &Plan, attempt: usize) {
        let transitions: Vec<&str> = plan
            .segments
            .iter()
            .map(|s| s.transition.as_str())
            .collect();
        self.event(json!({"event": "plan", "attempt": attempt, "transitions": transitions}));
    }

    fn on_segment_start(&mut self, index: usize, segment: &PlanSegment, task_names: &[String]) {
        let _ = self.transition.publish(StringMsg {
            data: segment.transition.clone(),
        });
        let label = task_names.join(",");
        self.errors_msg = Float64MultiArray::labelled(&label, task_names.len());
        self.event(json!({
            "event": "segment_start",
            "segment": index,
            "transition": segment.transition,
            "tasks": task_names,
        }));
    }

    fn on_tick(&mut self, tick: &TickRecord<'_>) {
        if tick.t_s >= self.next_errors_s && !tick.task_errors.is_empty() {
            self.next_errors_s = tick.t_s + ERRORS_PERIOD_S;
            self.errors_msg.data.clear();
            self.errors_msg.data.extend_from_slice(tick.task_errors);
            let _ = self.errors.publish(self.errors_msg.clone());
        }
        if tick.t_s >= self.next_tf_s {
            self.next_tf_s = tick.t_s + TF_PERIOD_S;
            let stamp = Time::now();
            let transforms = (self.object_frames.iter().zip(tick.objects))
                .map(|(name, x)| TransformStamped {
                    header: Header {
                        stamp,
                        frame_id: self.world_frame.clone(),
                    },
                    child_frame_id: name.clone(),
                    transform: Transform::from_se3(x),
                })
                .collect();
            let _ = self.tf.publish(TfMessage { transforms });
        }
    }

    fn on_segment_end(&mut self, index: usize, segment: &PlanSegment, status: &ControlStatus) {
        let (status, reason) = match status {
            ControlStatus::Running => ("running", None),
            ControlStatus::Done => ("done", None),
            ControlStatus::Failed { reason } => ("failed", Some(reason.as_str())),
        };
        self.event(json!({
            "event": "segment_end",
            "segment": index,
            "transition": segment.transition,
            "status": status,
            "reason": reason,
        }));
    }

    fn on_world_event(&mut self, event: &WorldEvent) {
        self.event(
            json!({"event": "world", "t_s": event.t_s, "what": format!("{:?}", event.kind)}),
        );
    }

    fn on_failure(&mut self, failure: &FailureRecord) {
        self.event(json!({"event": "failure", "failure": failure}));
    }

    fn on_finish(&mut self, report: &RunReport) {
        self.event(json!({
            "event": "finish",
            "success": report.success,
            "stopped": report.stopped,
            "visited_states": report.visited_states,
        }));
    }
}
