//! [`GeometryId`]: the typed index of a geometry in a [`super::GeometryModel`].
//!
//! Stored non-zero (`index + 1`) so that `Option<GeometryId>` costs nothing. An id is only
//! meaningful for the geometry model that produced it.

use std::num::NonZeroU32;

/// A collision geometry of a [`super::GeometryModel`] (index into
/// [`super::GeometryModel::objects`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GeometryId(NonZeroU32);

impl GeometryId {
    /// The id of the geometry at `index`.
    ///
    /// # Panics
    /// If `index` does not fit in 32 bits (no geometry model is that large).
    #[inline]
    pub fn new(index: usize) -> GeometryId {
        let raw = u32::try_from(index + 1).expect("geometry index fits in u32");
        GeometryId(NonZeroU32::new(raw).expect("index + 1 is non-zero"))
    }

    /// The index of this geometry in [`super::GeometryModel::objects`].
    #[inline]
    pub fn index(self) -> usize {
        (self.0.get() - 1) as usize
    }
}
