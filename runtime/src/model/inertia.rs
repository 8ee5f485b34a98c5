//! [`Inertia`]: mass, centre of mass and rotational inertia of a rigid body.
//!
//! Conventions: kg, m, kg·m². The centre of mass and the inertia axes are expressed in the
//! frame the inertia is attached to (a joint frame in a [`super::Model`]); the rotational
//! inertia is taken about the centre of mass.

use nalgebra::{Matrix3, Vector3};

use crate::math::Se3;

/// Mass properties of a rigid body, in the frame it is attached to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m), in the attachment frame.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass (kg·m²), attachment-frame axes.
    pub rotational: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia::zero()
    }
}

impl Inertia {
    /// No mass.
    pub fn zero() -> Inertia {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// The same body seen from a frame A, when `self` is given in frame B and `x_ab` = `X_AB`.
    pub fn transformed(&self, x_ab: &Se3) -> Inertia {
        Inertia {
            mass: self.mass,
            com: x_ab.act_point(&self.com),
            rotational: x_ab.rotation * self.rotational * x_ab.rotation.transpose(),
        }
    }

    /// The inertia of the union of two bodies given in the same frame (parallel-axis theorem).
    pub fn merged(&self, other: &Inertia) -> Inertia {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Inertia::zero();
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |i: &Inertia| {
            let d = i.com - com;
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * i.mass
        };
        Inertia {
            mass,
            com,
            rotational: self.rotational + shift(self) + other.rotational + shift(other),
        }
    }
}
