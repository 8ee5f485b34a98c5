//! Adapters wiring the execution layer to the real stack: the model's kinematics, the
//! planner over the artifact, calibration of the artifact's grippers, and [`run_artifact`].
//! "System" as everywhere in the crate: the artifact's robots, objects and environment
//! composed into one model; these are the ports on it, where the tests plug doubles.
//!
//! Conventions: those of the layers adapted (SI units, quaternions x y z w, `X_WF`).

mod calibration;
mod model_kinematics;
mod run_artifact;
mod system_planner;

pub use calibration::{apply_gripper_correction, corrected_model};
pub use model_kinematics::ModelKinematics;
pub use run_artifact::{
    initial_grasps, recorder_options, run_artifact, run_on_robot, sim_world, simulated_robot,
    start_configuration, RunOptions, WorldKind,
};
pub use system_planner::SystemPlanner;
