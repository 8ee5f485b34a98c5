//! [`typed_id!`](crate::typed_id): the one way the workspace writes a typed index — a
//! newtype over an integer index into one table, so that a joint id is never taken for a
//! frame id and `Option<Id>` stays small.

/// Defines a typed index. Two forms:
/// - `typed_id!(#[doc] Name)`: stored non-zero (`index + 1`, a `NonZeroU32`), so that
///   `Option<Name>` costs nothing; `Name::new(index)` and `name.index()`. The runtime's
///   ids (model, geometry, graph) are of this form.
/// - `typed_id!(#[doc] Name(u16))`: the index itself in the given integer type, as a
///   public field; `name.index()`. The compiler's factory uses it to keep graphs of
///   hundreds of thousands of transitions compact (grippers and handles in `u16`).
#[macro_export]
macro_rules! typed_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(::std::num::NonZeroU32);

        impl $name {
            /// The id of the entry at `index` of its table.
            ///
            /// # Panics
            /// If `index` does not fit in 32 bits (no table is that large).
            #[inline]
            pub fn new(index: usize) -> $name {
                let raw = u32::try_from(index + 1).expect("id index fits in u32");
                $name(::std::num::NonZeroU32::new(raw).expect("index + 1 is non-zero"))
            }

            /// The index of this entry in its table.
            #[inline]
            pub fn index(self) -> usize {
                (self.0.get() - 1) as usize
            }
        }
    };
    ($(#[$doc:meta])* $name:ident($int:ty)) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub $int);

        impl $name {
            /// As an index.
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    };
}
