//! Controller generation: one stack of tasks per executable transition (loops and
//! sub-transitions), after the paper's §V.B and DESIGN §5.
//!
//! Levels, highest priority first (empty levels are left out):
//! 1. balance of every humanoid: centre of mass over the support polygon and each foot
//!    fixed, in one level;
//! 2. the grasps held along the segment (those of the transition's containing state), in
//!    one level: per object, its first holder (gripper order) keeps its pose relative to
//!    the handle; every further holder keeps its pose relative to the first holder;
//! 3. the step's own task: on the approach (pregrasp -> grasp) a visual servo of the gripper
//!    onto the handle (its relative pose measured by the camera) and the gripper closing
//!    until contact; on a release, open the gripper until the contact breaks and record the
//!    object pose in the hand, the gripper kept on the handle, then backing off from it
//!    along the planned path (relative to the handle); on a lift or lower (intersec <-> preplace) the measured pose
//!    of the carried object along its planned path, then, one level below, the motion along
//!    the support normal; nothing for the other steps;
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
