//! [`StackProblem`]: the data of one tick of a hierarchical controller — for each priority
//! level a Jacobian and a desired task velocity, and box bounds on the joint velocity.
//!
//! Conventions: level 0 has the highest priority. A level's Jacobian maps the velocity
//! `q̇ ∈ R^nv` (the tangent space of the configuration space, free-flyer velocities first in
//! the model's order) to the level's task velocity; its desired velocity is
//! `ė* = −λ e + feed-forward`, in the task's units per second. Bounds are in the units of `q̇`
//! (m/s, rad/s); an unbounded coordinate has `±∞`.

use nalgebra::{DMatrix, DVector};

use super::ControlError;

/// One priority level: `J q̇ = ė*` in the least-squares sense, in what the levels above leave.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskLevel {
    /// Jacobian, `dim × nv`.
    pub jacobian: DMatrix<f64>,
    /// Desired task velocity `ė*`, `dim`.
    pub desired: DVector<f64>,
}

impl TaskLevel {
    /// A zero level of `dim` rows for a system of `nv` velocity coordinates.
    pub fn zeros(dim: usize, nv: usize) -> Self {
        TaskLevel {
            jacobian: DMatrix::zeros(dim, nv),
            desired: DVector::zeros(dim),
        }
    }

    /// Number of rows of the level.
    pub fn dim(&self) -> usize {
        self.jacobian.nrows()
    }
}

/// Box bounds `lower ≤ q̇ ≤ upper` on the velocity, the highest priority of all (they are
/// honoured even against the first level).
#[derive(Clone, Debug, PartialEq)]
pub struct VelocityBounds {
    /// Lower bounds (units/s), `nv`; `-∞` when unbounded.
    pub lower: DVector<f64>,
    /// Upper bounds (units/s), `nv`; `+∞` when unbounded.
    pub upper: DVector<f64>,
}

impl VelocityBounds {
    /// No bounds on any of the `nv` coordinates.
    pub fn unbounded(nv: usize) -> Self {
        VelocityBounds {
            lower: DVector::from_element(nv, f64::NEG_INFINITY),
            upper: DVector::from_element(nv, f64::INFINITY),
        }
    }

    /// Removes every bound, without allocating.
    pub fn clear(&mut self) {
        self.lower.fill(f64::NEG_INFINITY);
        self.upper.fill(f64::INFINITY);
    }

    /// Sets the bounds of velocity coordinate `index` from its position limits:
    /// `q̇ ∈ [k (q_min − q) / dt, k (q_max − q) / dt] ∩ [−v_max, v_max]`, where `k ∈ (0, 1]`
    /// is the fraction of the remaining distance that may be covered in one step.
    ///
    /// When `q` is already outside its limits the interval would not contain zero: the bound
    /// on the side of the violation is kept (it pushes back inside), and if the two intervals
    /// do not meet, the velocity-limit side wins, so the interval is never empty.
    #[allow(clippy::too_many_arguments)]
    pub fn set_from_position_limits(
        &mut self,
        index: usize,
        q: f64,
        q_min: f64,
        q_max: f64,
        v_max: f64,
        dt: f64,
        k: f64,
    ) {
        let mut lo = k * (q_min - q) / dt;
        let mut hi = k * (q_max - q) / dt;
        let v = v_max.abs();
        lo = lo.max(-v);
        hi = hi.min(v);
        if lo > hi {
            // q is so far outside its limits that one step at v_max cannot bring it back.
            if q < q_min {
                lo = v;
                hi = v;
            } else {
                lo = -v;
                hi = -v;
            }
        }
        self.lower[index] = lo;
        self.upper[index] = hi;
    }

    /// Checks that both vectors have length `nv`.
    pub fn validate_len(&self, nv: usize) -> Result<(), ControlError> {
        for (what, v) in [("lower bound", &self.lower), ("upper bound", &self.upper)] {
            if v.len() != nv {
                return Err(ControlError::VectorSize {
                    what,
                    found: v.len(),
                    expected: nv,
                });
            }
        }
        Ok(())
    }

    /// Checks lengths and that every interval is a non-empty interval of numbers.
    pub fn validate(&self, nv: usize) -> Result<(), ControlError> {
        self.validate_len(nv)?;
        for index in 0..nv {
            let (lo, hi) = (self.lower[index], self.upper[index]);
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(ControlError::InvalidBounds {
                    index,
                    lower_per_s: lo,
                    upper_per_s: hi,
                });
            }
        }
        Ok(())
    }
}

/// The whole problem of one tick: levels by decreasing priority and velocity bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct StackProblem {
    /// Levels, highest priority first.
    pub levels: Vec<TaskLevel>,
    /// Velocity bounds (highest priority of all).
    pub bounds: VelocityBounds,
}

impl StackProblem {
    /// A zero problem with the given level dimensions for `nv` velocity coordinates, without
    /// bounds. All storage is allocated here; filling it later does not allocate.
    pub fn new(level_dims: &[usize], nv: usize) -> Self {
        StackProblem {
            levels: level_dims
                .iter()
                .map(|&d| TaskLevel::zeros(d, nv))
                .collect(),
            bounds: VelocityBounds::unbounded(nv),
        }
    }

    /// Checks every size against `dims` and `nv`, and that all entries are finite.
    pub fn validate(&self, dims: &[usize], nv: usize) -> Result<(), ControlError> {
        if self.levels.len() != dims.len() {
            return Err(ControlError::LevelCount {
                found: self.levels.len(),
                expected: dims.len(),
            });
        }
        for (level, (l, &d)) in self.levels.iter().zip(dims).enumerate() {
            if l.jacobian.nrows() != d || l.jacobian.ncols() != nv {
                return Err(ControlError::JacobianSize {
                    level,
                    rows: l.jacobian.nrows(),
                    cols: l.jacobian.ncols(),
                    expected_rows: d,
                    expected_cols: nv,
                });
            }
            if l.desired.len() != d {
                return Err(ControlError::DesiredSize {
                    level,
                    found: l.desired.len(),
                    expected: d,
                });
            }
            let finite = all_finite(l.jacobian.as_slice()) && all_finite(l.desired.as_slice());
            if !finite {
                return Err(ControlError::NonFinite { level });
            }
        }
        self.bounds.validate(nv)
    }

    /// [`StackProblem::validate`], then that `qdot` has `nv` entries: what a solver checks
    /// before it writes a velocity.
    pub(crate) fn validate_solve(
        &self,
        dims: &[usize],
        nv: usize,
        qdot: &DVector<f64>,
    ) -> Result<(), ControlError> {
        self.validate(dims, nv)?;
        if qdot.len() != nv {
            return Err(ControlError::VectorSize {
                what: "qdot",
                found: qdot.len(),
                expected: nv,
            });
        }
        Ok(())
    }
}

/// Whether every entry is finite: `x · 0` is `0` for a finite `x` and NaN for an infinite or
/// NaN one, and a NaN survives the sum; a branch-free loop the compiler vectorises.
fn all_finite(v: &[f64]) -> bool {
    let mut acc = [0.0f64; 4];
    let chunks = v.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        acc[0] += c[0] * 0.0;
        acc[1] += c[1] * 0.0;
        acc[2] += c[2] * 0.0;
        acc[3] += c[3] * 0.0;
    }
    let mut sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for x in rest {
        sum += x * 0.0;
    }
    sum == 0.0
}
