//! [`ConvexPolygon`]: a convex planar polygon placed in a frame, and its geometry (normal,
//! centre, signed distance of a point from its plane, containment, closest point, inset).
//!
//! Conventions: the polygon is given by its vertices in a frame F (m), counter-clockwise seen
//! from outside, so the outward normal is `(p1 - p0) × (p2 - p1)` (Newell's normal for more
//! than three vertices). Its *contact frame* C has its origin at the mean of the vertices, its
//! z axis along the outward normal and its x axis towards the first vertex; `X_FC` places it
//! in F. The vertices are stored in C's xy plane, counter-clockwise about z, so re-expressing
//! the polygon in another frame changes its placement only. Which frame F is is the owner's
//! business (a link frame for a contact of the model, an object's root frame, the world).

use nalgebra::{Matrix3, Vector3};

use crate::math::Se3;

/// Largest distance (m) of a vertex from the polygon's plane.
const PLANARITY_TOLERANCE_M: f64 = 1e-6;

/// Why vertices do not make a [`ConvexPolygon`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{reason}")]
pub struct DegeneratePolygon {
    /// What is wrong with the vertices.
    pub reason: &'static str,
}

/// Newell's normal of a polygon's vertices (in order): twice its vector area, so its norm
/// is twice the area and it points along `(p1 - p0) × (p2 - p1)` for a counter-clockwise
/// polygon. Robust for any planar polygon, convex or not; zero for fewer than 3 vertices.
pub fn newell_normal(points: &[[f64; 3]]) -> [f64; 3] {
    let mut normal = [0.0; 3];
    for (k, a) in points.iter().enumerate() {
        let b = points[(k + 1) % points.len()];
        normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
        normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
        normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    normal
}

/// A convex planar polygon; see the module doc.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPolygon {
    /// Placement of the contact frame C in the polygon's frame F, `X_FC`.
    pub placement: Se3,
    /// Vertices in C's xy plane (m), counter-clockwise about C's z axis.
    vertices: Vec<[f64; 2]>,
}

impl ConvexPolygon {
    /// Builds the polygon of `points` (vertices in the frame F, m, counter-clockwise seen from
    /// outside). Fails if there are fewer than 3 vertices, they are not on one plane (1 µm),
    /// the polygon has no area or is not convex.
    pub fn new(points: &[[f64; 3]]) -> Result<ConvexPolygon, DegeneratePolygon> {
        let degenerate = |reason: &'static str| DegeneratePolygon { reason };
        if points.len() < 3 {
            return Err(degenerate("fewer than 3 vertices"));
        }
        let pts: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p)).collect();
        let n = pts.len();
        let centre = pts.iter().sum::<Vector3<f64>>() / n as f64;
        let normal = Vector3::from(newell_normal(points));
        let twice_area = normal.norm();
        if !twice_area.is_finite() || twice_area < 1e-12 {
            return Err(degenerate("zero area"));
        }
        let z = normal / twice_area;
        if pts
            .iter()
            .any(|p| (p - centre).dot(&z).abs() > PLANARITY_TOLERANCE_M)
        {
            return Err(degenerate("vertices not on one plane"));
        }
        let to_first = pts[0] - centre;
        let x = to_first - z * to_first.dot(&z);
        if x.norm() < 1e-12 {
            return Err(degenerate("first vertex at the centre"));
        }
        let x = x.normalize();
        let y = z.cross(&x);
        let rotation = Matrix3::from_columns(&[x, y, z]);
        let placement = Se3::new(rotation, centre);
        let vertices: Vec<[f64; 2]> = pts
            .iter()
            .map(|p| {
                let local = placement.inverse_act_point(p);
                [local.x, local.y]
            })
            .collect();
        for k in 0..n {
            let (a, b, c) = (vertices[k], vertices[(k + 1) % n], vertices[(k + 2) % n]);
            let cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
            if cross < -1e-12 {
                return Err(degenerate("not convex"));
            }
        }
        Ok(ConvexPolygon {
            placement,
            vertices,
        })
    }

    /// The unit outward normal, in F.
    pub fn normal(&self) -> Vector3<f64> {
        self.placement.rotation.column(2).into_owned()
    }

    /// The mean of the vertices, in F.
    pub fn centre(&self) -> Vector3<f64> {
        self.placement.translation
    }

    /// Signed distance (m) of `p` (in F) from the polygon's plane, along the outward normal.
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        (p - self.placement.translation).dot(&self.placement.rotation.column(2))
    }

    /// Whether the projection of `p` (in F) on the polygon's plane lies inside the polygon,
    /// at least `margin` (m) from every edge (a negative margin grows the polygon).
    pub fn contains_projection(&self, p: &Vector3<f64>, margin: f64) -> bool {
        let local = self.placement.inverse_act_point(p);
        let n = self.vertices.len();
        (0..n).all(|k| {
            let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let len = (ex * ex + ey * ey).sqrt();
            // Distance to the edge line, positive on the inner (left) side.
            len < 1e-12 || (ex * (local.y - a[1]) - ey * (local.x - a[0])) / len >= margin
        })
    }

    /// The polygon expressed in another frame G: `x_gf` is `X_GF`.
    pub fn transformed(&self, x_gf: &Se3) -> ConvexPolygon {
        ConvexPolygon {
            placement: *x_gf * self.placement,
            vertices: self.vertices.clone(),
        }
    }

    /// [`Self::transformed`] written into `out` (no allocation once `out` has as many
    /// vertices).
    pub fn transform_into(&self, x_gf: &Se3, out: &mut ConvexPolygon) {
        out.placement = *x_gf * self.placement;
        out.vertices.clone_from(&self.vertices);
    }

    /// The vertices in the contact frame's xy plane (m), counter-clockwise.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// `p - closest(p)`: the offset (m) from the closest point of the polygon (boundary
    /// included) to the point `p` of the contact plane; zero when `p` is inside.
    pub fn outside_offset(&self, p: [f64; 2]) -> [f64; 2] {
        self.outside_offset_with_derivative(p).0
    }

    /// [`Self::outside_offset`] and its derivative with respect to `p` (row-major 2 × 2,
    /// unitless): zero inside, `n nᵀ` beyond an edge of outward unit normal `n` (the offset
    /// moves only across the edge), the identity beyond a vertex. The offset is continuous
    /// and piecewise linear in `p`; its derivative jumps across the regions' borders.
    pub fn outside_offset_with_derivative(&self, p: [f64; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        let n = self.vertices.len();
        let inside = (0..n).all(|k| {
            let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
        });
        if inside {
            return ([0.0, 0.0], [[0.0; 2]; 2]);
        }
        let mut best = (f64::INFINITY, [0.0, 0.0], [[1.0, 0.0], [0.0, 1.0]]);
        for k in 0..n {
            let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let len2 = ex * ex + ey * ey;
            let t = if len2 > 0.0 {
                ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2
            } else {
                0.0
            };
            let tc = t.clamp(0.0, 1.0);
            let (dx, dy) = (p[0] - (a[0] + tc * ex), p[1] - (a[1] + tc * ey));
            let d2 = dx * dx + dy * dy;
            if d2 < best.0 {
                // Strictly within the edge: only the component across it moves.
                let derivative = if t > 0.0 && t < 1.0 {
                    let (ux, uy) = (ey / len2.sqrt(), -ex / len2.sqrt());
                    [[ux * ux, ux * uy], [uy * ux, uy * uy]]
                } else {
                    [[1.0, 0.0], [0.0, 1.0]]
                };
                best = (d2, [dx, dy], derivative);
            }
        }
        (best.1, best.2)
    }

    /// The polygon with every edge moved inward by `d` (m), at most half the distance from
    /// the contact frame's origin (the vertices' mean) to the nearest edge line, so that the
    /// result stays a non-empty convex polygon; same placement. Used to keep a
    /// placed object's centre away from the edge of its support.
    pub fn inset(&self, d: f64) -> ConvexPolygon {
        let v = &self.vertices;
        let n = v.len();
        // Unit inward normal of edge k (v_k -> v_k+1), counter-clockwise polygon: the left one.
        let normal = |k: usize| {
            let (a, b) = (v[k], v[(k + 1) % n]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let len = (ex * ex + ey * ey).sqrt();
            if len > 0.0 {
                [-ey / len, ex / len]
            } else {
                [0.0, 0.0]
            }
        };
        let inradius = (0..n)
            .map(|k| {
                let m = normal(k);
                // distance from the origin to the edge line, origin inside
                -(v[k][0] * m[0] + v[k][1] * m[1])
            })
            .fold(f64::INFINITY, f64::min);
        let d = d.clamp(0.0, 0.5 * inradius.max(0.0));
        let vertices = (0..n)
            .map(|k| {
                let (m1, m2) = (normal((k + n - 1) % n), normal(k));
                // Intersection of the two inset edge lines through v_k: m_i · p = m_i · v_k + d.
                let (r1, r2) = (
                    m1[0] * v[k][0] + m1[1] * v[k][1] + d,
                    m2[0] * v[k][0] + m2[1] * v[k][1] + d,
                );
                let det = m1[0] * m2[1] - m1[1] * m2[0];
                if det.abs() < 1e-12 {
                    [v[k][0] + d * m2[0], v[k][1] + d * m2[1]]
                } else {
                    [
                        (r1 * m2[1] - r2 * m1[1]) / det,
                        (m1[0] * r2 - m2[0] * r1) / det,
                    ]
                }
            })
            .collect();
        ConvexPolygon {
            placement: self.placement,
            vertices,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn containment_and_signed_distance_follow_the_vertex_order() {
        let square = [
            [-1.0, -1.0, 0.0],
            [1.0, -1.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 1.0, 0.0],
        ];
        let up = ConvexPolygon::new(&square).unwrap();
        let mut reversed = square;
        reversed.reverse();
        let down = ConvexPolygon::new(&reversed).unwrap();
        assert!((up.normal() - Vector3::z()).norm() < 1e-12);
        assert!((down.normal() + Vector3::z()).norm() < 1e-12);
        let above = Vector3::new(0.5, -0.9, 3.0);
        assert!((up.signed_distance(&above) - 3.0).abs() < 1e-12);
        assert!((down.signed_distance(&above) + 3.0).abs() < 1e-12);
        for poly in [&up, &down] {
            assert!(poly.contains_projection(&above, 0.0));
            assert!(!poly.contains_projection(&Vector3::new(1.1, 0.0, 0.0), 0.0));
            assert!(!poly.contains_projection(&Vector3::new(0.95, 0.0, 0.0), 0.1));
            assert!(poly.contains_projection(&Vector3::new(1.05, 0.0, 0.0), -0.1));
        }
        // Re-expressed in another frame: the same answers for the moved points.
        let x = Se3::from_rpy(0.3, -0.2, 1.1, Vector3::new(0.4, -0.5, 0.6));
        let moved = up.transformed(&x);
        let mut into = down.clone();
        up.transform_into(&x, &mut into);
        assert_eq!(moved, into);
        assert!((moved.normal() - x.act_vector(&Vector3::z())).norm() < 1e-12);
        assert!((moved.centre() - x.translation).norm() < 1e-12);
        for p in [
            above,
            Vector3::new(1.1, 0.0, -2.0),
            Vector3::new(-0.2, 0.99, 0.5),
        ] {
            let q = x.act_point(&p);
            assert!((moved.signed_distance(&q) - up.signed_distance(&p)).abs() < 1e-12);
            assert_eq!(
                moved.contains_projection(&q, 0.0),
                up.contains_projection(&p, 0.0)
            );
        }
    }

    #[test]
    fn inset_moves_every_edge_inward_and_is_bounded() {
        // 0.6 m x 1.0 m rectangle: inset by 3 cm gives 0.54 x 0.94 about the same centre.
        let pts = [
            [0.25, -0.5, 0.0],
            [0.85, -0.5, 0.0],
            [0.85, 0.5, 0.0],
            [0.25, 0.5, 0.0],
        ];
        let c = ConvexPolygon::new(&pts).unwrap();
        let i = c.inset(0.03);
        let v = i.vertices();
        let length = |k: usize| {
            let (a, b) = (v[k], v[(k + 1) % v.len()]);
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        };
        let mut lengths: Vec<f64> = (0..4).map(length).collect();
        lengths.sort_by(f64::total_cmp);
        for (l, want) in lengths.iter().zip([0.54, 0.54, 0.94, 0.94]) {
            assert!((l - want).abs() < 1e-12, "{lengths:?}");
        }
        // A point 2 cm inside an edge (from its midpoint, along the inward normal) is inside
        // the original polygon and 1 cm outside the inset one.
        let o = c.vertices();
        let (a, b) = (o[0], o[1]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let inward = [-(b[1] - a[1]) / len, (b[0] - a[0]) / len];
        let p = [
            0.5 * (a[0] + b[0]) + 0.02 * inward[0],
            0.5 * (a[1] + b[1]) + 0.02 * inward[1],
        ];
        assert_eq!(c.outside_offset(p), [0.0, 0.0]);
        let off = i.outside_offset(p);
        assert!(
            ((off[0].powi(2) + off[1].powi(2)).sqrt() - 0.01).abs() < 1e-12,
            "{off:?}"
        );
        // Bounded by half the inradius: a 4 cm square keeps a 2 cm square at most.
        let small = ConvexPolygon::new(&[
            [0.0, 0.0, 0.0],
            [0.04, 0.0, 0.0],
            [0.04, 0.04, 0.0],
            [0.0, 0.04, 0.0],
        ])
        .unwrap();
        let s = small.inset(1.0);
        // inradius 2 cm, so a 1 cm inset: a 2 cm square, corners 1 cm·√2 from the centre
        for v in s.vertices() {
            let r = (v[0] * v[0] + v[1] * v[1]).sqrt();
            assert!((r - 0.01 * std::f64::consts::SQRT_2).abs() < 1e-12, "{v:?}");
        }
    }

    #[test]
    fn table_top_frame_is_centred_with_upward_normal() {
        let pts = [
            [0.25, -0.4, 0.8],
            [0.8, -0.4, 0.8],
            [0.8, 0.4, 0.8],
            [0.25, 0.4, 0.8],
        ];
        let c = ConvexPolygon::new(&pts).unwrap();
        let t = c.placement.translation;
        assert!((t - Vector3::new(0.525, 0.0, 0.8)).norm() < 1e-12);
        let z = c.placement.rotation.column(2).into_owned();
        assert!((z - Vector3::z()).norm() < 1e-12);
        // Vertices round-trip through the frame.
        for (v, p) in c.vertices().iter().zip(&pts) {
            let back = c.placement.act_point(&Vector3::new(v[0], v[1], 0.0));
            assert!((back - Vector3::from(*p)).norm() < 1e-12);
        }
    }

    #[test]
    fn box_bottom_normal_points_down() {
        let pts = [
            [-0.02, -0.02, -0.02],
            [-0.02, 0.02, -0.02],
            [0.02, 0.02, -0.02],
            [0.02, -0.02, -0.02],
        ];
        let c = ConvexPolygon::new(&pts).unwrap();
        let z = c.placement.rotation.column(2).into_owned();
        assert!((z + Vector3::z()).norm() < 1e-12);
        assert!((c.placement.rotation.determinant() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn outside_offset_of_a_unit_square() {
        let pts = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let c = ConvexPolygon::new(&pts).unwrap();
        // Work in the contact frame: centre (0.5, 0.5); x axis towards (0, 0).
        let to_local = |x: f64, y: f64| {
            let l = c.placement.inverse_act_point(&Vector3::new(x, y, 0.0));
            [l.x, l.y]
        };
        assert_eq!(c.outside_offset(to_local(0.3, 0.9)), [0.0, 0.0]);
        // 0.5 beyond the edge x = 1: distance 0.5.
        let o = c.outside_offset(to_local(1.5, 0.5));
        assert!(((o[0] * o[0] + o[1] * o[1]).sqrt() - 0.5).abs() < 1e-12);
        // Beyond the corner (1, 1) by (0.3, 0.4): distance 0.5.
        let o = c.outside_offset(to_local(1.3, 1.4));
        assert!(((o[0] * o[0] + o[1] * o[1]).sqrt() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn outside_offset_derivative_matches_finite_differences() {
        let pts = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.2, 0.8, 0.0],
            [0.1, 1.0, 0.0],
        ];
        let c = ConvexPolygon::new(&pts).unwrap();
        let h = 1e-7;
        // A grid around the polygon: inside, beyond edges, beyond vertices.
        for i in 0..21 {
            for j in 0..21 {
                let p = [-1.5 + 0.15 * i as f64, -1.5 + 0.15 * j as f64];
                let (_, d) = c.outside_offset_with_derivative(p);
                for (k, dk) in [[h, 0.0], [0.0, h]].iter().enumerate() {
                    let plus = c.outside_offset([p[0] + dk[0], p[1] + dk[1]]);
                    let minus = c.outside_offset([p[0] - dk[0], p[1] - dk[1]]);
                    for r in 0..2 {
                        let numeric = (plus[r] - minus[r]) / (2.0 * h);
                        assert!(
                            (numeric - d[r][k]).abs() < 1e-6,
                            "at {p:?}: d{r}/dp{k} analytic {} numeric {numeric}",
                            d[r][k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn bad_polygons_are_refused() {
        assert!(ConvexPolygon::new(&[[0.0; 3], [1.0, 0.0, 0.0]]).is_err());
        let collinear = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        assert!(ConvexPolygon::new(&collinear).is_err());
        let not_planar = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.1],
            [0.0, 1.0, 0.0],
        ];
        assert!(ConvexPolygon::new(&not_planar).is_err());
        let not_convex = [
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [1.0, 0.5, 0.0],
            [2.0, 2.0, 0.0],
            [0.0, 2.0, 0.0],
        ];
        assert!(ConvexPolygon::new(&not_convex).is_err());
    }
}
