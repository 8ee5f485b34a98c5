//! [`RunRecorder`]: the observer that writes a run's outputs into a directory as it goes:
//! `trajectory.csv`, `run.mcap`, `plan.json` (the latest plan; earlier ones as
//! `plan.<attempt>.json`), and at the end `report.json` and `report.html` (its plots
//! sampled every [`RecorderOptions::plot_every`] ticks, its replay at 25 Hz of simulated
//! time through [`ReplayRecorder`]). If the run is
//! interrupted (the recorder is dropped before the run finished), the CSV and MCAP are
//! closed properly and the report page says where the run stopped. Every file is written
//! atomically ([`crate::files`]): a reader sees a complete file or none.
//!
//! Write errors do not stop the run: the first one is kept ([`RunRecorder::take_error`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::super::{
    ControlStatus, Estimate, ExecError, ExecObserver, FailureRecord, RunReport, Stage, TickRecord,
    WorldEvent,
};
use super::html_report::{segments_json, PlotGroup};
use super::{
    render_report, BodyRole, LiveOptions, LiveView, McapLog, ReplayRecorder, ReportPage,
    SegmentRow, Series, SwitchMsg, TrajectoryCsv,
};
use crate::control::ErrorUnit;
use crate::graph::layout::Layout;
use crate::math::Se3;
use crate::model::Model;
use crate::planner::{Plan, PlanSegment};

/// What the recorder writes and how often.
#[derive(Clone, Debug)]
pub struct RecorderOptions {
    /// Title of the report (task name).
    pub title: String,
    /// Names of the configuration coordinates (nq).
    pub q_names: Vec<String>,
    /// Every task name of the controllers (a trajectory.csv column each).
    pub task_names: Vec<String>,
    /// Coordinates plotted as joint trajectories (when `joint_groups` is empty, as one plot).
    pub plot_q: Vec<usize>,
    /// Joint trajectory plots: (title with its unit, coordinates), one unit each.
    pub joint_groups: Vec<(String, Vec<usize>)>,
    /// Gripper names, scene order (the grip force series).
    pub gripper_names: Vec<String>,
    /// States of the graph: (name, is waypoint).
    pub states: Vec<(String, bool)>,
    /// The run's model: with it the MCAP log carries every link's transform and the scene
    /// geometry (without it, the object poses only), and the report a 3-D replay.
    pub model: Option<Arc<Model>>,
    /// The graph's layered layout and the full name of each of its states; without it the
    /// report draws the states on a circle.
    pub graph: Option<(Layout, Vec<String>)>,
    /// The role of each body of `model`, for the 3-D replay (none: no replay).
    pub body_roles: Option<Vec<BodyRole>>,
    /// Provenance shown at the top of the report: (what, value).
    pub provenance: Vec<(String, String)>,
    /// A CSV row every this many ticks.
    pub csv_every: usize,
    /// MCAP joint states and poses every this many ticks.
    pub mcap_every: usize,
    /// A plot point every this many ticks.
    pub plot_every: usize,
    /// plan.json indented (default: compact).
    pub pretty_plans: bool,
    /// Serve the MCAP log's channels live over WebSocket while the run executes.
    pub live: Option<LiveOptions>,
}

impl RecorderOptions {
    /// Options with the given names and the default rates (CSV and MCAP at 100 Hz, plots at
    /// 50 Hz of a 1 kHz loop).
    pub fn new(
        title: &str,
        q_names: Vec<String>,
        plot_q: Vec<usize>,
        states: Vec<(String, bool)>,
    ) -> Self {
        RecorderOptions {
            title: title.to_string(),
            q_names,
            task_names: Vec::new(),
            plot_q,
            joint_groups: Vec::new(),
            gripper_names: Vec::new(),
            states,
            model: None,
            graph: None,
            body_roles: None,
            provenance: Vec::new(),
            csv_every: 10,
            mcap_every: 10,
            plot_every: 20,
            pretty_plans: false,
            live: None,
        }
    }
}

/// Writes a run's outputs.
pub struct RunRecorder {
    dir: PathBuf,
    options: RecorderOptions,
    csv: TrajectoryCsv,
    mcap: McapLog,
    page: ReportPage,
    replay: Option<ReplayRecorder>,
    /// The coordinates of each joint plot's series.
    joint_coords: Vec<Vec<usize>>,
    /// Goal poses `X_WO` by object name.
    goals: Vec<(String, Se3)>,
    ticks: usize,
    last_t: f64,
    /// Time of the last plot point (s).
    last_plot_t: f64,
    error: Option<ExecError>,
}

impl RunRecorder {
    /// Creates `dir` (if missing) and the streaming files.
    pub fn create(dir: &Path, options: RecorderOptions) -> Result<RunRecorder, ExecError> {
        std::fs::create_dir_all(dir).map_err(|source| ExecError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let csv = TrajectoryCsv::create(
            &dir.join("trajectory.csv"),
            &options.q_names,
            &options.task_names,
            options.csv_every,
        )?;
        let mcap = McapLog::create(
            &dir.join("run.mcap"),
            &options.q_names,
            options.model.clone(),
            options.mcap_every,
            options.live.as_ref(),
        )?;
        let name = |i: usize| {
            options
                .q_names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("q{i}"))
        };
        let groups: Vec<(String, Vec<usize>)> = if options.joint_groups.is_empty() {
            vec![("joint positions".into(), options.plot_q.clone())]
        } else {
            options.joint_groups.clone()
        };
        let joint_coords = groups.iter().map(|(_, c)| c.clone()).collect();
        let joints = groups
            .iter()
            .map(|(title, coords)| PlotGroup {
                title: title.clone(),
                y_label: unit_label(title),
                log_y: false,
                series: coords
                    .iter()
                    .map(|&i| Series {
                        name: name(i),
                        points: Vec::new(),
                    })
                    .collect(),
            })
            .collect();
        let replay = options.model.as_ref().zip(options.body_roles.as_ref());
        let replay = replay.map(|(model, roles)| {
            let roles = roles.clone();
            ReplayRecorder::new(model.clone(), move |b| {
                roles.get(b).copied().unwrap_or(BodyRole::Environment)
            })
        });
        let page = ReportPage {
            title: options.title.clone(),
            states: options.states.clone(),
            graph: options.graph.clone(),
            provenance: options.provenance.clone(),
            replay_notes: replay
                .as_ref()
                .map(|r| r.notes().to_vec())
                .unwrap_or_default(),
            joints,
            ..ReportPage::default()
        };
        Ok(RunRecorder {
            dir: dir.to_path_buf(),
            options,
            csv,
            mcap,
            page,
            replay,
            joint_coords,
            goals: Vec::new(),
            ticks: 0,
            last_t: 0.0,
            last_plot_t: 0.0,
            error: None,
        })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The live view, when the run is served ([`RecorderOptions::live`]).
    pub fn live(&self) -> Option<&LiveView> {
        self.mcap.live()
    }

    /// The first write error, if any.
    pub fn take_error(&mut self) -> Option<ExecError> {
        self.error.take()
    }

    fn keep(&mut self, r: Result<(), ExecError>) {
        if let Err(e) = r {
            self.error.get_or_insert(e);
        }
    }

    fn write_file(&mut self, name: &str, text: &str) {
        let path = self.dir.join(name);
        let r = crate::files::write_atomic(&path, text.as_bytes())
            .map_err(|source| ExecError::Io { path, source });
        self.keep(r);
    }

    fn write_page(&mut self) {
        if let Some(r) = &self.replay {
            self.page.replay_json = Some(r.to_json(&segments_json(&self.page.segments)));
        }
        let html = render_report(&self.page);
        self.write_file("report.html", &html);
    }
}

impl RunRecorder {
    /// A task's error, split by unit into the plot of each unit it has rows in (a task
    /// without units given goes to a plot of whole norms).
    fn record_task_errors(&mut self, tick: &TickRecord<'_>) {
        for (i, name) in tick.task_names.iter().enumerate() {
            let parts: Vec<(&str, f64)> = match tick.task_errors_by_unit.get(i) {
                Some(by_unit) => ErrorUnit::ALL
                    .iter()
                    .zip(by_unit)
                    .filter(|(_, e)| !e.is_nan())
                    .map(|(u, e)| (u.symbol(), *e))
                    .collect(),
                None => match tick.task_errors.get(i) {
                    Some(e) => vec![("task units", *e)],
                    None => Vec::new(),
                },
            };
            for (unit, e) in parts {
                let g = match self
                    .page
                    .task_errors
                    .iter()
                    .position(|g| g.y_label == format!("error ({unit})"))
                {
                    Some(g) => g,
                    None => {
                        self.page.task_errors.push(PlotGroup {
                            title: format!("task error norms in {unit} (log scale)"),
                            y_label: format!("error ({unit})"),
                            log_y: true,
                            series: Vec::new(),
                        });
                        self.page.task_errors.len() - 1
                    }
                };
                let series = &mut self.page.task_errors[g].series;
                let k = series
                    .iter()
                    .position(|s| s.name == *name)
                    .unwrap_or(series.len());
                // Absent at the previous plot point: break the line.
                if let Some(&(t, _)) = series.get(k).and_then(|s| s.points.last()) {
                    if t < self.last_plot_t - 1e-9 {
                        series[k].points.push((t, f64::NAN));
                    }
                }
                push_point(series, k, || name.clone(), (tick.t_s, e));
            }
        }
    }
}

/// Appends `point` to series `k`, creating it (named by `name`) when `k` is one past the end.
fn push_point(
    series: &mut Vec<Series>,
    k: usize,
    name: impl FnOnce() -> String,
    point: (f64, f64),
) {
    if k == series.len() {
        series.push(Series {
            name: name(),
            points: Vec::new(),
        });
    }
    if let Some(s) = series.get_mut(k) {
        s.points.push(point);
    }
}

/// The angle of the rotation from `a` to `b` (rad).
fn rotation_angle(a: &Se3, b: &Se3) -> f64 {
    let r = a.rotation.transpose() * b.rotation;
    ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}

/// The y label of a joint plot titled `… (unit)`: `position (unit)`.
fn unit_label(title: &str) -> String {
    match title.rfind('(') {
        Some(i) if title.ends_with(')') => format!("position {}", &title[i..]),
        _ => "position".into(),
    }
}

impl ExecObserver for RunRecorder {
    fn on_stage(&mut self, _stage: Stage, _attempt: usize) {}

    fn on_estimate(&mut self, e: &Estimate) {
        let text = format!("state `{}`", e.state);
        let r = self.mcap.log_event(e.t_s, "estimate", &text);
        self.keep(r);
    }

    fn on_plan(&mut self, plan: &Plan, attempt: usize) {
        let mut named = plan.clone();
        named.q_names = self.options.q_names.clone();
        let json = if self.options.pretty_plans {
            named.to_json_pretty()
        } else {
            named.to_json()
        };
        self.write_file("plan.json", &json);
        self.write_file(&format!("plan.{attempt}.json"), &json);
        self.page.plans = attempt + 1;
        if let Some(r) = self.replay.as_mut() {
            r.on_plan(plan, attempt);
        }
    }

    fn on_goal(&mut self, goals: &[(String, Se3)]) {
        self.goals = goals.to_vec();
    }

    fn on_segment_start(&mut self, index: usize, segment: &PlanSegment, _task_names: &[String]) {
        let controller = segment
            .controller
            .clone()
            .unwrap_or_else(|| segment.transition.clone());
        let r = self.mcap.log_switch(&SwitchMsg {
            t_s: self.last_t,
            segment: index,
            controller: &controller,
            transition: &segment.transition,
            from_state: &segment.from_state,
            to_state: &segment.to_state,
        });
        self.keep(r);
        self.page.segments.push(SegmentRow {
            index,
            transition: segment.transition.clone(),
            controller,
            t0: self.last_t,
            t1: f64::NAN,
            status: "running".into(),
            from_state: segment.from_state.clone(),
            to_state: segment.to_state.clone(),
        });
        if let Some(r) = self.replay.as_mut() {
            r.on_segment_start(self.last_t);
        }
    }

    fn on_tick(&mut self, tick: &TickRecord<'_>) {
        self.last_t = tick.t_s;
        let r = self.csv.write_tick(tick);
        self.keep(r);
        let r = self.mcap.log_tick(tick);
        self.keep(r);
        if let Some(r) = self.replay.as_mut() {
            r.on_tick(tick.t_s, tick.q);
        }
        self.ticks += 1;
        if (self.ticks - 1) % self.options.plot_every.max(1) != 0 {
            return;
        }
        self.record_task_errors(tick);
        self.last_plot_t = tick.t_s;
        for (g, coords) in self.page.joints.iter_mut().zip(&self.joint_coords) {
            for (s, &i) in g.series.iter_mut().zip(coords) {
                if let Some(x) = tick.q.get(i) {
                    s.points.push((tick.t_s, *x));
                }
            }
        }
        for (k, (x, name)) in tick.objects.iter().zip(tick.object_names).enumerate() {
            for (axis, label) in ["x", "y", "z"].iter().enumerate() {
                push_point(
                    &mut self.page.objects,
                    3 * k + axis,
                    || format!("{name} {label}"),
                    (tick.t_s, x.translation[axis]),
                );
            }
            if let Some((_, goal)) = self.goals.iter().find(|(n, _)| n == name) {
                let k = self
                    .page
                    .object_angles
                    .iter()
                    .position(|s| s.name == *name)
                    .unwrap_or(self.page.object_angles.len());
                let angle = rotation_angle(goal, x).to_degrees();
                push_point(
                    &mut self.page.object_angles,
                    k,
                    || name.clone(),
                    (tick.t_s, angle),
                );
                let d = (x.translation - goal.translation).norm();
                push_point(
                    &mut self.page.object_distances,
                    k,
                    || name.clone(),
                    (tick.t_s, d),
                );
            }
        }
        for (g, f) in tick.forces.iter().enumerate() {
            let name = self
                .options
                .gripper_names
                .get(g)
                .cloned()
                .unwrap_or_else(|| format!("gripper {g}"));
            push_point(&mut self.page.forces, g, || name, (tick.t_s, *f));
        }
    }

    fn on_segment_end(&mut self, _index: usize, _segment: &PlanSegment, status: &ControlStatus) {
        if let Some(s) = self.page.segments.last_mut() {
            s.t1 = self.last_t;
            s.status = match status {
                ControlStatus::Running => "running".into(),
                ControlStatus::Done => "done".into(),
                ControlStatus::Failed { reason } => format!("failed: {reason}"),
            };
        }
        let r = self.csv.flush();
        self.keep(r);
    }

    fn on_world_event(&mut self, event: &WorldEvent) {
        let text = format!("{:?}", event.kind);
        let kind = text.split([' ', '{']).next().unwrap_or("event").to_string();
        let r = self.mcap.log_event(event.t_s, &kind, &text);
        self.keep(r);
    }

    fn on_failure(&mut self, f: &FailureRecord) {
        let r = self.mcap.log_event(f.t_s, "failure", &f.reason);
        self.keep(r);
    }

    fn on_finish(&mut self, report: &RunReport) {
        self.page.report = report.clone();
        self.page.finished = true;
        let r = self.csv.finish();
        self.keep(r);
        let r = self.mcap.finish();
        self.keep(r);
        match serde_json::to_string_pretty(report) {
            Ok(json) => self.write_file("report.json", &(json + "\n")),
            Err(source) => self.keep(Err(ExecError::Json {
                what: "run report",
                source,
            })),
        }
        self.write_page();
    }
}

impl Drop for RunRecorder {
    fn drop(&mut self) {
        if self.page.finished {
            return;
        }
        let _ = self.csv.finish();
        let _ = self.mcap.finish();
        let at = self
            .page
            .segments
            .last()
            .map(|s| format!("during segment {} (`{}`)", s.index, s.transition))
            .unwrap_or_else(|| "before execution".into());
        self.page.report.stopped = Some(format!(
            "the run was interrupted at t = {:.3} s {at}",
            self.last_t
        ));
        self.page.report.simulated_time_s = self.last_t;
        self.write_page();
    }
}
