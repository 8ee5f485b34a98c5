//! Output writers of a run: `plan.json`, `trajectory.csv`, the MCAP log, `report.json`
//! and a self-contained `report.html`, written incrementally by [`RunRecorder`].
//!
//! Conventions: times in simulated seconds (MCAP log times in nanoseconds), SI units,
//! quaternions (x, y, z, w).

mod html_report;
mod mcap_log;
mod recorder;
mod svg_plot;
mod trajectory_csv;

pub use html_report::{inline_svg, render_report, ReportPage, SegmentRow};
pub use mcap_log::{
    McapLog, SwitchMsg, TOPIC_CONTROLLER, TOPIC_EVENTS, TOPIC_JOINTS, TOPIC_OBJECTS,
};
pub use recorder::{RecorderOptions, RunRecorder};
pub use svg_plot::{colour, graph_svg, nice_ticks, xml_escape, Band, LinePlot, Series};
pub use trajectory_csv::TrajectoryCsv;
