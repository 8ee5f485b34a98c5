//! [`ObjectMonitor`]: what the physical world's dynamics did to an object, in the terms the
//! supervisor reacts to: it came to rest (on a support face, or not: fell), it tipped over
//! after leaving the hand, or a resting object was disturbed by an unplanned contact.
//!
//! Conventions: poses `X_WO` of the object root frame; world z is up; the tilt between two
//! poses is the angle between the world's up direction seen in the object frame at each
//! (yaw about the vertical does not count); SI units.

use nalgebra::Vector3;

use super::RestingTolerances;
use crate::math::Se3;

/// Thresholds of the monitor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorSettings {
    /// Ticks between two checks (the checks read velocities and poses; 10: every 10 ms).
    pub check_every_ticks: u64,
    /// Speed under which an object is still (m/s).
    pub rest_speed_mps: f64,
    /// Rotation rate under which an object is still (rad/s).
    pub rest_rate_rad_s: f64,
    /// Consecutive still checks after which a moving object is at rest.
    pub rest_checks: u32,
    /// Displacement of a resting object that counts as a disturbance (m).
    pub disturbance_m: f64,
    /// Rotation of a resting object that counts as a disturbance (rad).
    pub disturbance_rad: f64,
    /// Tilt between release and rest beyond which a released object tipped over (rad).
    pub tip_rad: f64,
    /// Penetration of a robot link into the environment that is a failure (m).
    pub robot_contact_depth_m: f64,
    /// How a resting object must lie on a support face to be on it.
    pub resting: RestingTolerances,
}

impl Default for MonitorSettings {
    fn default() -> Self {
        MonitorSettings {
            check_every_ticks: 10,
            rest_speed_mps: 0.005,
            rest_rate_rad_s: 0.05,
            rest_checks: 10,
            disturbance_m: 0.01,
            disturbance_rad: 0.1,
            tip_rad: 0.5,
            robot_contact_depth_m: 0.01,
            resting: RestingTolerances {
                max_drop_m: 0.005,
                max_penetration_m: 0.005,
                max_tilt_rad: 0.1,
            },
        }
    }
}

/// The monitor of one object.
#[derive(Clone, Debug, Default)]
pub struct ObjectMonitor {
    /// Where it came to rest last.
    rest: Option<Se3>,
    /// Where it left the hand.
    release: Option<Se3>,
    /// Consecutive still checks while moving.
    still: u32,
}

impl ObjectMonitor {
    /// It is at rest at `x_wo`.
    pub fn rested_at(&mut self, x_wo: Se3) {
        self.rest = Some(x_wo);
        self.still = 0;
    }

    /// It left the hand (released, slipped) or its resting place (disturbed) at `x_wo`.
    pub fn left_place(&mut self, x_wo: &Se3) {
        self.release = Some(*x_wo);
        self.rest = None;
        self.still = 0;
    }

    /// Counts a check of a moving object; true when it has been `still` for `checks`
    /// checks in a row.
    pub fn still_for(&mut self, still: bool, checks: u32) -> bool {
        self.still = if still { self.still + 1 } else { 0 };
        self.still >= checks
    }

    /// How far a resting object at `x_wo` moved from its resting place, when beyond the
    /// disturbance thresholds.
    pub fn disturbance(&self, x_wo: &Se3, settings: &MonitorSettings) -> Option<f64> {
        let rest = self.rest?;
        let moved = (x_wo.translation - rest.translation).norm();
        let turned = angle_between(x_wo, &rest);
        (moved > settings.disturbance_m || turned > settings.disturbance_rad).then_some(moved)
    }

    /// The tilt between the release pose and `x_wo`, when it left a hand.
    pub fn tilt_since_release(&self, x_wo: &Se3) -> Option<f64> {
        self.release.map(|r| tilt_between(&r, x_wo))
    }

    /// The height it fell since it left the hand or its place (m, 0 when unknown).
    pub fn drop_since_release(&self, x_wo: &Se3) -> f64 {
        self.release
            .map_or(0.0, |r| r.translation.z - x_wo.translation.z)
    }
}

/// The angle of the rotation between two poses (rad).
fn angle_between(a: &Se3, b: &Se3) -> f64 {
    let r = a.rotation.transpose() * b.rotation;
    ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}

/// The angle between the world's up direction seen in the frames of `a` and `b` (rad).
fn tilt_between(a: &Se3, b: &Se3) -> f64 {
    let z = Vector3::z();
    let ua = a.rotation.transpose() * z;
    let ub = b.rotation.transpose() * z;
    ua.dot(&ub).clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::exp3;

    #[test]
    fn yaw_is_no_tilt_and_a_quarter_turn_over_is() {
        let a = Se3::identity();
        let yawed = Se3::new(exp3(&Vector3::new(0.0, 0.0, 1.0)), Vector3::zeros());
        let rolled = Se3::new(
            exp3(&Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0)),
            Vector3::zeros(),
        );
        assert!(tilt_between(&a, &yawed) < 1e-12);
        assert!((tilt_between(&a, &rolled) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn a_still_object_is_at_rest_after_the_given_checks_and_motion_resets_the_count() {
        let mut m = ObjectMonitor::default();
        assert!(!m.still_for(true, 3));
        assert!(!m.still_for(true, 3));
        assert!(!m.still_for(false, 3));
        assert!(!m.still_for(true, 3));
        assert!(!m.still_for(true, 3));
        assert!(m.still_for(true, 3));
    }

    #[test]
    fn a_resting_object_moved_beyond_the_threshold_is_disturbed() {
        let settings = MonitorSettings::default();
        let mut m = ObjectMonitor::default();
        m.rested_at(Se3::identity());
        let near = Se3::from_translation(Vector3::new(0.004, 0.0, 0.0));
        let far = Se3::from_translation(Vector3::new(0.03, 0.0, 0.0));
        assert_eq!(m.disturbance(&near, &settings), None);
        assert!((m.disturbance(&far, &settings).unwrap() - 0.03).abs() < 1e-12);
    }
}
