//! Typed ids of the runtime graph: indices into the graph's arrays, never mixed up.

macro_rules! typed_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(u32);

        impl $name {
            /// The index in the graph's array of this kind.
            pub fn index(self) -> usize {
                self.0 as usize
            }

            pub(crate) fn from_index(index: usize) -> Self {
                $name(u32::try_from(index).expect("graph larger than u32::MAX items"))
            }
        }
    };
}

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
