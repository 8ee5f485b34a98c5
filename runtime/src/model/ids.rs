//! Typed ids of a [`super::Model`]'s joints, frames and bodies.
//!
//! An id is an index into the model's tables, stored non-zero (`index + 1`) so that
//! `Option<Id>` costs nothing. An id is only meaningful for the model that produced it.

use std::num::NonZeroU32;

macro_rules! define_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(NonZeroU32);

        impl $name {
            /// The id of the entry at `index` in the model's table.
            ///
            /// # Panics
            /// If `index` does not fit in 32 bits (no model is that large).
            #[inline]
            pub fn new(index: usize) -> $name {
                let raw = u32::try_from(index + 1).expect("id index fits in u32");
                $name(NonZeroU32::new(raw).expect("index + 1 is non-zero"))
            }

            /// The index of this entry in the model's table.
            #[inline]
            pub fn index(self) -> usize {
                (self.0.get() - 1) as usize
            }
        }
    };
}

define_id!(
    /// A joint of the model (index into [`super::Model::joints`], topological order).
    JointId
);
define_id!(
    /// A frame of the model (index into [`super::Model::frames`]).
    FrameId
);
define_id!(
    /// A body (robot, object or environment) of the model (index into
    /// [`super::Model::bodies`]).
    BodyId
);
