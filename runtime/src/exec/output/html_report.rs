//! `report.html`: one self-contained page (inline CSS and SVG, no script, no network)
//! summarising a run: outcome, re-plans, timings, failures, estimates, calibration
//! corrections, task errors per controller over time, joint trajectories, object positions,
//! and the constraint graph with the executed path highlighted.
//!
//! The page is well-formed XML (XHTML syntax: every element closed, only XML entities) so
//! it can be checked with an XML parser. Conventions: SI units, angles in degrees where
//! labelled so.

use std::fmt::Write;

use super::super::RunReport;
use super::svg_plot::{graph_svg, xml_escape, Band, LinePlot};
use super::Series;

/// One executed segment, for the report.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentRow {
    /// Executed-segment index.
    pub index: usize,
    /// Transition.
    pub transition: String,
    /// Controller.
    pub controller: String,
    /// Start time (s, simulated).
    pub t0: f64,
    /// End time (s, simulated); `NaN` while running.
    pub t1: f64,
    /// How it ended.
    pub status: String,
}

/// Everything the page shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportPage {
    /// Title (task name).
    pub title: String,
    /// The run report.
    pub report: RunReport,
    /// Whether the run ended normally (false: the page was written when the run was
    /// interrupted).
    pub finished: bool,
    /// Segments.
    pub segments: Vec<SegmentRow>,
    /// Task error series (one per task name).
    pub task_errors: Vec<Series>,
    /// Joint trajectories.
    pub joints: Vec<Series>,
    /// Object position series (x, y, z per object).
    pub objects: Vec<Series>,
    /// States of the graph: (name, is waypoint).
    pub states: Vec<(String, bool)>,
    /// The compiler's drawing of the graph, if given (an `<svg>` element).
    pub graph_svg: Option<String>,
    /// Number of plans made.
    pub plans: usize,
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;max-width:1100px;color:#222}\
h1{font-size:1.5em}h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left;font-size:0.9em}\
.ok{color:#1a7f37;font-weight:bold}.fail{color:#c62828;font-weight:bold}code{font-size:0.9em}";

/// Renders the page.
pub fn render_report(page: &ReportPage) -> String {
    let r = &page.report;
    let mut o = String::new();
    o.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\"><head><meta charset=\"utf-8\"/>");
    let _ = write!(
        o,
        "<title>agimus run: {}</title><style>{STYLE}</style></head><body>",
        xml_escape(&page.title)
    );
    let _ = write!(o, "<h1>agimus run: {}</h1>", xml_escape(&page.title));
    let (class, verdict) = if r.success {
        ("ok", "SUCCESS")
    } else if page.finished {
        ("fail", "FAILURE")
    } else {
        ("fail", "INTERRUPTED")
    };
    let _ = write!(o, "<p class=\"{class}\">{verdict}</p>");
    if let Some(stop) = &r.stopped {
        let _ = write!(o, "<p>Stopped: {}</p>", xml_escape(stop));
    }
    o.push_str("<h2>Summary</h2><table>");
    let row = |o: &mut String, k: &str, v: String| {
        let _ = write!(
            o,
            "<tr><th>{}</th><td>{}</td></tr>",
            xml_escape(k),
            xml_escape(&v)
        );
    };
    row(&mut o, "success", r.success.to_string());
    row(&mut o, "plans made", page.plans.to_string());
    row(&mut o, "re-plans", r.replans.to_string());
    row(&mut o, "segments executed", r.segments_executed.to_string());
    row(
        &mut o,
        "simulated time",
        format!("{:.3} s", r.simulated_time_s),
    );
    row(
        &mut o,
        "wall time: estimation",
        format!("{:.4} s", r.timings.estimation_s),
    );
    row(
        &mut o,
        "wall time: planning",
        format!("{:.4} s", r.timings.planning_s),
    );
    row(
        &mut o,
        "wall time: execution",
        format!("{:.4} s", r.timings.execution_s),
    );
    row(
        &mut o,
        "wall time: total",
        format!("{:.4} s", r.timings.total_s),
    );
    for e in &r.final_errors {
        row(
            &mut o,
            &format!("final error of {}", e.object),
            format!("{:.4} m, {:.2} deg", e.position_m, e.rotation_deg),
        );
    }
    o.push_str("</table>");
    o.push_str("<h2>Failures</h2>");
    if r.failures.is_empty() {
        o.push_str("<p>None.</p>");
    } else {
        o.push_str("<table><tr><th>t (s)</th><th>stage</th><th>segment</th><th>kind</th><th>recovered</th><th>reason</th></tr>");
        for f in &r.failures {
            let _ = write!(
                o,
                "<tr><td>{:.3}</td><td>{:?}</td><td>{}</td><td>{:?}</td><td>{}</td><td>{}</td></tr>",
                f.t_s,
                f.stage,
                f.segment.map(|s| s.to_string()).unwrap_or_default(),
                f.kind,
                f.recovered,
                xml_escape(&f.reason)
            );
        }
        o.push_str("</table>");
    }
    o.push_str("<h2>Estimates</h2><table><tr><th>t (s)</th><th>state</th><th>projection corrections</th></tr>");
    for e in &r.estimates {
        let corr: Vec<String> = e
            .corrections
            .iter()
            .map(|c| {
                format!(
                    "{}: {:.4} m, {:.2} deg",
                    c.body,
                    c.translation_m,
                    c.rotation_rad.to_degrees()
                )
            })
            .collect();
        let _ = write!(
            o,
            "<tr><td>{:.3}</td><td>{}</td><td>{}</td></tr>",
            e.t_s,
            xml_escape(&e.state),
            xml_escape(&corr.join("; "))
        );
    }
    o.push_str("</table>");
    if !r.calibrations.is_empty() {
        o.push_str("<h2>Calibration corrections</h2><table><tr><th>t (s)</th><th>gripper</th><th>translation (m)</th><th>rotation (deg)</th></tr>");
        for c in &r.calibrations {
            let _ = write!(
                o,
                "<tr><td>{:.3}</td><td>{}</td><td>[{:.4}, {:.4}, {:.4}]</td><td>{:.2}</td></tr>",
                c.t_s,
                xml_escape(&c.gripper),
                c.translation[0],
                c.translation[1],
                c.translation[2],
                c.rotation_rad.to_degrees()
            );
        }
        o.push_str("</table>");
    }
    let bands: Vec<Band> = page
        .segments
        .iter()
        .map(|s| Band {
            x0: s.t0,
            x1: if s.t1.is_finite() {
                s.t1
            } else {
                r.simulated_time_s
            },
            label: format!("{}: {}", s.index, s.controller),
        })
        .collect();
    o.push_str("<h2>Task errors per controller</h2><p>Shaded bands: one per executed segment (hover for its controller).</p>");
    o.push_str(
        &LinePlot {
            title: "task error norms (log scale)".into(),
            x_label: "time (s)".into(),
            y_label: "error (m, rad, N)".into(),
            series: page.task_errors.clone(),
            bands: bands.clone(),
            log_y: true,
        }
        .to_svg(1050.0, 340.0),
    );
    o.push_str("<h2>Joint trajectories</h2>");
    o.push_str(
        &LinePlot {
            title: "joint positions".into(),
            x_label: "time (s)".into(),
            y_label: "rad or m".into(),
            series: page.joints.clone(),
            bands: bands.clone(),
            log_y: false,
        }
        .to_svg(1050.0, 340.0),
    );
    o.push_str("<h2>Object positions</h2>");
    o.push_str(
        &LinePlot {
            title: "object positions".into(),
            x_label: "time (s)".into(),
            y_label: "m".into(),
            series: page.objects.clone(),
            bands,
            log_y: false,
        }
        .to_svg(1050.0, 300.0),
    );
    o.push_str("<h2>Constraint graph and executed path</h2><p>Filled: visited states; red arrows: the sequence of states visited, numbered.</p>");
    o.push_str(&graph_svg(&page.states, &r.visited_states, 1050.0, 620.0));
    if let Some(svg) = &page.graph_svg {
        o.push_str("<h3>Compiled graph</h3>");
        o.push_str(svg);
    }
    o.push_str("<h2>Executed segments</h2><table><tr><th>#</th><th>transition</th><th>controller</th><th>start (s)</th><th>end (s)</th><th>status</th></tr>");
    for s in &page.segments {
        let _ = write!(
            o,
            "<tr><td>{}</td><td><code>{}</code></td><td><code>{}</code></td><td>{:.3}</td><td>{}</td><td>{}</td></tr>",
            s.index,
            xml_escape(&s.transition),
            xml_escape(&s.controller),
            s.t0,
            if s.t1.is_finite() { format!("{:.3}", s.t1) } else { "running".into() },
            xml_escape(&s.status)
        );
    }
    o.push_str("</table></body></html>\n");
    o
}

/// Strips an XML declaration and DOCTYPE from an SVG document so it can be inlined.
pub fn inline_svg(document: &str) -> Option<String> {
    let start = document.find("<svg")?;
    let end = document.rfind("</svg>")? + "</svg>".len();
    (end > start).then(|| document[start..end].to_string())
}
