//! [`ConfigLayout`]: the configuration space of the whole system as a product of joint
//! spaces, with the group operations the simulation and the reference sampling need.
//!
//! Conventions: `q` has `nq` coordinates (free-flyers as x y z qx qy qz qw), `v` has `nv`
//! tangent coordinates (free-flyers as linear then angular velocity in the joint frame,
//! as [`crate::math::JointSpace`] defines them). `integrate(q, v)` is `q ⊕ v`,
//! `difference(q0, q1)` is `q1 ⊖ q0`. None of the operations allocates.

use crate::math::JointSpace;

/// One joint's slot in `q` and `v`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JointSlot {
    /// Its space.
    pub space: JointSpace,
    /// First coordinate in `q`.
    pub idx_q: usize,
    /// First coordinate in `v`.
    pub idx_v: usize,
}

/// The product configuration space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConfigLayout {
    slots: Vec<JointSlot>,
    nq: usize,
    nv: usize,
}

impl ConfigLayout {
    /// The product of `spaces`, in order.
    pub fn new(spaces: &[JointSpace]) -> ConfigLayout {
        let mut slots = Vec::with_capacity(spaces.len());
        let (mut nq, mut nv) = (0, 0);
        for &space in spaces {
            slots.push(JointSlot {
                space,
                idx_q: nq,
                idx_v: nv,
            });
            nq += space.nq();
            nv += space.nv();
        }
        ConfigLayout { slots, nq, nv }
    }

    /// The configuration space of `model`: its joints in order, mimic joints left out (a
    /// mimic joint has no coordinates of its own: its value follows its leader's).
    pub fn of_model(model: &crate::model::Model) -> ConfigLayout {
        let spaces: Vec<JointSpace> = model
            .joints()
            .iter()
            .filter(|j| j.mimic.is_none())
            .map(|j| j.kind.space())
            .collect();
        ConfigLayout::new(&spaces)
    }

    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of velocity coordinates.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// The joints' slots.
    pub fn slots(&self) -> &[JointSlot] {
        &self.slots
    }

    /// The slot whose configuration starts at `idx_q`, if any.
    pub fn slot_at_q(&self, idx_q: usize) -> Option<&JointSlot> {
        self.slots.iter().find(|s| s.idx_q == idx_q)
    }

    /// `out = q ⊕ v` (`v` in tangent coordinates, already multiplied by the time step).
    pub fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        for s in &self.slots {
            let (nq, nv) = (s.space.nq(), s.space.nv());
            s.space.integrate(
                &q[s.idx_q..s.idx_q + nq],
                &v[s.idx_v..s.idx_v + nv],
                &mut out[s.idx_q..s.idx_q + nq],
            );
        }
    }

    /// `out = q1 ⊖ q0`, the tangent vector taking `q0` to `q1`.
    pub fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        for s in &self.slots {
            let (nq, nv) = (s.space.nq(), s.space.nv());
            s.space.difference(
                &q0[s.idx_q..s.idx_q + nq],
                &q1[s.idx_q..s.idx_q + nq],
                &mut out[s.idx_v..s.idx_v + nv],
            );
        }
    }

    /// `out = q0 ⊕ t (q1 ⊖ q0)`, geodesic interpolation, `t` in [0, 1].
    pub fn interpolate(&self, q0: &[f64], q1: &[f64], t: f64, out: &mut [f64]) {
        for s in &self.slots {
            let nq = s.space.nq();
            s.space.interpolate(
                &q0[s.idx_q..s.idx_q + nq],
                &q1[s.idx_q..s.idx_q + nq],
                t,
                &mut out[s.idx_q..s.idx_q + nq],
            );
        }
    }

    /// Re-normalises the quaternions (and planar unit complex numbers) of `q`.
    pub fn normalize(&self, q: &mut [f64]) {
        for s in &self.slots {
            let nq = s.space.nq();
            s.space.normalize(&mut q[s.idx_q..s.idx_q + nq]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrate_then_difference_recovers_the_velocity() {
        let layout = ConfigLayout::new(&[JointSpace::Scalar, JointSpace::FreeFlyer]);
        assert_eq!((layout.nq(), layout.nv()), (8, 7));
        let q0 = [0.3, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0];
        let v = [0.1, 0.01, -0.02, 0.03, 0.2, -0.1, 0.05];
        let mut q1 = [0.0; 8];
        layout.integrate(&q0, &v, &mut q1);
        let mut back = [0.0; 7];
        layout.difference(&q0, &q1, &mut back);
        for i in 0..7 {
            assert!(
                (back[i] - v[i]).abs() < 1e-12,
                "{i}: {} vs {}",
                back[i],
                v[i]
            );
        }
        let mut mid = [0.0; 8];
        layout.interpolate(&q0, &q1, 0.5, &mut mid);
        let mut half = [0.0; 7];
        layout.difference(&q0, &mid, &mut half);
        for i in 0..7 {
            assert!((half[i] - 0.5 * v[i]).abs() < 1e-12);
        }
    }
}
