//! Output writers of a run: `plan.json`, `trajectory.csv`, the MCAP log, `report.json`
//! and a self-contained `report.html` (with a 3-D replay, [`ReplayRecorder`]; its script
//! and style sheet are the files of `report/`), written incrementally by [`RunRecorder`];
//! and the plan as ROS 2 joint trajectories ([`joint_trajectories`]); the MCAP log's
//! channels served live to Foxglove while the run executes ([`LiveView`]).
//!
//! Conventions: times in simulated seconds (MCAP log times in nanoseconds), SI units,
//! quaternions (x, y, z, w).

mod foxglove_scene;
mod graph_path;
mod html_report;
mod joint_trajectory;
mod live;
mod mcap_log;
mod recorder;
mod replay;
pub mod ros2_cdr;
mod svg_plot;
mod trajectory_csv;

pub use foxglove_scene::{scene_update, static_frames, MAX_MESH_TRIANGLES};
pub use graph_path::{graph_path_svg, short_state_label};
pub use html_report::{render_report, PlotGroup, ReportPage, SegmentRow};
pub use joint_trajectory::{
    joint_trajectories, JointTrajectory, JointTrajectoryPoint, RosHeader, RosTime,
};
pub use live::{LiveOptions, LiveView};
pub use mcap_log::{
    McapLog, SwitchMsg, TOPIC_CONTROLLER, TOPIC_EVENTS, TOPIC_FRAMES, TOPIC_JOINTS, TOPIC_SCENE,
    TOPIC_TF, TOPIC_TF_STATIC, WORLD_FRAME,
};
pub use recorder::{RecorderOptions, RunRecorder};
pub use replay::{BodyRole, ReplayRecorder, REPLAY_PERIOD_S};
pub use svg_plot::{colour, graph_svg, nice_ticks, xml_escape, Band, LinePlot, Series};
pub use trajectory_csv::TrajectoryCsv;
