//! [`MarkerSensor`]: simulated fiducial-marker (AprilTag) pose measurements and joint
//! encoders, and [`Measurements`], one snapshot of them.
//!
//! Marker model: a measured pose is the true pose with a constant bias added to its
//! translation (the camera's extrinsic error: the same for every marker), Gaussian noise on
//! the translation (σ in m) and on the rotation (a rotation vector of σ_rot rad per axis,
//! applied in the marker frame). Markers are stuck on every object, every estimated
//! fixture (table) and every gripper (the end-effector markers of the paper §VI.E).
//! Encoders read the true joint values plus Gaussian noise. Every draw comes from a seeded
//! ChaCha8 generator. Conventions: SI units, poses `X_WF`.

use nalgebra::{DVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::sim_world::random_unit;
use super::{FaultSet, SimWorld};
use crate::math::{exp3, Se3};

/// Noise model of the sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorSettings {
    /// Marker translation noise σ (m).
    pub marker_sigma_m: f64,
    /// Marker rotation noise σ per axis (rad).
    pub marker_sigma_rad: f64,
    /// Norm of the constant marker translation bias (m), seeded direction.
    pub marker_bias_m: f64,
    /// Encoder noise σ (rad or m).
    pub encoder_sigma: f64,
    /// Camera frames averaged by one measurement.
    pub frames: usize,
    /// Rate of the camera frames the controllers receive while they execute (Hz).
    pub camera_rate_hz: f64,
}

impl Default for SensorSettings {
    fn default() -> Self {
        SensorSettings {
            marker_sigma_m: 0.002,
            marker_sigma_rad: 0.01,
            marker_bias_m: 0.0,
            encoder_sigma: 1e-4,
            frames: 10,
            camera_rate_hz: 30.0,
        }
    }
}

impl SensorSettings {
    /// The defaults overridden by the `noise:` and `bias:` faults.
    pub fn with_faults(faults: &FaultSet) -> SensorSettings {
        let mut s = SensorSettings::default();
        if let Some(sigma) = faults.noise_m() {
            s.marker_sigma_m = sigma;
            s.marker_sigma_rad = sigma / 0.1;
        }
        s.marker_bias_m = faults.bias_m();
        s
    }
}

/// One snapshot of every sensor.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurements {
    /// Simulated time of the snapshot (s).
    pub t_s: f64,
    /// Encoders: the whole configuration vector, where only the robots' joints are
    /// meaningful (objects and fixtures hold the true values' layout but are overwritten by
    /// the estimator).
    pub encoders: DVector<f64>,
    /// Measured object poses, scene order.
    pub objects: Vec<Se3>,
    /// Measured fixture poses, scene order.
    pub fixtures: Vec<Se3>,
    /// Measured gripper poses (end-effector markers), scene order.
    pub grippers: Vec<Se3>,
    /// Gripper closures read from the finger encoders, scene order.
    pub closures: Vec<f64>,
    /// Grip forces (N), scene order.
    pub forces: Vec<f64>,
}

/// One camera frame: a single (unaveraged) reading of every marker, what a servo filters.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CameraFrame {
    /// Simulated time of the frame (s).
    pub t_s: f64,
    /// Object markers, scene order.
    pub objects: Vec<Se3>,
    /// Fixture markers, scene order.
    pub fixtures: Vec<Se3>,
    /// End-effector markers, scene gripper order.
    pub grippers: Vec<Se3>,
    /// The configuration whose robot coordinates held when the markers were read, when the
    /// frame reaches the controller later than that (a tracker's message over a middleware,
    /// while the arm moves on); empty: the present one.
    pub q_at_frame: Vec<f64>,
}

/// The simulated sensors.
#[derive(Clone, Debug)]
pub struct MarkerSensor {
    settings: SensorSettings,
    bias: Vector3<f64>,
    rng: ChaCha8Rng,
}

impl MarkerSensor {
    /// Sensors with noise model `settings`, draws seeded by `seed`.
    pub fn new(settings: SensorSettings, seed: u64) -> MarkerSensor {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5e45_0125);
        let bias = random_unit(&mut rng) * settings.marker_bias_m;
        MarkerSensor {
            settings,
            bias,
            rng,
        }
    }

    /// The noise model.
    pub fn settings(&self) -> &SensorSettings {
        &self.settings
    }

    /// The constant marker bias (m).
    pub fn bias(&self) -> Vector3<f64> {
        self.bias
    }

    /// One noisy reading of a marker at true pose `x`.
    pub fn read_marker(&mut self, x: &Se3) -> Se3 {
        let s = self.settings;
        let dt = Vector3::new(
            gaussian(&mut self.rng),
            gaussian(&mut self.rng),
            gaussian(&mut self.rng),
        ) * s.marker_sigma_m;
        let dr = Vector3::new(
            gaussian(&mut self.rng),
            gaussian(&mut self.rng),
            gaussian(&mut self.rng),
        ) * s.marker_sigma_rad;
        Se3::new(x.rotation * exp3(&dr), x.translation + self.bias + dt)
    }

    /// A measurement averaging `frames` readings of a marker at true pose `x`.
    pub fn measure_marker(&mut self, x: &Se3) -> Se3 {
        let n = self.settings.frames.max(1);
        let mut readings = [Se3::identity(); 64];
        let n = n.min(readings.len());
        for r in readings.iter_mut().take(n) {
            *r = self.read_marker(x);
        }
        average_poses(&readings[..n])
    }

    /// Writes one camera frame of `world` into `frame` (resized once to the scene; no
    /// allocation after the first frame).
    pub fn camera_frame(&mut self, world: &mut SimWorld, frame: &mut CameraFrame) {
        let scene = world.scene();
        let (no, nf, ng) = (
            scene.objects.len(),
            scene.fixtures.len(),
            scene.grippers.len(),
        );
        frame.t_s = world.time();
        frame.q_at_frame.clear();
        frame.objects.resize(no, Se3::identity());
        frame.fixtures.resize(nf, Se3::identity());
        frame.grippers.resize(ng, Se3::identity());
        for i in 0..no {
            let x = world.object_pose(i);
            frame.objects[i] = self.read_marker(&x);
        }
        for i in 0..nf {
            let x = world.fixture_pose(i);
            frame.fixtures[i] = self.read_marker(&x);
        }
        for i in 0..ng {
            let x = world.gripper_pose(i);
            frame.grippers[i] = self.read_marker(&x);
        }
    }

    /// Reads every sensor of `world`.
    pub fn measure(&mut self, world: &mut SimWorld) -> Measurements {
        let mut encoders = world.q().clone();
        let layout = world.kinematics().layout().clone();
        for slot in layout.slots() {
            if slot.space == crate::math::JointSpace::Scalar {
                encoders[slot.idx_q] += gaussian(&mut self.rng) * self.settings.encoder_sigma;
            }
        }
        let objects = (0..world.scene().objects.len())
            .map(|i| {
                let x = world.object_pose(i);
                self.measure_marker(&x)
            })
            .collect();
        let fixtures = (0..world.scene().fixtures.len())
            .map(|i| {
                let x = world.fixture_pose(i);
                self.measure_marker(&x)
            })
            .collect();
        let grippers = (0..world.scene().grippers.len())
            .map(|i| {
                let x = world.gripper_pose(i);
                self.measure_marker(&x)
            })
            .collect();
        let closures = (0..world.scene().grippers.len())
            .map(|i| world.gripper_closure(i))
            .collect();
        let forces = (0..world.scene().grippers.len())
            .map(|i| world.gripper_force(i))
            .collect();
        Measurements {
            t_s: world.time(),
            encoders,
            objects,
            fixtures,
            grippers,
            closures,
            forces,
        }
    }
}

/// The mean of nearby poses: mean translation, and the normalised mean of the quaternions
/// (signs aligned with the first), which is the rotation mean to second order.
pub fn average_poses(poses: &[Se3]) -> Se3 {
    let Some(first) = poses.first() else {
        return Se3::identity();
    };
    let q0 = first.quaternion_xyzw();
    let mut q = [0.0; 4];
    let mut t = Vector3::zeros();
    for p in poses {
        let qi = p.quaternion_xyzw();
        let sign = if (0..4).map(|k| qi[k] * q0[k]).sum::<f64>() < 0.0 {
            -1.0
        } else {
            1.0
        };
        for k in 0..4 {
            q[k] += sign * qi[k];
        }
        t += p.translation;
    }
    Se3::from_quaternion_xyzw(q, t / poses.len() as f64)
}

/// A standard normal draw (Box-Muller).
pub(crate) fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}
