//! Checks of contact polygons: at least 3 points, planar, convex, of non-zero area.
//!
//! Conventions: points in the link frame (m); the outward normal follows the winding
//! (counter-clockwise seen from outside), computed with Newell's method. Tolerances are
//! relative to the polygon size: [`PLANARITY_TOLERANCE`] times its largest extent.

use agimus_runtime::geometry::newell_normal;

/// Largest distance to the mean plane, relative to the polygon's extent.
pub const PLANARITY_TOLERANCE: f64 = 1e-6;

/// What is wrong with a polygon.
#[derive(Clone, Debug, PartialEq)]
pub enum PolygonProblem {
    /// Fewer than 3 points.
    TooFewPoints {
        /// How many there are.
        count: usize,
    },
    /// Zero area (all points on a line, or repeated points).
    ZeroArea,
    /// Two consecutive points are the same.
    RepeatedPoint {
        /// Index of the second of the two.
        index: usize,
    },
    /// A non-finite coordinate.
    NotFinite {
        /// Index of the point.
        index: usize,
    },
    /// A point off the plane of the others.
    NotPlanar {
        /// Index of the point farthest from the plane.
        index: usize,
        /// Its distance to the mean plane (m).
        distance_m: f64,
    },
    /// The polygon turns the wrong way at a vertex, or winds more than once.
    NotConvex {
        /// Index of the vertex where it turns the wrong way (or 0 when it winds twice).
        index: usize,
    },
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The first problem of a polygon, or `None` when it is a valid contact surface.
pub fn check_polygon(points: &[[f64; 3]]) -> Option<PolygonProblem> {
    let n = points.len();
    if let Some(index) = points.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
        return Some(PolygonProblem::NotFinite { index });
    }
    if n < 3 {
        return Some(PolygonProblem::TooFewPoints { count: n });
    }
    let extent = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| norm(sub(points[i], points[j])))
        .fold(0.0, f64::max);
    if extent == 0.0 {
        return Some(PolygonProblem::ZeroArea);
    }
    let tol = PLANARITY_TOLERANCE * extent;
    for i in 0..n {
        if norm(sub(points[(i + 1) % n], points[i])) <= tol {
            return Some(PolygonProblem::RepeatedPoint { index: (i + 1) % n });
        }
    }
    let normal = newell_normal(points);
    let area2 = norm(normal);
    if area2 <= tol * extent {
        return Some(PolygonProblem::ZeroArea);
    }
    let unit = normal.map(|v| v / area2);
    let centroid = points
        .iter()
        .fold([0.0; 3], |c, p| [c[0] + p[0], c[1] + p[1], c[2] + p[2]])
        .map(|v| v / n as f64);
    let (index, distance_m) = points
        .iter()
        .enumerate()
        .map(|(i, p)| (i, dot(sub(*p, centroid), unit).abs()))
        .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    if distance_m > tol {
        return Some(PolygonProblem::NotPlanar { index, distance_m });
    }
    // Convexity: every turn has the normal's sign, and the turns add up to one full turn.
    let mut turning = 0.0;
    for i in 0..n {
        let e0 = sub(points[(i + 1) % n], points[i]);
        let e1 = sub(points[(i + 2) % n], points[(i + 1) % n]);
        let s = dot(cross(e0, e1), unit);
        if s < -tol * extent {
            return Some(PolygonProblem::NotConvex { index: (i + 1) % n });
        }
        turning += s.atan2(dot(e0, e1));
    }
    if (turning - 2.0 * std::f64::consts::PI).abs() > 1e-6 {
        return Some(PolygonProblem::NotConvex { index: 0 });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];

    #[test]
    fn accepts_convex_planar_polygons_in_both_windings() {
        assert_eq!(check_polygon(&SQUARE), None);
        let mut reversed = SQUARE;
        reversed.reverse();
        assert_eq!(check_polygon(&reversed), None);
        // A tilted triangle.
        assert_eq!(
            check_polygon(&[[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 1.0, 0.5]]),
            None
        );
    }

    #[test]
    fn rejects_bad_polygons() {
        assert_eq!(
            check_polygon(&SQUARE[..2]),
            Some(PolygonProblem::TooFewPoints { count: 2 })
        );
        assert_eq!(
            check_polygon(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]),
            Some(PolygonProblem::ZeroArea)
        );
        let mut lifted = SQUARE;
        lifted[2][2] = 0.1;
        assert!(matches!(
            check_polygon(&lifted),
            Some(PolygonProblem::NotPlanar { .. })
        ));
        // An arrow head: vertex 2 turns the wrong way.
        let dart = [
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [1.0, 0.5, 0.0],
            [1.0, 2.0, 0.0],
        ];
        assert!(matches!(
            check_polygon(&dart),
            Some(PolygonProblem::NotConvex { .. })
        ));
        // A pentagram winds twice with all turns the same way.
        let star: Vec<[f64; 3]> = (0..5)
            .map(|k| {
                let a = (k * 2) as f64 * 2.0 * std::f64::consts::PI / 5.0;
                [a.cos(), a.sin(), 0.0]
            })
            .collect();
        assert_eq!(
            check_polygon(&star),
            Some(PolygonProblem::NotConvex { index: 0 })
        );
    }
}
