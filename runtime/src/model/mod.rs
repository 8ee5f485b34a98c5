//! Robot models: an immutable `Model` built from URDF and a scratch `Data`.
//!
//! Conventions: frames and joints of the composed system are named `<owner>/<name>`, where
//! the owner is the robot, object or environment body name of the task.

mod system;

pub use system::{BodyDescription, ExtraFrame, RootJoint, SystemDescription, UrdfSource};
