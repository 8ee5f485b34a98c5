//! Typed ids of the runtime graph: indices into the graph's arrays, never mixed up.

use crate::typed_id;

typed_id!(
    /// A state of a [`super::ConstraintGraph`].
    StateId
);
typed_id!(
    /// A transition of a [`super::ConstraintGraph`].
    TransitionId
);
typed_id!(
    /// A controller of a [`super::ConstraintGraph`].
    ControllerId
);
typed_id!(
    /// A named constraint of a [`super::ConstraintGraph`].
    ConstraintId
);
typed_id!(
    /// A gripper of a [`super::ConstraintGraph`] (artifact order).
    GripperId
);
typed_id!(
    /// A handle of a [`super::ConstraintGraph`] (artifact order).
    HandleId
);
