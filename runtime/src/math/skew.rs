//! The cross-product matrix `[w]×` of a 3-vector and its inverse.
//!
//! Conventions: `skew(w) * x == w.cross(&x)` for every `x`.

use nalgebra::{Matrix3, Vector3};

/// The skew-symmetric matrix `[w]×` such that `skew(w) * x = w × x`.
#[inline]
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The vector `w` of the skew-symmetric part of `m`: `unskew(skew(w)) = w`.
///
/// For a matrix that is not skew-symmetric, this returns the vector of `(m - mᵀ) / 2`.
#[inline]
pub fn unskew(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}
