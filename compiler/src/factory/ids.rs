//! Typed ids of the factory: indices in [`crate::ir::TaskIr`] order or into the graph's
//! arrays, as small integers.

use agimus_runtime::typed_id;

typed_id!(
    /// A gripper, by its position in [`crate::ir::TaskIr::grippers`].
    GripperId(u16)
);
typed_id!(
    /// A handle, by its position in [`crate::ir::TaskIr::handles`].
    HandleId(u16)
);
typed_id!(
    /// An object, by its position in [`crate::ir::TaskIr::objects`].
    ObjectId(u16)
);
typed_id!(
    /// A state of a [`super::Graph`].
    StateId(u32)
);
typed_id!(
    /// A transition of a [`super::Graph`].
    TransitionId(u32)
);
typed_id!(
    /// A constraint of a [`super::ConstraintTable`].
    ConstraintId(u32)
);
typed_id!(
    /// A name in a [`super::NameArena`].
    NameId(u32)
);

/// The handle slot of a gripper that holds nothing, in a grasp vector.
pub const NO_HANDLE: u16 = u16::MAX;
