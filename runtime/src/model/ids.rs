//! Typed ids of a [`super::Model`]'s joints, frames and bodies.
//!
//! An id is an index into the model's tables, stored non-zero (`index + 1`) so that
//! `Option<Id>` costs nothing. An id is only meaningful for the model that produced it.

use crate::typed_id;

typed_id!(
    /// A joint of the model (index into [`super::Model::joints`], topological order).
    JointId
);
typed_id!(
    /// A frame of the model (index into [`super::Model::frames`]).
    FrameId
);
typed_id!(
    /// A body (robot, object or environment) of the model (index into
    /// [`super::Model::bodies`]).
    BodyId
);
