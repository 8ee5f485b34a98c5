//! `report.html`: one self-contained page (inline CSS, SVG and script; nothing fetched)
//! summarising a run: provenance, outcome, re-plans, timings, failures, estimates,
//! calibration corrections, a 3-D replay of the executed and planned motion
//! (`report/replay.js`, data from [`super::ReplayRecorder`]), task errors per unit, joint
//! trajectories per body group and unit, object positions and angles to their goals, grip
//! forces, and the compiled graph on its layered layout with the executed path.
//!
//! Every plot names all its series in a legend (click to hide one), has one unit on its
//! y axis, and shares the replay's time cursor. The page is well-formed XML (XHTML syntax:
//! every element closed, only XML entities, scripts in CDATA sections) so it can be checked
//! with an XML parser. Conventions: SI units, angles in degrees where labelled so.

use std::fmt::Write;

use super::super::RunReport;
use super::graph_path::{graph_path_svg, state_table};
use super::svg_plot::{graph_svg, xml_escape, Band, LinePlot};
use super::Series;
use crate::graph::layout::Layout;

/// The page's script (the replay, the cursor, the legends, the self-test).
const SCRIPT: &str = include_str!("report/replay.js");
/// The page's style sheet.
const STYLE: &str = include_str!("report/report.css");

/// One plot: a title, a y label with its unit, its series.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlotGroup {
    /// Title.
    pub title: String,
    /// Y axis label, with the unit.
    pub y_label: String,
    /// log10 y axis.
    pub log_y: bool,
    /// The series.
    pub series: Vec<Series>,
}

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
    /// State it starts in.
    pub from_state: String,
    /// State it ends in.
    pub to_state: String,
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
    /// Provenance: (what, value), e.g. the agimus version, the command, the seed.
    pub provenance: Vec<(String, String)>,
    /// Segments.
    pub segments: Vec<SegmentRow>,
    /// Task error plots (one per unit).
    pub task_errors: Vec<PlotGroup>,
    /// Joint trajectory plots (one per body group and unit).
    pub joints: Vec<PlotGroup>,
    /// Object position series (x, y, z per object; m).
    pub objects: Vec<Series>,
    /// Object angles to their goal orientations (deg).
    pub object_angles: Vec<Series>,
    /// Object distances to their goal positions (m).
    pub object_distances: Vec<Series>,
    /// Grip forces (N), one series per gripper.
    pub forces: Vec<Series>,
    /// States of the graph: (name, is waypoint).
    pub states: Vec<(String, bool)>,
    /// The graph's layered layout and the full name of each of its states, if known
    /// (otherwise the states are drawn on a circle).
    pub graph: Option<(Layout, Vec<String>)>,
    /// The replay document (JSON, see [`super::ReplayRecorder::to_json`]).
    pub replay_json: Option<String>,
    /// Geometries the replay does not show, and why.
    pub replay_notes: Vec<String>,
    /// Number of plans made.
    pub plans: usize,
}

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
    let row = |o: &mut String, k: &str, v: String| {
        let _ = write!(
            o,
            "<tr><th>{}</th><td>{}</td></tr>",
            xml_escape(k),
            xml_escape(&v)
        );
    };
    if !page.provenance.is_empty() {
        o.push_str("<h2>Provenance</h2><table>");
        for (k, v) in &page.provenance {
            row(&mut o, k, v.clone());
        }
        o.push_str("</table>");
    }
    o.push_str("<h2>Summary</h2><table>");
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
    o.push_str("<h2>3-D replay</h2>");
    match &page.replay_json {
        Some(json) => {
            o.push_str("<p>Drag to orbit, right-drag or shift-drag to pan, wheel to zoom. The time cursor is shared with the plots below (click a plot to move it); the states at the cursor are outlined in the graph.</p>");
            o.push_str(r#"<div id="replay"><canvas id="replay-canvas" width="1050" height="520"></canvas></div>"#);
            let _ = write!(
                o,
                "<script type=\"application/json\" id=\"replay-data\">{}</script>",
                script_safe_json(json)
            );
            for n in &page.replay_notes {
                let _ = write!(o, "<p class=\"note\">{}</p>", xml_escape(n));
            }
        }
        None => o.push_str("<p>No replay: the run had no model to draw.</p>"),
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
    let mut plots = 0;
    let x_range = Some((0.0, r.simulated_time_s.max(1e-3)));
    let mut plot = |o: &mut String, g: &PlotGroup, width: f64, height: f64| {
        plots += 1;
        let p = LinePlot {
            id: format!("plot-{plots}"),
            title: g.title.clone(),
            x_label: "time (s)".into(),
            y_label: g.y_label.clone(),
            series: g.series.clone(),
            bands: bands.clone(),
            log_y: g.log_y,
            x_range,
        };
        o.push_str(&p.to_svg(width, height));
        o.push_str(&p.legend_html());
    };
    o.push_str("<h2>Task errors per controller</h2><p>Shaded bands: one per executed segment (hover for its controller). A task's rows are split by unit: its translation rows in m, its rotation rows in rad.</p>");
    for g in &page.task_errors {
        plot(&mut o, g, 1050.0, 320.0);
    }
    o.push_str("<h2>Joint trajectories</h2><p>One plot per kinematic chain and unit.</p>");
    for g in &page.joints {
        plot(&mut o, g, 1050.0, 280.0);
    }
    o.push_str("<h2>Objects</h2>");
    o.push_str("<p>Positions beside orientations: the angle of the rotation from each object's goal orientation, and its distance to its goal position.</p>");
    let object_plots = [
        ("object positions", "position (m)", &page.objects),
        (
            "object angles to their goal orientations",
            "angle (deg)",
            &page.object_angles,
        ),
        (
            "object distances to their goal positions",
            "distance (m)",
            &page.object_distances,
        ),
    ];
    o.push_str(r#"<div class="pair">"#);
    for (title, y_label, series) in object_plots {
        if series.is_empty() {
            continue;
        }
        o.push_str("<div>");
        plot(
            &mut o,
            &PlotGroup {
                title: title.into(),
                y_label: y_label.into(),
                log_y: false,
                series: series.clone(),
            },
            525.0,
            300.0,
        );
        o.push_str("</div>");
    }
    o.push_str("</div>");
    if !page.forces.is_empty() {
        o.push_str("<h2>Grip forces</h2>");
        plot(
            &mut o,
            &PlotGroup {
                title: "grip forces".into(),
                y_label: "force (N)".into(),
                log_y: false,
                series: page.forces.clone(),
            },
            1050.0,
            240.0,
        );
    }
    o.push_str("<h2>Constraint graph and executed path</h2><p>The compiled graph on its layered layout: ellipses are grasp states, hexagons waypoint states (hover for the full name); filled: visited; red arrows: the sequence of states visited, numbered.</p>");
    match &page.graph {
        Some((layout, names)) => {
            o.push_str(&graph_path_svg(layout, names, &r.visited_states));
            let waypoints: Vec<bool> = page.states.iter().map(|s| s.1).collect();
            o.push_str("<details><summary>The states (step 0 is the start)</summary>");
            o.push_str(&state_table(names, &waypoints, &r.visited_states));
            o.push_str("</details>");
        }
        None => o.push_str(&graph_svg(&page.states, &r.visited_states, 1050.0, 620.0)),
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
            if s.t1.is_finite() {
                format!("{:.3}", s.t1)
            } else {
                "running".into()
            },
            xml_escape(&s.status)
        );
    }
    o.push_str("</table>");
    // CDATA: the script may hold `<` and `&`; the page stays well-formed XML.
    let _ = write!(o, "<script>//<![CDATA[\n{SCRIPT}\n//]]></script>");
    o.push_str("</body></html>\n");
    o
}

/// JSON made safe inside a `<script>` element of an XHTML page: `<`, `>` and `&` (only in
/// strings in JSON) written as `\u` escapes.
fn script_safe_json(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

/// The executed segments as the replay's JSON array.
pub(super) fn segments_json(segments: &[SegmentRow]) -> String {
    let mut o = String::from("[");
    for (i, s) in segments.iter().enumerate() {
        let _ = write!(
            o,
            "{}{{\"index\":{},\"t0\":{:.6},\"t1\":{},\"controller\":{},\"transition\":{},\"from\":{},\"to\":{},\"status\":{}}}",
            if i > 0 { "," } else { "" },
            s.index,
            s.t0,
            if s.t1.is_finite() {
                format!("{:.6}", s.t1)
            } else {
                "null".into()
            },
            super::replay::json_string(&s.controller),
            super::replay::json_string(&s.transition),
            super::replay::json_string(&s.from_state),
            super::replay::json_string(&s.to_state),
            super::replay::json_string(&s.status)
        );
    }
    o.push(']');
    o
}
