//! [`RunRecorder`]: the observer that writes a run's outputs into a directory as it goes:
//! `trajectory.csv`, `run.mcap`, `plan.json` (the latest plan; earlier ones as
//! `plan.<attempt>.json`), and at the end `report.json` and `report.html`. If the run is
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
use super::{render_report, McapLog, ReportPage, SegmentRow, Series, SwitchMsg, TrajectoryCsv};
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
    /// Coordinates plotted as joint trajectories.
    pub plot_q: Vec<usize>,
    /// States of the graph: (name, is waypoint).
    pub states: Vec<(String, bool)>,
    /// The compiler's graph drawing (SVG document), embedded in the report if given.
    pub graph_svg: Option<String>,
    /// The run's model: with it the MCAP log carries every link's transform and the scene
    /// geometry; without it, the object poses only.
    pub model: Option<Arc<Model>>,
    /// A CSV row every this many ticks.
    pub csv_every: usize,
    /// MCAP joint states and poses every this many ticks.
    pub mcap_every: usize,
    /// A plot point every this many ticks.
    pub plot_every: usize,
    /// plan.json indented (default: compact).
    pub pretty_plans: bool,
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
            states,
            graph_svg: None,
            model: None,
            csv_every: 10,
            mcap_every: 10,
            plot_every: 20,
            pretty_plans: false,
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
    ticks: usize,
    last_t: f64,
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
        )?;
        let page = ReportPage {
            title: options.title.clone(),
            states: options.states.clone(),
            graph_svg: options.graph_svg.as_deref().and_then(super::inline_svg),
            joints: options
                .plot_q
                .iter()
                .map(|&i| Series {
                    name: options
                        .q_names
                        .get(i)
                        .cloned()
                        .unwrap_or_else(|| format!("q{i}")),
                    points: Vec::new(),
                })
                .collect(),
            ..ReportPage::default()
        };
        Ok(RunRecorder {
            dir: dir.to_path_buf(),
            options,
            csv,
            mcap,
            page,
            ticks: 0,
            last_t: 0.0,
            error: None,
        })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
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
        let html = render_report(&self.page);
        self.write_file("report.html", &html);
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
        });
    }

    fn on_tick(&mut self, tick: &TickRecord<'_>) {
        self.last_t = tick.t_s;
        let r = self.csv.write_tick(tick);
        self.keep(r);
        let r = self.mcap.log_tick(tick);
        self.keep(r);
        self.ticks += 1;
        if (self.ticks - 1) % self.options.plot_every.max(1) != 0 {
            return;
        }
        for (name, e) in tick.task_names.iter().zip(tick.task_errors) {
            match self.page.task_errors.iter_mut().find(|s| &s.name == name) {
                Some(s) => s.points.push((tick.t_s, *e)),
                None => self.page.task_errors.push(Series {
                    name: name.clone(),
                    points: vec![(tick.t_s, *e)],
                }),
            }
        }
        for (s, &i) in self.page.joints.iter_mut().zip(&self.options.plot_q) {
            if let Some(x) = tick.q.get(i) {
                s.points.push((tick.t_s, *x));
            }
        }
        for (k, (x, name)) in tick.objects.iter().zip(tick.object_names).enumerate() {
            for (axis, label) in ["x", "y", "z"].iter().enumerate() {
                let idx = 3 * k + axis;
                if self.page.objects.len() <= idx {
                    self.page.objects.push(Series {
                        name: format!("{name} {label}"),
                        points: Vec::new(),
                    });
                }
                self.page.objects[idx]
                    .points
                    .push((tick.t_s, x.translation[axis]));
            }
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
