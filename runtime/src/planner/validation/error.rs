//! [`ValidationError`]: why a path validator cannot be set up for a model.

/// An error while preparing collision validation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ValidationError {
    /// A joint with unbounded travel (a prismatic joint without limits, or a planar or
    /// free-flyer joint that is not a root) lies between a moving joint and a geometry: no
    /// bound on the lever arm, so no certified interval can be computed.
    #[error("joint `{joint}` has unbounded travel ({travel_m} m) between a moving joint and geometry `{geometry}`; certified path validation needs finite position limits")]
    UnboundedLeverArm {
        /// The joint with unbounded travel.
        joint: String,
        /// The geometry whose lever arm it lengthens.
        geometry: String,
        /// The travel bound found (m; infinite or NaN).
        travel_m: f64,
    },
    /// The pair set was made for another geometry model (different number of geometries).
    #[error("collision pairs were made for {pairs_geometries} geometries, the geometry model has {model_geometries}")]
    PairsMismatch {
        /// Geometries of the pair set.
        pairs_geometries: usize,
        /// Geometries of the geometry model.
        model_geometries: usize,
    },
}
