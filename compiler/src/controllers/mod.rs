//! Controller generation: one stack of tasks per executable transition (loops and
//! sub-transitions), after the paper's §V.B and DESIGN §5.
//!
//! Levels, highest priority first (empty levels are left out):
//! 1. balance of every humanoid: centre of mass over the support polygon and each foot
//!    fixed, in one level;
//! 2. the grasps held along the segment (those of the transition's containing state), in
//!    one level: per object, its first holder (gripper order) keeps its pose relative to
//!    the handle; every further holder keeps its pose relative to the first holder;
//! 3. the step's own task: close the gripper until contact (pregrasp -> grasp), open it
//!    until the contact breaks and record the object pose in the hand (release), move along
//!    the support normal (intersec <-> preplace); nothing for the other steps;
//! 4. posture: track the planned configuration.
//!
//! Stacks are stored compactly ([`TaskSpec`] ids in shared pools); [`ControllerSettings`]
//! supplies gains, thresholds and time-outs when the artifact is written.

mod generate;
mod settings;
mod task;

pub use generate::{generate_controllers, Controller, ControllerSet};
pub use settings::ControllerSettings;
pub use task::TaskSpec;
