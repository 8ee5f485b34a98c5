//! [`SegmentValidator`]: what the planner needs of collision checking.
//!
//! A segment is the straight interpolation `q0 ⊕ t (q1 ⊖ q0)`, `t ∈ [0, 1]`; a polyline is
//! a chain of segments. The validator is certified (continuous) or dense; either way it
//! returns the longest valid prefix.

use crate::graph::{StateId, TransitionId};

use crate::planner::Polyline;

/// The two geometries found in collision, by qualified name (`<body>/<link>`), sorted.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CollisionPair {
    /// First geometry.
    pub first: String,
    /// Second geometry.
    pub second: String,
}

impl CollisionPair {
    /// A pair, its names sorted.
    pub fn new(a: impl Into<String>, b: impl Into<String>) -> Self {
        let (a, b) = (a.into(), b.into());
        if a <= b {
            CollisionPair {
                first: a,
                second: b,
            }
        } else {
            CollisionPair {
                first: b,
                second: a,
            }
        }
    }
}

/// Result of validating a segment.
#[derive(Clone, Debug, PartialEq)]
pub enum SegmentValidity {
    /// The whole segment is collision-free.
    Valid,
    /// The segment is valid on `[0, valid_until)` only.
    Invalid {
        /// The end of the valid prefix, in `[0, 1]`.
        valid_until: f64,
        /// The pair found in collision, when known.
        pair: Option<CollisionPair>,
    },
}

/// Result of validating a polyline.
#[derive(Clone, Debug, PartialEq)]
pub enum PolylineValidity {
    /// Every segment is collision-free.
    Valid,
    /// Only the first `valid_points` points (at least 1) and the segments between them are
    /// known collision-free.
    Invalid {
        /// Length of the valid prefix, in points.
        valid_points: usize,
        /// The pair found in collision, when known.
        pair: Option<CollisionPair>,
    },
}

/// Collision checking of configurations and straight segments. The pairs checked depend on
/// where the motion happens: a held object does not collide with its gripper, a placed
/// object may touch its support.
pub trait SegmentValidator {
    /// Validates the segment `q0 → q1` of a path along `transition`.
    fn validate_segment(
        &mut self,
        transition: TransitionId,
        q0: &[f64],
        q1: &[f64],
    ) -> SegmentValidity;
    /// Validates the polyline `path` (at least one point) along `transition`. The default
    /// validates its segments in turn; a certified validator may carry what it knows from
    /// one segment to the next.
    fn validate_polyline(&mut self, transition: TransitionId, path: &Polyline) -> PolylineValidity {
        for k in 1..path.len() {
            if let SegmentValidity::Invalid { pair, .. } =
                self.validate_segment(transition, path.point(k - 1), path.point(k))
            {
                return PolylineValidity::Invalid {
                    valid_points: k,
                    pair,
                };
            }
        }
        PolylineValidity::Valid
    }
    /// Whether a configuration of `state` is collision-free (`Err` holds a colliding pair).
    fn validate_configuration(
        &mut self,
        state: StateId,
        q: &[f64],
    ) -> Result<(), Option<CollisionPair>>;
}
