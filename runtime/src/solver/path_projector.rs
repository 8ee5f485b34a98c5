//! [`PathProjector`]: progressive projection of a straight path onto a constraint set, with
//! discontinuity detection (HPP's `ProgressiveProjector`).
//!
//! # Method
//!
//! The straight path `q(t) = q0 ⊕ t (q1 ⊖ q0)`, `t ∈ [0, 1]`, of length `d = |q1 ⊖ q0|` is
//! sampled at `n = ⌈d / step⌉` pieces of length `h = d / n ≤ step`. Every sample `q(t_i)`
//! is projected (Newton from the sample itself, so the projected path is the image of the
//! straight path under the projection map), in order from the start; the start normally
//! satisfies the set already. If a projection fails, or the projected path jumps (`|p_i ⊖
//! p_{i-1}| > K · h`, K = `discontinuity_factor`), the walk stops: the result is the
//! longest continuous prefix, with the reason. Where the projection map is smooth, the
//! projected increments are about the projection of the straight increment, of length at
//! most `h` for an orthogonal projection; K = 2 leaves room for curvature and for the
//! non-orthogonality of the Newton projection. A jump happens where the straight path
//! crosses the boundary between two basins of the projection (a fold of the manifold seen
//! from the path, a singularity of the constraint).
//!
//! The jump is measured on the coordinates the projector solves for, not on those an
//! explicit constraint sets by substitution (a held object's pose, a locked joint): those
//! are a continuous function of the others, so the others' continuity is the path's. Their
//! own increments are not bounded by `K · h`: an object held at arm's length sweeps an arc
//! much longer than the straight interpolation of its end poses, which is not a jump. (A
//! projection that falls back to the fully implicit solve moves the other coordinates as
//! well, and is caught there.) The set's right-hand sides are used as they are.

use nalgebra::DVector;

use super::{ProjectionReport, Projector, ProjectorSettings, SolverError};
use crate::constraints::ConstraintSet;
use crate::model::configuration::{difference, difference_where, distance, integrate};
use crate::model::{Data, Model};

/// Settings of [`PathProjector`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathProjectorSettings {
    /// Largest distance between consecutive points of the straight path (configuration
    /// distance: m and rad mixed).
    pub step: f64,
    /// K: a jump longer than `K · h` between consecutive projected points is a
    /// discontinuity (unitless, > 1).
    pub discontinuity_factor: f64,
    /// Settings of the projections of the points.
    pub projector: ProjectorSettings,
}

impl Default for PathProjectorSettings {
    fn default() -> Self {
        PathProjectorSettings {
            step: 0.01,
            discontinuity_factor: 2.0,
            projector: ProjectorSettings::default(),
        }
    }
}

/// How the walk along the path ended.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum PathEnd {
    /// The whole path was projected.
    Complete,
    /// The projection of the point at `t` failed.
    ProjectionFailed {
        /// Path parameter of the point (0 = start).
        t: f64,
        /// The failed projection.
        report: ProjectionReport,
    },
    /// The projected point at `t` is `distance` away from the previous one, more than
    /// `K · h = limit`.
    Discontinuity {
        /// Path parameter of the point.
        t: f64,
        /// Distance between the consecutive projected points.
        distance: f64,
        /// `K · h`.
        limit: f64,
    },
}

/// The projected path: the longest continuous prefix.
#[derive(Clone, Debug, PartialEq)]
pub struct ProjectedPath {
    /// The projected points, starting with the projected start.
    pub waypoints: Vec<DVector<f64>>,
    /// The straight-path parameter of every waypoint (0 to at most 1).
    pub parameters: Vec<f64>,
    /// How the walk ended.
    pub end: PathEnd,
}

impl ProjectedPath {
    /// Whether the whole path was projected.
    pub fn is_complete(&self) -> bool {
        self.end == PathEnd::Complete
    }

    /// The parameter reached (1 when complete; 0 when even the start failed).
    pub fn reached(&self) -> f64 {
        self.parameters.last().copied().unwrap_or(0.0)
    }
}

/// A progressive path projector with its workspaces; see the module doc.
#[derive(Clone, Debug)]
pub struct PathProjector {
    projector: Projector,
    settings: PathProjectorSettings,
    direction: DVector<f64>,
    scaled: DVector<f64>,
    /// `p_i ⊖ p_{i-1}` (nv), for the jump.
    increment: DVector<f64>,
    current: DVector<f64>,
    guess: DVector<f64>,
}

impl PathProjector {
    /// A path projector onto (a copy of) `set`.
    pub fn new(
        model: &Model,
        set: &ConstraintSet,
        settings: PathProjectorSettings,
    ) -> Result<PathProjector, SolverError> {
        if !(settings.step > 0.0 && settings.step.is_finite()) {
            return Err(SolverError::InvalidSetting {
                name: "step",
                value: settings.step,
                range: "(0, ∞)",
            });
        }
        if settings.discontinuity_factor.is_nan() || settings.discontinuity_factor <= 1.0 {
            return Err(SolverError::InvalidSetting {
                name: "discontinuity_factor",
                value: settings.discontinuity_factor,
                range: "(1, ∞]",
            });
        }
        let projector = Projector::with_settings(model, set, settings.projector)?;
        let (nq, nv) = (model.nq(), model.nv());
        Ok(PathProjector {
            projector,
            settings,
            direction: DVector::zeros(nv),
            scaled: DVector::zeros(nv),
            increment: DVector::zeros(nv),
            current: DVector::zeros(nq),
            guess: DVector::zeros(nq),
        })
    }

    /// The point projector (to set right-hand sides through [`Projector::set_mut`]).
    pub fn projector_mut(&mut self) -> &mut Projector {
        &mut self.projector
    }

    /// Projects the straight path `q0 → q1`; see the module doc.
    pub fn project(
        &mut self,
        model: &Model,
        data: &mut Data,
        q0: &[f64],
        q1: &[f64],
    ) -> Result<ProjectedPath, SolverError> {
        let mut waypoints = Vec::new();
        let mut parameters = Vec::new();
        let end = self.project_each(model, data, q0, q1, |t, q| {
            waypoints.push(DVector::from_column_slice(q));
            parameters.push(t);
        })?;
        Ok(ProjectedPath {
            waypoints,
            parameters,
            end,
        })
    }

    /// Projects the straight path `q0 → q1` as [`Self::project`] does, handing each
    /// projected point of the continuous prefix to `visit` with its path parameter, in
    /// order, instead of collecting them (nothing is allocated).
    pub fn project_each(
        &mut self,
        model: &Model,
        data: &mut Data,
        q0: &[f64],
        q1: &[f64],
        mut visit: impl FnMut(f64, &[f64]),
    ) -> Result<PathEnd, SolverError> {
        for q in [q0, q1] {
            if q.len() != model.nq() {
                return Err(SolverError::DimensionMismatch {
                    what: "configuration",
                    expected: model.nq(),
                    found: q.len(),
                });
            }
        }
        let length = distance(model, q0, q1);
        let n = ((length / self.settings.step).ceil() as usize).max(1);
        let h = length / n as f64;
        let limit = self.settings.discontinuity_factor * h;
        difference(model, q0, q1, self.direction.as_mut_slice());

        self.current.copy_from_slice(q0);
        let report = self
            .projector
            .project(model, data, self.current.as_mut_slice())?;
        if !report.success {
            return Ok(PathEnd::ProjectionFailed { t: 0.0, report });
        }
        visit(0.0, self.current.as_slice());
        for i in 1..=n {
            let t = i as f64 / n as f64;
            self.scaled.copy_from(&self.direction);
            self.scaled *= t;
            integrate(model, q0, self.scaled.as_slice(), self.guess.as_mut_slice());
            let report = self
                .projector
                .project(model, data, self.guess.as_mut_slice())?;
            if !report.success {
                return Ok(PathEnd::ProjectionFailed { t, report });
            }
            // Only the solved joints' increments count (an explicit joint's log is skipped).
            difference_where(
                model,
                self.current.as_slice(),
                self.guess.as_slice(),
                self.projector.solved_coordinates(),
                self.increment.as_mut_slice(),
            );
            let jump = self
                .increment
                .iter()
                .zip(self.projector.solved_coordinates())
                .filter(|&(_, &solved)| solved)
                .map(|(d, _)| d * d)
                .sum::<f64>()
                .sqrt();
            if jump > limit {
                return Ok(PathEnd::Discontinuity {
                    t,
                    distance: jump,
                    limit,
                });
            }
            self.current.copy_from(&self.guess);
            visit(t, self.current.as_slice());
        }
        Ok(PathEnd::Complete)
    }
}
