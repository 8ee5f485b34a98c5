//! [`ControllerSettings`]: gains (1/s), thresholds, forces (N), speeds and time-outs (s) of
//! the generated tasks.

/// Numeric parameters of the generated tasks.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSettings {
    /// Gain of the balance tasks (1/s).
    pub balance_gain: f64,
    /// Gain of the held-grasp relative-pose tasks (1/s).
    pub grasp_gain: f64,
    /// Gain of the measured tasks: the approach servo and the carried object's pose (1/s).
    pub servo_gain: f64,
    /// Error norm under which a measured task is done (m / rad; the measurement is filtered,
    /// its noise sets this floor).
    pub servo_threshold: f64,
    /// Gain of the gripper close/open tasks (1/s).
    pub gripper_gain: f64,
    /// Gain of the lift/lower tasks along the support normal (1/s).
    pub contact_normal_gain: f64,
    /// Gain of the posture task (1/s).
    pub posture_gain: f64,
    /// Error norm under which a path-tracking task is done (m / rad).
    pub error_threshold: f64,
    /// Contact force that ends a gripper closing (N).
    pub contact_force_n: f64,
    /// Force under which the contact counts as broken when opening (N).
    pub release_force_n: f64,
    /// Finger joint speed when closing or opening (m/s or rad/s).
    pub gripper_speed: f64,
    /// Time-out of every ending condition (s).
    pub timeout_s: f64,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        ControllerSettings {
            balance_gain: 10.0,
            grasp_gain: 5.0,
            servo_gain: 10.0,
            servo_threshold: 3e-3,
            gripper_gain: 2.0,
            contact_normal_gain: 5.0,
            posture_gain: 1.0,
            error_threshold: 1e-3,
            contact_force_n: 5.0,
            release_force_n: 0.5,
            gripper_speed: 0.5,
            timeout_s: 10.0,
        }
    }
}
