//! `agimus plan TASK|ARTIFACT -o DIR`: plan the artifact's problem (Manipulation-RRT,
//! random shortcut, time parameterisation) and write `plan.json`; when no plan is found,
//! print the per-transition diagnostics and write them as `diagnostics.json` (exit 1).
//! `--export joint-trajectory` also writes `trajectory.<robot>.json` per robot.

use std::time::Duration;

use agimus_runtime::exec::output::joint_trajectories;
use agimus_runtime::files::write_atomic;
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::planner::{
    plan_artifact, Diagnostics, PlanFailure, PlannerSettings, SearchStage,
};
use indicatif::ProgressBar;
use serde::Serialize;

use crate::cli::{Export, Format, PlanArgs};
use crate::commands::artifact_input::{artifact_file, load_input};
use crate::commands::output_dir::OutputDir;
use crate::output::outln;
use crate::Failure;

#[derive(Serialize)]
struct Output<'a> {
    plan: String,
    diagnostics: String,
    segments: usize,
    duration_s: f64,
    search_ms: f64,
    shortcut_ms: f64,
    timing_ms: f64,
    length_before_shortcut: f64,
    length_after_shortcut: f64,
    /// Configuration distance by which the start was settled onto its state, if it was.
    settled_distance: Option<f64>,
    /// The states the plan passes through, and a shortest sequence the graph admits.
    state_sequence: &'a [String],
    shortest_state_sequence: &'a [String],
    detours_cut: usize,
    search: &'a Diagnostics,
}

/// Runs `agimus plan`.
pub fn run(args: &PlanArgs) -> Result<(), Failure> {
    let out = OutputDir::claim(&args.output, artifact_file(&args.input).as_deref())?;
    let loaded = load_input(&args.input, &args.task_input, out.path())?;
    let graph = ConstraintGraph::from_artifact(&loaded.artifact)
        .map_err(|e| Failure::error("the artifact's graph is invalid", e))?;
    let mut settings = PlannerSettings::for_artifact(&loaded.artifact.planner);
    settings.time_budget = args.budget;
    args.threads.apply(&mut settings);
    if let Some(n) = args.max_iterations {
        settings.max_iterations = n;
    }
    settings.stop = crate::signals::install();
    let spinner = if args.format == Format::Text && !args.quiet {
        ProgressBar::new_spinner()
    } else {
        ProgressBar::hidden()
    };
    spinner.enable_steady_tick(Duration::from_millis(100));
    spinner.set_message(format!("planning (seed {})", args.seed));
    let result = plan_artifact(
        &loaded.model,
        &graph,
        &loaded.artifact,
        &settings,
        args.seed,
    );
    spinner.finish_and_clear();
    let diagnostics_path = out.path().join("diagnostics.json");
    let write = |path: &std::path::Path, text: &str| {
        write_atomic(path, text.as_bytes())
            .map_err(|e| Failure::error(format!("cannot write `{}`", path.display()), e))
    };
    match result {
        Ok(mut report) => {
            report.plan.q_names = loaded.model.coordinate_names();
            let plan = &report.plan;
            let plan_path = plan
                .write_to_dir(out.path(), args.pretty)
                .map_err(|e| Failure::error("cannot write plan.json", e))?;
            if args.export.contains(&Export::JointTrajectory) {
                let objects: Vec<&str> = (loaded.artifact.objects.iter())
                    .map(|o| o.name.as_str())
                    .collect();
                for (robot, t) in joint_trajectories(plan, &loaded.model, &objects) {
                    let path = out.path().join(format!("trajectory.{robot}.json"));
                    let json = serde_json::to_string(&t).expect("a trajectory serialises") + "\n";
                    write(&path, &json)?;
                }
            }
            write(&diagnostics_path, &report.diagnostics.to_json())?;
            let s = &report.plan.statistics;
            match args.format {
                Format::Text => {
                    if let Some(settled) = &report.settled {
                        outln!(
                            "the start satisfied no state exactly: settled onto `{}` (moved by {:.2e} in configuration distance)",
                            graph.state(settled.state).name,
                            settled.distance
                        );
                    }
                    outln!(
                        "plan found: {} segment(s), {:.2} s; search {:.1} ms ({} iterations, {} nodes{}), shortcut {:.1} ms (length {:.3} -> {:.3}), timing {:.1} ms",
                        report.plan.segments.len(),
                        report.plan.duration_s,
                        report.search_time.as_secs_f64() * 1e3,
                        s.iterations,
                        s.roadmap_nodes,
                        match s.solved_by {
                            SearchStage::SequenceWalk => "; found by the walk along the state sequence",
                            SearchStage::ManipulationRrt => "",
                        },
                        report.shortcut_time.as_secs_f64() * 1e3,
                        s.length_before_shortcut,
                        s.length_after_shortcut,
                        report.timing_time.as_secs_f64() * 1e3,
                    );
                    let changes = |v: &[String]| v.len().saturating_sub(1);
                    outln!(
                        "states: {} ({} transition(s); the fewest the graph admits: {}; {} detour(s) cut)",
                        s.state_sequence.join(" > "),
                        changes(&s.state_sequence),
                        if s.shortest_state_sequence.is_empty() {
                            "none found".to_owned()
                        } else {
                            changes(&s.shortest_state_sequence).to_string()
                        },
                        s.detours_cut
                    );
                    for seg in &report.plan.segments {
                        outln!(
                            "  {:8.3} .. {:8.3} s  {}  [{}]",
                            seg.start_time_s,
                            seg.end_time_s,
                            seg.transition,
                            seg.controller.as_deref().unwrap_or("-")
                        );
                    }
                    outln!("wrote {}", plan_path.display());
                    outln!("wrote {}", diagnostics_path.display());
                }
                Format::Json => {
                    let out = Output {
                        plan: plan_path.display().to_string(),
                        diagnostics: diagnostics_path.display().to_string(),
                        segments: report.plan.segments.len(),
                        duration_s: report.plan.duration_s,
                        search_ms: report.search_time.as_secs_f64() * 1e3,
                        shortcut_ms: report.shortcut_time.as_secs_f64() * 1e3,
                        timing_ms: report.timing_time.as_secs_f64() * 1e3,
                        length_before_shortcut: s.length_before_shortcut,
                        length_after_shortcut: s.length_after_shortcut,
                        settled_distance: report.settled.as_ref().map(|s| s.distance),
                        state_sequence: &s.state_sequence,
                        shortest_state_sequence: &s.shortest_state_sequence,
                        detours_cut: s.detours_cut,
                        search: &report.diagnostics,
                    };
                    let text = serde_json::to_string_pretty(&out)
                        .map_err(|e| Failure::error("cannot write the summary as JSON", e))?;
                    outln!("{text}");
                }
            }
            Ok(())
        }
        Err(PlanFailure::NotFound { diagnostics }) => {
            write(&diagnostics_path, &diagnostics.to_json())?;
            if args.format == Format::Text {
                print_diagnostics(&diagnostics)?;
            } else {
                outln!("{}", diagnostics.to_json());
            }
            Err(Failure::Failed(format!(
                "no plan found; diagnostics written to `{}`",
                diagnostics_path.display()
            )))
        }
        // The problem itself is unusable (a start in collision or on no state): invalid input.
        Err(e) => Err(Failure::error("cannot plan", e)),
    }
}

/// The "why can't it plan?" table (the diagnostics' own rendering: every transition with
/// its counts and the pairs that collided most), then the transitions that never succeeded.
fn print_diagnostics(d: &Diagnostics) -> Result<(), Failure> {
    outln!("{}", d.to_string().trim_end());
    let failing: Vec<&str> = d
        .failing_transitions()
        .map(|t| t.transition.as_str())
        .collect();
    if !failing.is_empty() {
        outln!("never succeeded: {}", failing.join(", "));
    }
    Ok(())
}
