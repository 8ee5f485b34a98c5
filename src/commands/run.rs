//! `agimus run TASK|ARTIFACT -o DIR`: estimate, plan and execute the problem in the
//! simulated world, writing plan.json, trajectory.csv, run.mcap, report.json and
//! report.html into DIR as the run goes. Exit status 0 only when the task succeeded.

use std::path::Path;
use std::time::Duration;

use agimus_runtime::exec::output::{LiveOptions, RunRecorder};
use agimus_runtime::exec::system::{recorder_options, run_artifact, RunOptions, WorldKind};
use agimus_runtime::exec::{
    ControlStatus, ExecError, ExecObserver, FailureRecord, Fanout, FaultSet, RunReport, Stage,
};
use agimus_runtime::planner::{Plan, PlanSegment, PlannerSettings};
use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::{Format, RunArgs, World, WorldArgs};
use crate::commands::artifact_input::{artifact_file, is_task_file, load_input};
use crate::commands::output_dir::OutputDir;
use crate::output::{errln, outln};
use crate::Failure;

/// The run's options for the simulated world of `world`, seeded with `seed` (the
/// planner's and supervisor's at their defaults).
pub fn world_options(world: &WorldArgs, seed: u64) -> Result<RunOptions, Failure> {
    let faults =
        FaultSet::parse(&world.inject).map_err(|e| Failure::error("invalid --inject", e))?;
    Ok(RunOptions {
        seed,
        faults,
        start_offset_m: world.start_offset,
        start_yaw_rad: world.start_yaw,
        world_kind: match world.world {
            World::Physical => WorldKind::Physical,
            World::Kinematic => WorldKind::Kinematic,
        },
        ..RunOptions::default()
    })
}

/// Runs `agimus run`.
pub fn run(args: &RunArgs) -> Result<(), Failure> {
    let mut options = world_options(&args.world, args.seed)?;
    let out = OutputDir::claim(&args.output, artifact_file(&args.input).as_deref())?;
    let loaded = load_input(&args.input, &args.task_input, out.path())?;
    options.supervisor.max_replans = args.max_replans;
    options.planner = PlannerSettings::for_artifact(&loaded.artifact.planner);
    options.planner.time_budget = args.plan_budget;
    args.threads.apply(&mut options.planner);
    options.stop = crate::signals::install();
    let mut recorder_opts = recorder_options(&loaded.artifact, &loaded.model);
    recorder_opts.pretty_plans = args.pretty;
    recorder_opts.live = args.live.then_some(LiveOptions {
        port: args.live_port,
        speed: args.live_speed,
    });
    recorder_opts.provenance = vec![
        ("agimus version".into(), env!("CARGO_PKG_VERSION").into()),
        (
            "command".into(),
            std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join(" "),
        ),
        ("seed".into(), args.seed.to_string()),
        (
            if is_task_file(&args.input) {
                "task"
            } else {
                "input"
            }
            .into(),
            args.input.display().to_string(),
        ),
        ("artifact".into(), loaded.path.display().to_string()),
        ("artifact sha256".into(), loaded.sha256.clone()),
    ];
    let mut recorder =
        RunRecorder::create(out.path(), recorder_opts).map_err(Failure::caused_by)?;
    if let Some(live) = recorder.live() {
        errln!(
            "live: serving the run on ws://127.0.0.1:{} (Foxglove: Open connection, Foxglove WebSocket)",
            live.port()
        );
        if args.live_wait {
            errln!("live: waiting for a viewer to subscribe to /joint_states");
            live.wait_for_viewer(&options.stop);
        }
    }
    let mut progress = Progress::new(args.format == Format::Text && !args.quiet);
    let report = {
        let mut fan = Fanout {
            first: &mut recorder,
            second: &mut progress,
        };
        run_artifact(&loaded.artifact, loaded.model.clone(), &options, &mut fan)
    };
    progress.finish();
    let write_error = recorder.take_error();
    drop(recorder);
    // A run that cannot start has an unusable artifact or problem: invalid input.
    let report = report.map_err(|e| Failure::error("the run could not start", e))?;
    outputs_complete(write_error, &args.output)?;
    print_report(&report, &loaded.path, args)?;
    verdict(&report, &args.output)
}

/// An error when the recorder could not write every output into `output`.
pub fn outputs_complete(write_error: Option<ExecError>, output: &Path) -> Result<(), Failure> {
    match write_error {
        Some(e) => Err(Failure::error(
            format!("the run's outputs in `{}` are incomplete", output.display()),
            e,
        )),
        None => Ok(()),
    }
}

/// Success, or the failure of a run that did not reach its goal (its outputs in `output`).
pub fn verdict(report: &RunReport, output: &Path) -> Result<(), Failure> {
    if report.success {
        Ok(())
    } else {
        Err(Failure::Failed(format!(
            "the task did not succeed{}; outputs in `{}`",
            report
                .stopped
                .as_deref()
                .map(|s| format!(" (stopped: {s})"))
                .unwrap_or_default(),
            output.display()
        )))
    }
}

fn print_report(
    report: &RunReport,
    artifact: &std::path::Path,
    args: &RunArgs,
) -> Result<(), Failure> {
    match args.format {
        Format::Text => {
            outln!("artifact: {}", artifact.display());
            outln!("{}", report.summary());
            if report.execution.statistics.tick_time_us.is_some() {
                outln!("{}", report.execution.summary());
            }
            outln!(
                "path through the graph: {}",
                report.visited_states.join(" -> ")
            );
            for f in &report.failures {
                outln!("{}", describe_failure(f));
            }
            for f in &report.faults_without_effect {
                outln!("note: the injected fault `{f}` had no effect (its segment held or closed nothing)");
            }
            outln!(
                "wrote {0}/plan.json, {0}/trajectory.csv, {0}/run.mcap, {0}/report.json, {0}/report.html",
                args.output.display()
            );
        }
        Format::Json => {
            let text = serde_json::to_string_pretty(report)
                .map_err(|e| Failure::error("cannot write the report as JSON", e))?;
            outln!("{text}");
        }
    }
    Ok(())
}

/// One line about a failure the supervisor saw.
fn describe_failure(f: &FailureRecord) -> String {
    format!(
        "failure at t = {:.3} s ({:?}{}): {:?}: {}{}",
        f.t_s,
        f.stage,
        f.transition
            .as_deref()
            .map(|t| format!(", transition {t}"))
            .unwrap_or_default(),
        f.kind,
        f.reason,
        if f.recovered { " (recovered)" } else { "" }
    )
}

/// Progress bars on stderr: a spinner while estimating and planning, a bar over the
/// segments while executing. Hidden when stderr is not a terminal or when disabled.
struct Progress {
    bar: ProgressBar,
    segments: u64,
}

impl Progress {
    fn new(enabled: bool) -> Progress {
        let bar = if enabled {
            ProgressBar::new_spinner()
        } else {
            ProgressBar::hidden()
        };
        bar.enable_steady_tick(Duration::from_millis(100));
        Progress { bar, segments: 0 }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl ExecObserver for Progress {
    fn on_stage(&mut self, stage: Stage, attempt: usize) {
        let text = match stage {
            Stage::Estimation => "estimating the state".to_string(),
            Stage::Planning => format!("planning (request {})", attempt + 1),
            Stage::Execution => "executing".to_string(),
            Stage::GoalCheck => "checking the goal".to_string(),
        };
        if !matches!(stage, Stage::Execution) {
            self.bar.set_style(ProgressStyle::default_spinner());
        }
        self.bar.set_message(text);
    }

    fn on_plan(&mut self, plan: &Plan, attempt: usize) {
        self.segments = plan.segments.len() as u64;
        let style = ProgressStyle::with_template(
            "{spinner} executing plan {prefix} [{bar:30}] {pos}/{len} segments {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
        self.bar.set_style(style);
        self.bar.set_prefix(format!("{}", attempt + 1));
        self.bar.set_length(self.segments);
        self.bar.set_position(0);
    }

    fn on_segment_start(&mut self, _index: usize, segment: &PlanSegment, _tasks: &[String]) {
        self.bar.set_message(segment.transition.clone());
    }

    fn on_segment_end(&mut self, _index: usize, _segment: &PlanSegment, _status: &ControlStatus) {
        self.bar.inc(1);
    }

    fn on_failure(&mut self, failure: &FailureRecord) {
        self.bar.println(describe_failure(failure));
    }
}
