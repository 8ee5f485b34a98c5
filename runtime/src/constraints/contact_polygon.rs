//! [`ContactPolygon`]: a named contact surface of the model, a [`ConvexPolygon`] attached to
//! one of the model's frames.
//!
//! Conventions: the polygon's frame F is the attached frame L (usually a link frame), so its
//! placement is `X_LC`; see [`ConvexPolygon`] for the vertex order and the contact frame C.

use super::ConstraintError;
use crate::geometry::ConvexPolygon;
use crate::model::FrameId;

/// A convex contact polygon on a frame of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPolygon {
    /// Qualified name of the contact (`<body>/<contact>`), for messages.
    pub name: String,
    /// The frame the polygon is attached to (usually a link frame).
    pub frame: FrameId,
    /// The polygon, expressed in that frame.
    pub polygon: ConvexPolygon,
}

impl ContactPolygon {
    /// Builds the polygon of `points` (vertices in the frame `frame`, m, counter-clockwise seen
    /// from outside); fails as [`ConvexPolygon::new`] does, with the contact's name.
    pub fn new(
        name: &str,
        frame: FrameId,
        points: &[[f64; 3]],
    ) -> Result<ContactPolygon, ConstraintError> {
        let polygon =
            ConvexPolygon::new(points).map_err(|e| ConstraintError::DegeneratePolygon {
                contact: name.to_owned(),
                reason: e.reason,
            })?;
        Ok(ContactPolygon {
            name: name.to_owned(),
            frame,
            polygon,
        })
    }

    /// The contact with its polygon inset by `d` (m), see [`ConvexPolygon::inset`]; same
    /// name and frame.
    pub fn inset(&self, d: f64) -> ContactPolygon {
        ContactPolygon {
            name: self.name.clone(),
            frame: self.frame,
            polygon: self.polygon.inset(d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_degenerate_contact_is_refused_with_its_name() {
        let collinear = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        let err = ContactPolygon::new("table/top", FrameId::new(0), &collinear).unwrap_err();
        assert!(
            matches!(&err, ConstraintError::DegeneratePolygon { contact, .. } if contact == "table/top"),
            "{err:?}"
        );
    }
}
