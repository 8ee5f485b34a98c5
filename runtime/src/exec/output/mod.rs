//! Output writers of a run: `plan.json`, `trajectory.csv`, the MCAP log, `report.json`
//! and a self-contained `report.html` (with a 3-D replay, [`ReplayRecorder`]; its script
//! and style sheet are the files of `report/`), written incrementally by [`RunRecorder`].
//!
//! Conventions: times in simulated seconds (MCAP log times in nanoseconds), SI units,
//! quaternions (x, y, z, w).

mod graph_path;
mod html_report;
mod mcap_log;
mod recorder;
mod replay;
mod svg_plot;
mod trajectory_csv;

pub use graph_path::{graph_path_svg, short_state_label};
pub use html_report::{render_report, PlotGroup, ReportPage, SegmentRow};
pub use mcap_log::{
    McapLog, SwitchMsg, TOPIC_CONTROLLER, TOPIC_EVENTS, TOPIC_JOINTS, TOPIC_OBJECTS,
};
pub use recorder::{RecorderOptions, RunRecorder};
pub use replay::{BodyRole, ReplayRecorder, REPLAY_PERIOD_S};
pub use svg_plot::{colour, graph_svg, nice_ticks, xml_escape, Band, LinePlot, Series};
pub use trajectory_csv::TrajectoryCsv;
