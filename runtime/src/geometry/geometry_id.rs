//! [`GeometryId`]: the typed index of a geometry in a [`super::GeometryModel`].
//!
//! Stored non-zero (`index + 1`) so that `Option<GeometryId>` costs nothing. An id is only
//! meaningful for the geometry model that produced it.

use crate::typed_id;

typed_id!(
    /// A collision geometry of a [`super::GeometryModel`] (index into
    /// [`super::GeometryModel::objects`]).
    GeometryId
);
