//! [`GoalServer`]: the `ExecuteTask` action server of `agimus serve --goals`, answering on a
//! thread of its own while the node executes (ROS 2's action protocol: the send-goal,
//! get-result and cancel-goal services, the feedback and status topics).
//!
//! One goal at a time: a goal that arrives while another is accepted or executing is
//! rejected; otherwise it is accepted at once and waits for [`GoalServer::next_goal`]. A
//! result request is answered when its goal ends (at once for a goal already ended; the
//! last [`KEPT_RESULTS`] results are kept). A cancel request moves the goals it names to
//! CANCELING and raises their stop flag: the run stops where it is (zero velocity) and the
//! goal ends CANCELED. Every status change is published on the status topic (transient
//! local: a late client sees it).

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;

use agimus_runtime::stop::StopFlag;
use ros2_client::action::{
    ActionServer, GetResultResponse, GoalId, GoalInfo, GoalStatusEnum, SendGoalResponse,
};
use ros2_client::action_msgs::{
    CancelGoalRequest, CancelGoalResponse, CancelGoalResponseEnum, GoalStatus, GoalStatusArray,
};
use ros2_client::builtin_interfaces::Time as RosTime;
use ros2_client::service::request_id::RmwRequestId;
use serde::Deserialize;

use crate::execute_task::{ExecuteTaskFeedback, ExecuteTaskGoal, ExecuteTaskResult};

/// Ended goals whose results are kept for late result requests.
pub const KEPT_RESULTS: usize = 16;

/// Interval between two polls of the action's services.
const POLL: Duration = Duration::from_millis(2);

/// The action server over ros2-client's.
pub type ExecuteTaskServer = ActionServer<ExecuteTaskGoal, ExecuteTaskResult, ExecuteTaskFeedback>;

/// How a goal ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoalEnd {
    /// Reached.
    Succeeded,
    /// Not reached: the goal was invalid, or the run failed.
    Aborted,
    /// Canceled by its client.
    Canceled,
}

/// A goal the server accepted, handed to the node.
#[derive(Clone, Debug)]
pub struct AcceptedGoal {
    /// Its id.
    pub id: GoalId,
    /// What it asks.
    pub goal: ExecuteTaskGoal,
    /// Raised when its client cancels it.
    pub stop: StopFlag,
}

struct Entry {
    id: GoalId,
    accepted: RosTime,
    status: GoalStatusEnum,
    goal: Option<ExecuteTaskGoal>,
    result: Option<ExecuteTaskResult>,
    stop: StopFlag,
}

struct Shared {
    server: ExecuteTaskServer,
    goals: Vec<Entry>,
    pending: VecDeque<GoalId>,
    waiting_results: Vec<(GoalId, RmwRequestId)>,
}

/// The action server and its thread (see the module documentation).
pub struct GoalServer {
    shared: Arc<Mutex<Shared>>,
    quit: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl GoalServer {
    /// Serves `server` on a new thread; `node_stop` raised (SIGINT) stops the goal
    /// executing as a cancel would, but it ends ABORTED.
    pub fn spawn(server: ExecuteTaskServer, node_stop: StopFlag) -> GoalServer {
        let shared = Arc::new(Mutex::new(Shared {
            server,
            goals: Vec::new(),
            pending: VecDeque::new(),
            waiting_results: Vec::new(),
        }));
        let quit = Arc::new(AtomicBool::new(false));
        let thread = {
            let shared = shared.clone();
            let quit = quit.clone();
            std::thread::spawn(move || {
                while !quit.load(Ordering::Relaxed) {
                    let mut s = lock(&shared);
                    s.poll();
                    if node_stop.is_raised() {
                        for e in s.goals.iter().filter(|e| !terminal(e.status)) {
                            e.stop.raise_because(node_stop.reason());
                        }
                    }
                    drop(s);
                    std::thread::sleep(POLL);
                }
            })
        };
        GoalServer {
            shared,
            quit,
            thread: Some(thread),
        }
    }

    /// The oldest accepted goal not yet taken, now executing.
    pub fn next_goal(&self) -> Option<AcceptedGoal> {
        let mut s = lock(&self.shared);
        let id = s.pending.pop_front()?;
        let e = s.goals.iter_mut().find(|e| e.id == id)?;
        e.status = GoalStatusEnum::Executing;
        let taken = AcceptedGoal {
            id,
            goal: e.goal.take().unwrap_or_default(),
            stop: e.stop.clone(),
        };
        s.publish_statuses();
        Some(taken)
    }

    /// Publishes feedback of goal `id`.
    pub fn feedback(&self, id: GoalId, feedback: ExecuteTaskFeedback) {
        // Lost feedback is not an error: the result says how the goal ended.
        let _ = lock(&self.shared).server.send_feedback(id, feedback);
    }

    /// Ends goal `id` with `end` and `result`, answering its waiting result requests.
    pub fn finish(&self, id: GoalId, end: GoalEnd, result: ExecuteTaskResult) {
        let mut s = lock(&self.shared);
        let status = match end {
            GoalEnd::Succeeded => GoalStatusEnum::Succeeded,
            GoalEnd::Aborted => GoalStatusEnum::Aborted,
            GoalEnd::Canceled => GoalStatusEnum::Canceled,
        };
        if let Some(e) = s.goals.iter_mut().find(|e| e.id == id) {
            e.status = status;
            e.result = Some(result.clone());
        }
        let waiting = std::mem::take(&mut s.waiting_results);
        for (goal, req) in waiting {
            if goal == id {
                let _ = s.server.send_result(
                    req,
                    GetResultResponse {
                        status,
                        result: result.clone(),
                    },
                );
            } else {
                s.waiting_results.push((goal, req));
            }
        }
        s.publish_statuses();
        s.forget_old();
    }
}

impl Drop for GoalServer {
    fn drop(&mut self) {
        self.quit.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn lock(shared: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    shared.lock().unwrap_or_else(|p| p.into_inner())
}

fn terminal(status: GoalStatusEnum) -> bool {
    matches!(
        status,
        GoalStatusEnum::Succeeded | GoalStatusEnum::Aborted | GoalStatusEnum::Canceled
    )
}

impl Shared {
    /// Answers what arrived on the three services.
    fn poll(&mut self) {
        while let Ok(Some((req, request))) = self.server.receive_goal() {
            if self.goals.iter().any(|e| e.id == request.goal_id) {
                continue; // a duplicate of a goal already answered
            }
            let busy = self.goals.iter().any(|e| !terminal(e.status));
            let stamp = RosTime::now();
            let _ = self.server.send_goal_response(
                req,
                SendGoalResponse {
                    accepted: !busy,
                    stamp,
                },
            );
            if busy {
                continue;
            }
            self.goals.push(Entry {
                id: request.goal_id,
                accepted: stamp,
                status: GoalStatusEnum::Accepted,
                goal: Some(request.goal),
                result: None,
                stop: StopFlag::new(),
            });
            self.pending.push_back(request.goal_id);
            self.publish_statuses();
        }
        while let Ok(Some((req, request))) = self.server.receive_result_request() {
            let ended = (self.goals.iter().find(|e| e.id == request.goal_id))
                .map(|e| (e.status, e.result.clone()));
            match ended {
                Some((status, Some(result))) => {
                    let _ = self
                        .server
                        .send_result(req, GetResultResponse { status, result });
                }
                Some((_, None)) => self.waiting_results.push((request.goal_id, req)),
                None => {
                    let _ = self.server.send_result(
                        req,
                        GetResultResponse {
                            status: GoalStatusEnum::Unknown,
                            result: ExecuteTaskResult::default(),
                        },
                    );
                }
            }
        }
        while let Ok(Some((req, request))) = self.server.receive_cancel_request() {
            let response = self.cancel(&request);
            let _ = self.server.send_cancel_response(req, response);
        }
    }

    /// The goals a cancel request names (ROS 2's rules: a zero id and a zero stamp name
    /// every goal; a non-zero stamp adds every goal accepted at or before it), moved to
    /// CANCELING.
    fn cancel(&mut self, request: &CancelGoalRequest) -> CancelGoalResponse {
        let Some((id, stamp)) = cancel_target(request) else {
            return CancelGoalResponse {
                return_code: CancelGoalResponseEnum::Rejected,
                goals_canceling: Vec::new(),
            };
        };
        let all = id == GoalId::ZERO && stamp == RosTime::ZERO;
        let named =
            |e: &Entry| all || e.id == id || (stamp != RosTime::ZERO && e.accepted <= stamp);
        let mut canceling = Vec::new();
        let mut terminated = false;
        for e in self.goals.iter_mut().filter(|e| named(e)) {
            if terminal(e.status) {
                terminated = true;
                continue;
            }
            e.status = GoalStatusEnum::Canceling;
            e.stop.raise_because("canceled by its client");
            canceling.push(GoalInfo {
                goal_id: e.id,
                stamp: e.accepted,
            });
        }
        let return_code = if !canceling.is_empty() {
            self.publish_statuses();
            CancelGoalResponseEnum::None
        } else if terminated {
            CancelGoalResponseEnum::GoalTerminated
        } else {
            CancelGoalResponseEnum::UnknownGoal
        };
        CancelGoalResponse {
            return_code,
            goals_canceling: canceling,
        }
    }

    fn publish_statuses(&self) {
        let status_list = (self.goals.iter())
            .map(|e| GoalStatus {
                goal_info: GoalInfo {
                    goal_id: e.id,
                    stamp: e.accepted,
                },
                status: e.status,
            })
            .collect();
        let _ = self
            .server
            .send_goal_statuses(GoalStatusArray { status_list });
    }

    /// Drops the oldest ended goals beyond [`KEPT_RESULTS`].
    fn forget_old(&mut self) {
        let ended = self.goals.iter().filter(|e| terminal(e.status)).count();
        let mut excess = ended.saturating_sub(KEPT_RESULTS);
        self.goals.retain(|e| {
            let drop = excess > 0 && terminal(e.status);
            excess -= usize::from(drop);
            !drop
        });
    }
}

/// The goal id and stamp of a cancel request. ros2-client keeps the request's fields to
/// itself; its serde form is public, and is read back here.
fn cancel_target(request: &CancelGoalRequest) -> Option<(GoalId, RosTime)> {
    #[derive(Deserialize)]
    struct Request {
        goal_info: Info,
    }
    #[derive(Deserialize)]
    struct Info {
        goal_id: GoalId,
        stamp: RosTime,
    }
    let value = serde_json::to_value(request).ok()?;
    let r: Request = serde_json::from_value(value).ok()?;
    Some((r.goal_info.goal_id, r.goal_info.stamp))
}
