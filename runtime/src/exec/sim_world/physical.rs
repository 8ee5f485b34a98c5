//! The physical world's step: the dynamics ([`super::PhysicsScene`]), broken grasps, and
//! what the monitors make of the objects' motion (settled on a face, fell, tipped, disturbed)
//! and of robot-environment contact.

use super::{ObjectStatus, SimWorld, WorldEventKind};
use crate::math::Se3;

impl SimWorld {
    /// The dynamics of one step, then what the monitors make of it.
    pub(super) fn step_physics(&mut self) {
        let Some(physics) = self.physics.as_mut() else {
            return;
        };
        let mut broken = std::mem::take(&mut self.broken);
        let started = std::time::Instant::now();
        physics.step(self.q.as_mut_slice(), self.settings.dt_s, &mut broken);
        if let Some(h) = self.physics_times.as_mut() {
            h.record(started.elapsed());
        }
        for &(gi, _) in &broken {
            if self.grippers[gi].holding.is_some() {
                self.release(gi, true);
            }
        }
        self.broken = broken;
        let settings = self.settings.monitor;
        let tick = (self.t / self.settings.dt_s).round() as u64;
        if tick % settings.check_every_ticks.max(1) != 0 {
            return;
        }
        for oi in 0..self.objects.len() {
            if matches!(self.objects[oi].status, ObjectStatus::Held { .. }) {
                continue;
            }
            let x_wo = self.object_pose(oi);
            let still = self.physics.as_ref().is_some_and(|p| {
                p.object_at_rest(oi, settings.rest_speed_mps, settings.rest_rate_rad_s)
            });
            let moving = matches!(self.objects[oi].status, ObjectStatus::Moving);
            if moving {
                if self.monitors[oi].still_for(still, settings.rest_checks) {
                    self.come_to_rest(oi, &x_wo);
                }
            } else if let Some(moved_m) = self.monitors[oi].disturbance(&x_wo, &settings) {
                self.objects[oi].status = ObjectStatus::Moving;
                self.monitors[oi].left_place(&x_wo);
                let object = self.scene.objects[oi].name.clone();
                self.push(WorldEventKind::Disturbed { object, moved_m });
            }
        }
        if !self.robot_contact_reported {
            let depth_m = self
                .physics
                .as_ref()
                .map_or(0.0, |p| p.robot_environment_penetration());
            if depth_m > settings.robot_contact_depth_m {
                self.robot_contact_reported = true;
                self.push(WorldEventKind::RobotContact { depth_m });
            }
        }
    }

    /// Object `oi` stopped moving at `x_wo`: on a support, on the floor, or tipped.
    fn come_to_rest(&mut self, oi: usize, x_wo: &Se3) {
        let tolerances = self.settings.monitor.resting;
        let result = self.resting_place(oi, x_wo, &tolerances);
        let object = self.scene.objects[oi].name.clone();
        let tilt = self.monitors[oi].tilt_since_release(x_wo);
        self.monitors[oi].rested_at(*x_wo);
        match result {
            Some(s) => {
                self.objects[oi].status = ObjectStatus::Resting {
                    support: s.support,
                    face: s.face,
                };
                let support = self.scene.supports[s.support].name.clone();
                self.push(WorldEventKind::Settled {
                    object: object.clone(),
                    face: self.scene.objects[oi].face_names[s.face].clone(),
                    support,
                    drop_m: self.monitors[oi].drop_since_release(x_wo),
                });
                if let Some(tilt_rad) = tilt.filter(|&t| t > self.settings.monitor.tip_rad) {
                    self.push(WorldEventKind::Tipped { object, tilt_rad });
                }
            }
            None => {
                self.objects[oi].status = ObjectStatus::Fallen;
                self.push(WorldEventKind::Fell { object });
            }
        }
    }
}
