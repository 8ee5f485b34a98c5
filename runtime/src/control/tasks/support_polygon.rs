//! [`SupportPolygon`]: the convex hull of the contact points of the feet, projected on the
//! ground (world x, y), shrunk by a safety margin.
//!
//! Conventions: world axes, metres; vertices counter-clockwise.

/// A convex polygon in the world's horizontal plane, with a margin (m) kept inside its edges.
#[derive(Clone, Debug, PartialEq)]
pub struct SupportPolygon {
    vertices: Vec<[f64; 2]>,
    margin_m: f64,
}

impl SupportPolygon {
    /// The convex hull (Andrew's monotone chain) of `points` (x, y), with `margin_m` ≥ 0.
    /// Returns `None` with fewer than 3 non-collinear points.
    pub fn from_points(points: &[[f64; 2]], margin_m: f64) -> Option<Self> {
        let mut p: Vec<[f64; 2]> = points.to_vec();
        p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        p.dedup();
        if p.len() < 3 {
            return None;
        }
        let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
            (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
        };
        let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
        for pass in 0..2 {
            let start = hull.len();
            let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
                Box::new(p.iter())
            } else {
                Box::new(p.iter().rev())
            };
            for &pt in iter {
                while hull.len() >= start + 2
                    && cross(hull[hull.len() - 2], hull[hull.len() - 1], pt) <= 0.0
                {
                    let _ = hull.pop();
                }
                hull.push(pt);
            }
            let _ = hull.pop();
        }
        if hull.len() < 3 {
            return None;
        }
        Some(SupportPolygon {
            vertices: hull,
            margin_m: margin_m.max(0.0),
        })
    }

    /// The hull's vertices, counter-clockwise.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// Signed distance of `p` to the polygon's boundary: positive inside (m).
    pub fn signed_distance(&self, p: [f64; 2]) -> f64 {
        let n = self.vertices.len();
        let mut inside_dist = f64::INFINITY;
        let mut outside = false;
        let mut min_edge = f64::INFINITY;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            let e = [b[0] - a[0], b[1] - a[1]];
            let len = (e[0] * e[0] + e[1] * e[1]).sqrt();
            // Left of a counter-clockwise edge is inside.
            let side = (e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0])) / len;
            if side < 0.0 {
                outside = true;
            }
            inside_dist = inside_dist.min(side);
            min_edge = min_edge.min(distance_to_segment(p, a, b));
        }
        if outside {
            -min_edge
        } else {
            inside_dist
        }
    }

    /// Whether `p` is inside the polygon shrunk by the margin.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        self.signed_distance(p) >= self.margin_m
    }

    /// `p` itself when it is inside the shrunk polygon; otherwise the point where the segment
    /// from the vertices' centroid to `p` enters the shrunk polygon (the centroid itself when
    /// the margin is deeper than the polygon).
    pub fn closest_inside(&self, p: [f64; 2]) -> [f64; 2] {
        if self.contains(p) {
            return p;
        }
        // Bisection between the centroid (deepest reasonable point) and p: the signed
        // distance is concave along the segment, so the crossing of the margin is unique.
        let n = self.vertices.len() as f64;
        let c = self
            .vertices
            .iter()
            .fold([0.0, 0.0], |acc, v| [acc[0] + v[0] / n, acc[1] + v[1] / n]);
        if self.signed_distance(c) < self.margin_m {
            return c;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let x = [c[0] + mid * (p[0] - c[0]), c[1] + mid * (p[1] - c[1])];
            if self.signed_distance(x) >= self.margin_m {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        [c[0] + lo * (p[0] - c[0]), c[1] + lo * (p[1] - c[1])]
    }
}

fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let t = ((ap[0] * ab[0] + ap[1] * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1])).clamp(0.0, 1.0);
    let d = [ap[0] - t * ab[0], ap[1] - t * ab[1]];
    (d[0] * d[0] + d[1] * d[1]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_hull_distances() {
        let pts = [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.5],
            [0.2, 0.7],
        ];
        let s = SupportPolygon::from_points(&pts, 0.1).unwrap();
        assert_eq!(s.vertices().len(), 4);
        assert!((s.signed_distance([0.5, 0.5]) - 0.5).abs() < 1e-12);
        assert!((s.signed_distance([0.5, 0.2]) - 0.2).abs() < 1e-12);
        assert!((s.signed_distance([1.5, 0.5]) + 0.5).abs() < 1e-12);
        assert!((s.signed_distance([2.0, 2.0]) + 2f64.sqrt()).abs() < 1e-12);
        assert!(s.contains([0.5, 0.5]) && !s.contains([0.05, 0.5]));
        // Entry point of the shrunk square along the direction from the centroid.
        let q = s.closest_inside([0.5, -1.0]);
        assert!((q[0] - 0.5).abs() < 1e-9 && (q[1] - 0.1).abs() < 1e-9);
        assert!(SupportPolygon::from_points(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]], 0.0).is_none());
    }
}
