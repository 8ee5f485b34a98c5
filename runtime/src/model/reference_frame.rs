//! [`ReferenceFrame`]: in which frame a frame Jacobian expresses velocities (as Pinocchio).

/// The frame in which [`super::frame_jacobian`] expresses the spatial velocity of a frame F.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReferenceFrame {
    /// Spatial velocity in world coordinates, linear part of the point at the world origin:
    /// `(v_O, ω)` in W axes (Pinocchio `WORLD`).
    World,
    /// Linear velocity of F's origin and angular velocity, both in F axes (`LOCAL`).
    Local,
    /// Linear velocity of F's origin and angular velocity, both in world axes
    /// (`LOCAL_WORLD_ALIGNED`).
    LocalWorldAligned,
}
