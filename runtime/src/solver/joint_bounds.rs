//! [`JointBounds`]: the bounded coordinates of a model's configuration, saturation (clamping)
//! and the rows that hold a saturated coordinate on its bound during a Newton step.
//!
//! Conventions: a bounded coordinate is a scalar joint coordinate, or a translation
//! coordinate (world x, y, z of a free-flyer, x, y of a planar joint) with at least one
//! finite bound among the model's position limits. Rotation coordinates (quaternions,
//! (cos, sin)) are never clamped, only renormalised. The *row* of a coordinate is the
//! derivative of that coordinate along `q ⊕ v` at `v = 0` (1 × nv): `e_k` for a scalar joint;
//! for a free-flyer `q = (p, quat)`, `p ⊕ v ≈ p + R v_linear`, so row k of `R` on the linear
//! velocity columns; for a planar joint row k of its 2-D rotation on `(vx, vy)`.

use crate::math::rotation_from_quaternion_xyzw;
use crate::model::Model;

#[derive(Clone, Copy, Debug)]
enum Kind {
    Scalar,
    /// Translation coordinate `k` of a free-flyer whose q starts at `iq0`.
    FreeFlyer {
        k: usize,
        iq0: usize,
    },
    /// Translation coordinate `k` of a planar joint whose q starts at `iq0`.
    Planar {
        k: usize,
        iq0: usize,
    },
}

#[derive(Clone, Copy, Debug)]
struct Coordinate {
    iq: usize,
    iv: usize,
    kind: Kind,
}

/// The bounded coordinates of a model and which of them sit on a bound.
#[derive(Clone, Debug)]
pub(crate) struct JointBounds {
    coordinates: Vec<Coordinate>,
    /// -1: on its lower bound, +1: on its upper bound, 0: inside.
    side: Vec<i8>,
}

impl JointBounds {
    pub(crate) fn new(model: &Model) -> JointBounds {
        let (lo, hi) = (model.lower_limits(), model.upper_limits());
        let mut coordinates = Vec::new();
        for j in model.joints() {
            if j.nq == 0 {
                continue;
            }
            let (n, make): (usize, fn(usize, usize) -> Kind) = match j.nq {
                1 => (1, |_, _| Kind::Scalar),
                4 => (2, |k, iq0| Kind::Planar { k, iq0 }),
                7 => (3, |k, iq0| Kind::FreeFlyer { k, iq0 }),
                _ => (0, |_, _| Kind::Scalar),
            };
            for k in 0..n {
                let iq = j.idx_q + k;
                if lo[iq].is_finite() || hi[iq].is_finite() {
                    coordinates.push(Coordinate {
                        iq,
                        iv: j.idx_v + k,
                        kind: make(k, j.idx_q),
                    });
                }
            }
        }
        let side = vec![0; coordinates.len()];
        JointBounds { coordinates, side }
    }

    /// The velocity coordinate of bounded coordinate `i` (its first one for a free-flyer's or
    /// a planar joint's translation: the joint's linear velocity column `k`).
    pub(crate) fn velocity_index(&self, i: usize) -> usize {
        self.coordinates[i].iv
    }

    /// Whether bounded coordinate `i` is a scalar joint's (its row is a unit row).
    pub(crate) fn is_scalar(&self, i: usize) -> bool {
        matches!(self.coordinates[i].kind, Kind::Scalar)
    }

    /// The configuration coordinate of bounded coordinate `i`.
    pub(crate) fn position_index(&self, i: usize) -> usize {
        self.coordinates[i].iq
    }

    /// Number of bounded coordinates.
    pub(crate) fn len(&self) -> usize {
        self.coordinates.len()
    }

    /// Clamps `q` to the bounds, renormalises rotations, and records which coordinates sit
    /// on a bound.
    pub(crate) fn saturate(&mut self, model: &Model, q: &mut [f64]) {
        let (lo, hi) = (model.lower_limits(), model.upper_limits());
        for (c, side) in self.coordinates.iter().zip(self.side.iter_mut()) {
            let i = c.iq;
            *side = 0;
            if q[i] <= lo[i] {
                q[i] = lo[i];
                *side = -1;
            } else if q[i] >= hi[i] {
                q[i] = hi[i];
                *side = 1;
            }
        }
        for j in model.joints() {
            if j.nq > 1 {
                j.kind.space().normalize(&mut q[j.idx_q..j.idx_q + j.nq]);
            }
        }
    }

    /// Forgets the saturation state (nothing on a bound).
    pub(crate) fn clear(&mut self) {
        self.side.fill(0);
    }

    /// Writes into `row` (nv, zeroed first) the derivative of coordinate `i` along `q ⊕ v`.
    pub(crate) fn row(&self, i: usize, q: &[f64], row: &mut [f64]) {
        row.fill(0.0);
        let c = &self.coordinates[i];
        match c.kind {
            Kind::Scalar => row[c.iv] = 1.0,
            Kind::FreeFlyer { k, iq0 } => {
                let r =
                    rotation_from_quaternion_xyzw([q[iq0 + 3], q[iq0 + 4], q[iq0 + 5], q[iq0 + 6]]);
                let v0 = c.iv - k;
                for l in 0..3 {
                    row[v0 + l] = r[(k, l)];
                }
            }
            Kind::Planar { k, iq0 } => {
                let n = q[iq0 + 2].hypot(q[iq0 + 3]);
                let (co, si) = if n > 0.0 {
                    (q[iq0 + 2] / n, q[iq0 + 3] / n)
                } else {
                    (1.0, 0.0)
                };
                let v0 = c.iv - k;
                let r = [[co, -si], [si, co]];
                row[v0] = r[k][0];
                row[v0 + 1] = r[k][1];
            }
        }
    }

    /// Whether coordinate `i` is on a bound and moving along `rate` (its derivative along the
    /// step) would push it further out.
    pub(crate) fn pushes_out(&self, i: usize, rate: f64) -> bool {
        (self.side[i] < 0 && rate < 0.0) || (self.side[i] > 0 && rate > 0.0)
    }
}
