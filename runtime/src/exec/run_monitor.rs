//! What the executor watches on every tick besides its tasks: the wall time of the tick, the
//! balance of humanoids (foot drift, centre-of-mass margin in the support polygon) and the
//! robots' joint limits, all on the true configuration the encoders read.
//!
//! Conventions: times in µs; lengths in m; the support polygon is the convex hull of the
//! soles (rectangles of the controller's foot half-extents around each foot frame, in the
//! world's x-y plane) where the feet stood at the first tick: the feet are held fixed, their
//! drift from there is watched. Nothing allocates after the first tick.

use std::time::Duration;

use nalgebra::Vector3;

use super::{ExecutorStatistics, TickTimes};
use crate::artifact::{Artifact, TaskKind};
use crate::control::SupportPolygon;
use crate::model::{
    body_center_of_mass_from_placements, frame_placement, BodyId, Data, FrameId, Model,
};

/// Tick times in bins of 0.1 µs up to 10 ms (longer ticks counted in the last bin, the exact
/// maximum kept); also the command latencies of the ROS 2 nodes.
#[derive(Clone, Debug)]
pub struct TickHistogram {
    bins: Vec<u32>,
    count: u64,
    max_us: f64,
}

const BIN_US: f64 = 0.1;

impl TickHistogram {
    /// An empty histogram.
    #[allow(clippy::new_without_default)]
    pub fn new() -> Self {
        TickHistogram {
            bins: vec![0; 100_000],
            count: 0,
            max_us: 0.0,
        }
    }

    /// Counts one duration.
    pub fn record(&mut self, d: Duration) {
        let us = d.as_secs_f64() * 1e6;
        let bin = ((us / BIN_US) as usize).min(self.bins.len() - 1);
        self.bins[bin] += 1;
        self.count += 1;
        self.max_us = self.max_us.max(us);
    }

    fn quantile(&self, p: f64) -> f64 {
        let rank = ((p * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0u64;
        for (i, &n) in self.bins.iter().enumerate() {
            seen += u64::from(n);
            if seen >= rank {
                return (i as f64 + 0.5) * BIN_US;
            }
        }
        self.max_us
    }

    /// Median, 99th percentile and maximum (µs), once something was counted.
    pub fn times(&self) -> Option<TickTimes> {
        (self.count > 0).then(|| TickTimes {
            ticks: self.count,
            median: self.quantile(0.5),
            p99: self.quantile(0.99),
            max: self.max_us,
        })
    }
}

/// One balancing robot: its body and feet.
#[derive(Clone, Debug)]
struct Balancer {
    body: BodyId,
    feet: Vec<FrameId>,
    /// Where the feet stood at the first tick watched.
    start: Vec<Vector3<f64>>,
    /// The support polygon of the soles there (the feet are fixed: their drift is watched).
    support: Option<SupportPolygon>,
}

/// Balance and joint-limit watch over a run.
#[derive(Clone, Debug)]
pub(crate) struct RunMonitor {
    balancers: Vec<Balancer>,
    half_extents: [f64; 2],
    robot_scalars: Vec<(usize, f64, f64)>,
    corners: Vec<[f64; 2]>,
    max_foot_drift_m: f64,
    min_com_margin_m: f64,
    max_limit_violation: f64,
    pub(crate) ticks: TickHistogram,
}

impl RunMonitor {
    /// The balancing robots of `artifact` (those whose controllers regulate a centre of mass)
    /// and the scalar joints of its robots.
    pub(crate) fn new(artifact: &Artifact, model: &Model, half_extents: [f64; 2]) -> Self {
        let mut balancers: Vec<Balancer> = Vec::new();
        for task in artifact
            .controllers
            .iter()
            .flat_map(|c| c.levels.iter().flatten())
        {
            let TaskKind::CenterOfMass { robot, feet } = &task.task else {
                continue;
            };
            let Some(body) = model.body_id(robot) else {
                continue;
            };
            if balancers.iter().any(|b| b.body == body) {
                continue;
            }
            let feet: Vec<FrameId> = feet
                .iter()
                .filter_map(|f| {
                    model
                        .frame_id(f)
                        .or_else(|| model.frame_id(&format!("{robot}/{f}")))
                })
                .collect();
            balancers.push(Balancer {
                body,
                start: Vec::with_capacity(feet.len()),
                feet,
                support: None,
            });
        }
        let robots: Vec<&str> = artifact.grippers.iter().map(|g| g.robot.as_str()).collect();
        let mut robot_scalars = Vec::new();
        for j in model.joints() {
            let body = &model.body(j.body).name;
            if j.nq == 1 && j.mimic.is_none() && robots.contains(&body.as_str()) {
                let (lo, hi) = (model.lower_limits()[j.idx_q], model.upper_limits()[j.idx_q]);
                if lo.is_finite() || hi.is_finite() {
                    robot_scalars.push((j.idx_q, lo, hi));
                }
            }
        }
        let corners = Vec::with_capacity(4 * balancers.iter().map(|b| b.feet.len()).sum::<usize>());
        RunMonitor {
            balancers,
            half_extents,
            robot_scalars,
            corners,
            max_foot_drift_m: 0.0,
            min_com_margin_m: f64::INFINITY,
            max_limit_violation: 0.0,
            ticks: TickHistogram::new(),
        }
    }

    /// Watches one tick: `q` the true configuration, `data` holding the forward kinematics
    /// of a configuration whose robot coordinates are those of `q`.
    pub(crate) fn watch(&mut self, model: &Model, data: &mut Data, q: &[f64]) {
        for &(iq, lo, hi) in &self.robot_scalars {
            let v = (lo - q[iq]).max(q[iq] - hi).max(0.0);
            self.max_limit_violation = self.max_limit_violation.max(v);
        }
        let [hx, hy] = self.half_extents;
        for b in &mut self.balancers {
            if b.start.is_empty() {
                // First tick: the feet's positions and the polygon of their soles.
                self.corners.clear();
                for &f in &b.feet {
                    let x = frame_placement(model, data, f);
                    b.start.push(x.translation);
                    for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
                        let p = x.act_point(&Vector3::new(sx * hx, sy * hy, 0.0));
                        self.corners.push([p.x, p.y]);
                    }
                }
                b.support = SupportPolygon::from_points(&self.corners, 0.0);
            }
            for (&f, start) in b.feet.iter().zip(&b.start) {
                let x = frame_placement(model, data, f);
                self.max_foot_drift_m = self.max_foot_drift_m.max((x.translation - start).norm());
            }
            if let Some(polygon) = &b.support {
                let c = body_center_of_mass_from_placements(model, data, b.body);
                self.min_com_margin_m = self
                    .min_com_margin_m
                    .min(polygon.signed_distance([c.x, c.y]));
            }
        }
    }

    pub(crate) fn statistics(&self) -> ExecutorStatistics {
        let balancing = !self.balancers.is_empty();
        ExecutorStatistics {
            tick_time_us: self.ticks.times(),
            max_foot_drift_m: balancing.then_some(self.max_foot_drift_m),
            min_com_margin_m: (balancing && self.min_com_margin_m.is_finite())
                .then_some(self.min_com_margin_m),
            max_joint_limit_violation: self.max_limit_violation,
        }
    }
}
