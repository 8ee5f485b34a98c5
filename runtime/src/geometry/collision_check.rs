//! Configuration collision checking over a [`CollisionPairs`] set: broad phase
//! (sweep-and-prune of world AABBs along x) then narrow phase (parry intersection, distance
//! or contact, depending on the pair's margin).
//!
//! Conventions: [`GeometryData`] must have been updated for the configuration (world
//! placements and AABBs). Signed distances are in metres, negative = penetration depth.
//! A pair collides when its signed distance is below its margin (see
//! [`super::CollisionPairs`]). A shape that is not convex (triangle mesh, decomposition) is
//! tested through its convex bound first; a closed triangle mesh is solid (a shape inside
//! it overlaps it). Nothing here allocates, except [`compute_distances`] growing its output
//! on first use; pairs involving triangle meshes may use parry's internal traversal buffers.

use parry3d_f64::math::Vector;
use parry3d_f64::query::gjk::{CsoPoint, VoronoiSimplex};
use parry3d_f64::query::{self, details, PointQueryWithLocation};
use parry3d_f64::shape::{Shape, SupportMap};

use super::{CollisionPair, CollisionPairs, GeometryData, GeometryId, GeometryModel, ShapePose};

/// A colliding pair found by [`first_collision`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// Index of the pair in [`CollisionPairs::pairs`].
    pub pair: usize,
    /// First geometry.
    pub a: GeometryId,
    /// Second geometry.
    pub b: GeometryId,
}

impl Collision {
    /// Names of the two geometries.
    pub fn names<'g>(&self, geometry: &'g GeometryModel) -> (&'g str, &'g str) {
        (
            geometry.object(self.a).name.as_str(),
            geometry.object(self.b).name.as_str(),
        )
    }
}

/// The signed distance of one pair, from [`compute_distances`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairDistance {
    /// Index of the pair in [`CollisionPairs::pairs`].
    pub pair: usize,
    /// Signed distance (m): separation, or minus the penetration depth.
    pub signed_distance_m: f64,
    /// Whether the pair collides (signed distance below its margin).
    pub colliding: bool,
}

/// The two shapes of a pair with their world placements, and their convex bounds (the
/// shapes themselves when convex).
struct PairShapes<'a> {
    ga: &'a dyn Shape,
    gb: &'a dyn Shape,
    bound_a: &'a dyn Shape,
    bound_b: &'a dyn Shape,
    xa: &'a ShapePose,
    xb: &'a ShapePose,
}

impl<'a> PairShapes<'a> {
    #[inline]
    fn new(geometry: &'a GeometryModel, data: &'a GeometryData, pair: &CollisionPair) -> Self {
        let (a, b) = (pair.a.index(), pair.b.index());
        let (sa, sb) = (&geometry.objects()[a].shape, &geometry.objects()[b].shape);
        PairShapes {
            ga: &*sa.shape,
            gb: &*sb.shape,
            bound_a: sa.bound.as_deref().unwrap_or(&*sa.shape),
            bound_b: sb.bound.as_deref().unwrap_or(&*sb.shape),
            xa: &data.X_WS[a],
            xb: &data.X_WS[b],
        }
    }

    /// Both shapes as support maps (convex), with `X_AB`.
    #[inline]
    fn convex(&self) -> Option<(&'a dyn SupportMap, &'a dyn SupportMap, ShapePose)> {
        match (self.ga.as_support_map(), self.gb.as_support_map()) {
            (Some(sa), Some(sb)) => Some((sa, sb, self.xa.inv_mul(self.xb))),
            _ => None,
        }
    }

    /// The convex bounds as support maps, with `X_AB` (the shapes when both are convex).
    #[inline]
    fn bounds(&self) -> Option<(&'a dyn SupportMap, &'a dyn SupportMap, ShapePose)> {
        match (self.bound_a.as_support_map(), self.bound_b.as_support_map()) {
            (Some(sa), Some(sb)) => Some((sa, sb, self.xa.inv_mul(self.xb))),
            _ => None,
        }
    }

    /// Whether the convex bounds of a non-convex pair are apart by at least `margin` (m):
    /// then the shapes are too.
    #[inline]
    fn bounds_apart(&self, margin: f64) -> bool {
        self.bounds().is_some_and(|(sa, sb, x_ab)| {
            if margin <= 0.0 {
                !details::intersection_test_support_map_support_map(&x_ab, sa, sb)
            } else {
                details::distance_support_map_support_map(&x_ab, sa, sb) >= margin
            }
        })
    }

    fn intersecting(&self) -> bool {
        match self.convex() {
            Some((sa, sb, x_ab)) => {
                details::intersection_test_support_map_support_map(&x_ab, sa, sb)
            }
            None if self.bounds_apart(0.0) => false,
            None => match query::intersection_test(self.xa, self.ga, self.xb, self.gb) {
                Ok(i) => i.intersecting || self.enclosed_depth().is_some(),
                Err(_) => true,
            },
        }
    }

    /// Separation distance (m, 0 when overlapping); `None` if unsupported.
    fn distance(&self) -> Option<f64> {
        match self.convex() {
            Some((sa, sb, x_ab)) => Some(details::distance_support_map_support_map(&x_ab, sa, sb)),
            None => query::distance(self.xa, self.ga, self.xb, self.gb)
                .ok()
                .map(|d| {
                    if d.distance > 0.0 && self.enclosed_depth().is_some() {
                        0.0
                    } else {
                        d.distance
                    }
                }),
        }
    }

    /// Minus the penetration depth of overlapping shapes (m, ≤ 0); `None` if unsupported.
    fn penetration(&self) -> Option<f64> {
        let contact = match self.convex() {
            Some((sa, sb, x_ab)) => {
                Ok(details::contact_support_map_support_map(&x_ab, sa, sb, 0.0))
            }
            None => query::contact(self.xa, self.ga, self.xb, self.gb, 0.0),
        };
        let enclosed = || self.enclosed_depth().map_or(0.0, |depth| -depth);
        match contact {
            Ok(Some(c)) => Some(c.dist.min(0.0).min(enclosed())),
            Ok(None) => Some(enclosed()),
            Err(_) => None,
        }
    }

    /// When one shape lies inside the other's closed triangle mesh (a mesh with parry's
    /// pseudo-normals), the depth (m, ≥ 0) below the mesh's surface of a point of the
    /// inner shape: a lower bound of the penetration depth, since that point must cross the
    /// surface to separate them. `None` when neither encloses a point of the other. Surface
    /// queries on triangle meshes see only the triangles; this is what makes a closed mesh
    /// solid.
    fn enclosed_depth(&self) -> Option<f64> {
        enclosed_depth(self.ga, self.xa, self.gb, self.xb)
            .or_else(|| enclosed_depth(self.gb, self.xb, self.ga, self.xa))
    }

    /// Signed distance (m); `-∞` if unsupported.
    fn signed_distance(&self) -> f64 {
        match self.distance() {
            Some(d) if d > 0.0 => d,
            Some(_) => self.penetration().unwrap_or(f64::NEG_INFINITY),
            None => f64::NEG_INFINITY,
        }
    }
}

/// A point of a shape, in its own frame (a support point, a vertex, or a part's point).
fn a_point(shape: &dyn Shape) -> Vector {
    if let Some(s) = shape.as_support_map() {
        return s.local_support_point(Vector::X);
    }
    if let Some(mesh) = shape.as_trimesh() {
        if let Some(v) = mesh.vertices().first() {
            return *v;
        }
    }
    if let Some(compound) = shape.as_compound() {
        if let Some((pose, part)) = compound.shapes().first() {
            return pose.transform_point(a_point(&**part));
        }
    }
    shape.compute_local_aabb().center()
}

/// The depth of a point of `inner` below the surface of `outer` when `outer` is a closed
/// triangle mesh that contains it (see `PairShapes::enclosed_depth`).
fn enclosed_depth(
    outer: &dyn Shape,
    x_outer: &ShapePose,
    inner: &dyn Shape,
    x_inner: &ShapePose,
) -> Option<f64> {
    let mesh = outer.as_trimesh()?;
    mesh.pseudo_normals()?;
    let point = x_outer.inv_mul(x_inner).transform_point(a_point(inner));
    let (projection, _) = mesh.project_local_point_and_get_location(point, false);
    projection
        .is_inside
        .then(|| (projection.point - point).length())
}

/// Whether a pair collides at the current placements (narrow phase only).
///
/// Convex pairs use parry's GJK/EPA kernels directly (`*_support_map_support_map`);
/// parry 0.31's specialised cuboid-cuboid distance can overestimate the distance, which a
/// certified validator cannot afford.
pub fn pair_collides(geometry: &GeometryModel, data: &GeometryData, pair: &CollisionPair) -> bool {
    let shapes = PairShapes::new(geometry, data, pair);
    let margin = pair.margin_m;
    if margin > 0.0 {
        if shapes.convex().is_none() && shapes.bounds_apart(margin) {
            return false;
        }
        return shapes.signed_distance() < margin;
    }
    let intersecting = shapes.intersecting();
    if !intersecting || margin == 0.0 {
        return intersecting;
    }
    match shapes.penetration() {
        Some(depth) => depth < margin,
        None => true,
    }
}

/// The signed distance of a pair at the current placements (m): the separation when apart,
/// minus the penetration depth when overlapping. `-∞` if parry cannot compute it for these
/// shapes (treated as a collision by callers).
pub fn pair_signed_distance(
    geometry: &GeometryModel,
    data: &GeometryData,
    pair: &CollisionPair,
) -> f64 {
    PairShapes::new(geometry, data, pair).signed_distance()
}

/// Most GJK iterations of [`pair_distance_lower_bound`].
const LOWER_BOUND_ITERATIONS: usize = 32;

/// A lower bound of a convex pair's separation distance (m) at the current placements, from
/// GJK iterations stopped as soon as the bound exceeds `enough` or is within `relative_gap`
/// of the distance (the upper bound GJK keeps), instead of converging to the distance (slow
/// on curved shapes). For any unit direction `d` from the Minkowski difference `A − B`
/// toward the origin, `−d · s(d)`, with `s(d)` the support point of `A − B` along `d`, is
/// a lower bound of the distance; the best of the iterations is returned. `direction` (in
/// the frame of `pair.a`) starts the iterations and receives the best direction: along a
/// path, the previous sample's direction makes the first bound nearly tight.
///
/// A shape that is not convex is replaced by its convex bound (its hull), whose distances
/// are lower bounds of its own.
///
/// `None` when no positive bound is found: the shapes (or their bounds) touch or overlap
/// (or nearly); [`pair_signed_distance`] then decides.
pub fn pair_distance_lower_bound(
    geometry: &GeometryModel,
    data: &GeometryData,
    pair: &CollisionPair,
    relative_gap: f64,
    enough: f64,
    direction: &mut Vector,
) -> Option<f64> {
    let (sa, sb, x_ab) = PairShapes::new(geometry, data, pair).bounds()?;
    let start = match direction.try_normalize() {
        Some(d) => d,
        None => (-x_ab.translation).try_normalize().unwrap_or(Vector::X),
    };
    let support = CsoPoint::from_shapes(&x_ab, sa, sb, start);
    let mut lower = -start.dot(support.point);
    let mut best = start;
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(support);
    for _ in 0..LOWER_BOUND_ITERATIONS {
        if lower >= enough {
            break;
        }
        let closest = simplex.project_origin_and_reduce();
        let upper = closest.length();
        if upper <= 1e-12 {
            break;
        }
        if lower > 0.0 && upper - lower <= relative_gap * upper {
            break;
        }
        let d = -closest / upper;
        let support = CsoPoint::from_shapes(&x_ab, sa, sb, d);
        let bound = -d.dot(support.point);
        if bound > lower {
            lower = bound;
            best = d;
        }
        if !simplex.add_point(support) {
            break;
        }
    }
    (lower > 0.0).then(|| {
        *direction = best;
        lower
    })
}

/// A lower bound of a pair's distance from the world AABBs (m, 0 when they overlap).
#[inline]
pub fn pair_aabb_distance(data: &GeometryData, pair: &CollisionPair) -> f64 {
    let (p, q) = (&data.aabbs[pair.a.index()], &data.aabbs[pair.b.index()]);
    let dx = (p.mins.x - q.maxs.x).max(q.mins.x - p.maxs.x).max(0.0);
    let dy = (p.mins.y - q.maxs.y).max(q.mins.y - p.maxs.y).max(0.0);
    let dz = (p.mins.z - q.maxs.z).max(q.mins.z - p.maxs.z).max(0.0);
    (dx * dx + dy * dy + dz * dz).sqrt()
}

/// The first colliding pair at the current placements, or `None` if the configuration is
/// collision-free for `pairs`. Broad phase: sweep-and-prune over AABBs inflated by half the
/// largest positive margin.
pub fn first_collision(
    geometry: &GeometryModel,
    data: &GeometryData,
    pairs: &CollisionPairs,
) -> Option<Collision> {
    let mut found = None;
    sweep(geometry, data, pairs, |c| {
        found = Some(c);
        false
    });
    found
}

/// Every colliding pair at the current placements, written into `out` (cleared first; its
/// capacity is reused). Returns the number found.
pub fn all_collisions(
    geometry: &GeometryModel,
    data: &GeometryData,
    pairs: &CollisionPairs,
    out: &mut Vec<Collision>,
) -> usize {
    out.clear();
    sweep(geometry, data, pairs, |c| {
        out.push(c);
        true
    });
    out.len()
}

/// Broad phase then narrow phase; calls `on_collision` for each colliding pair until it
/// returns `false`.
fn sweep(
    geometry: &GeometryModel,
    data: &GeometryData,
    pairs: &CollisionPairs,
    mut on_collision: impl FnMut(Collision) -> bool,
) {
    debug_assert_eq!(pairs.geometry_count(), geometry.len());
    let inflate = 0.5 * pairs.max_margin_m();
    let order = &data.sweep_order;
    let aabbs = &data.aabbs;
    for (i, &gi) in order.iter().enumerate() {
        let ai = &aabbs[gi as usize];
        let max_x = ai.maxs.x + 2.0 * inflate;
        for &gk in &order[i + 1..] {
            let ak = &aabbs[gk as usize];
            if ak.mins.x > max_x {
                break;
            }
            if ak.mins.y > ai.maxs.y + 2.0 * inflate
                || ai.mins.y > ak.maxs.y + 2.0 * inflate
                || ak.mins.z > ai.maxs.z + 2.0 * inflate
                || ai.mins.z > ak.maxs.z + 2.0 * inflate
            {
                continue;
            }
            let (a, b) = (GeometryId::new(gi as usize), GeometryId::new(gk as usize));
            if let Some(k) = pairs.find(a, b) {
                let pair = &pairs.pairs()[k];
                if pair_collides(geometry, data, pair)
                    && !on_collision(Collision {
                        pair: k,
                        a: pair.a,
                        b: pair.b,
                    })
                {
                    return;
                }
            }
        }
    }
}

/// Signed distances of every pair at the current placements, written into `out` (cleared
/// first; its capacity is reused, so only the first call allocates).
pub fn compute_distances(
    geometry: &GeometryModel,
    data: &GeometryData,
    pairs: &CollisionPairs,
    out: &mut Vec<PairDistance>,
) {
    out.clear();
    for (k, pair) in pairs.pairs().iter().enumerate() {
        let d = pair_signed_distance(geometry, data, pair);
        out.push(PairDistance {
            pair: k,
            signed_distance_m: d,
            colliding: pair_collides(geometry, data, pair),
        });
    }
}
