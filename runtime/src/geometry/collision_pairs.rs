//! [`CollisionPairs`]: the geometry pairs checked in one state of the constraint graph, each
//! with its margin, built from a base set ([`CollisionPairs::base`]) and per-state
//! [`PairExclusions`].
//!
//! Conventions: a pair `(a, b)` has `a < b`. Its margin `margin_m` (m) decides what counts
//! as a collision: the pair collides when the signed distance (negative = penetration
//! depth) between the two shapes is **below** `margin_m`. `margin_m = 0` is plain
//! intersection; `margin_m > 0` is a security margin; `margin_m < 0` allows contact with a
//! penetration up to `-margin_m` (an object resting on a surface).
//!
//! The base set is every pair of geometries minus
//! 1. pairs on the same joint (rigidly linked: one link, links merged by fixed joints, or both
//!    fixed in the world, e.g. the environment and a fixed-base robot's base),
//! 2. adjacent links of one body (one is moved by the joint whose parent moves the other),
//! 3. link pairs disabled by an SRDF.

use super::{GeometryError, GeometryId, GeometryModel};
use crate::model::Model;

/// Marks "no pair" in the pair lookup table.
const NO_PAIR: u32 = u32::MAX;

/// One checked pair of geometries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionPair {
    /// First geometry (the smaller id).
    pub a: GeometryId,
    /// Second geometry.
    pub b: GeometryId,
    /// The pair collides when its signed distance is below this (m); see the module doc.
    pub margin_m: f64,
}

/// Selects geometries by the body, link or geometry they belong to (system names).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum GeometrySelector {
    /// Every geometry of a body (robot, object, environment), by body name.
    Body(String),
    /// Every geometry of a link, by link frame name `<body>/<link>`.
    Link(String),
    /// One geometry, by name.
    Geometry(String),
}

/// A pair of selections allowed to touch: their pairs get `margin_m = -allowed_penetration_m`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactAllowance {
    /// One side (e.g. the placed object).
    pub a: GeometrySelector,
    /// The other side (e.g. the supporting surface's link).
    pub b: GeometrySelector,
    /// Penetration tolerated before the contact counts as a collision (m, ≥ 0).
    pub allowed_penetration_m: f64,
}

/// State-dependent changes to a base pair set.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PairExclusions {
    /// Pairs removed (e.g. a held object and its gripper's links).
    pub excluded: Vec<(GeometrySelector, GeometrySelector)>,
    /// Pairs allowed to touch (e.g. a placed object and its support).
    pub contacts: Vec<ContactAllowance>,
}

/// The set of pairs checked in one state, with a constant-time pair lookup.
#[derive(Clone, Debug)]
pub struct CollisionPairs {
    pairs: Vec<CollisionPair>,
    /// `lookup[a * n + b]` = index of pair (a, b) in `pairs` (a < b), or `NO_PAIR`.
    lookup: Vec<u32>,
    n: usize,
    max_margin_m: f64,
}

impl CollisionPairs {
    /// The base set of `geometry` for `model` (see the module doc), all with margin 0.
    pub fn base(model: &Model, geometry: &GeometryModel) -> CollisionPairs {
        let objects = geometry.objects();
        let mut pairs = Vec::new();
        for (ia, a) in objects.iter().enumerate() {
            for (ib, b) in objects.iter().enumerate().skip(ia + 1) {
                if a.parent_joint == b.parent_joint {
                    continue;
                }
                let parent_of =
                    |j: Option<crate::model::JointId>| j.and_then(|j| geometry.joint_parent(j));
                let adjacent = (a.parent_joint.is_some()
                    && parent_of(a.parent_joint) == b.parent_joint)
                    || (b.parent_joint.is_some() && parent_of(b.parent_joint) == a.parent_joint);
                if adjacent && a.body == b.body {
                    continue;
                }
                if model.is_collision_disabled(a.link, b.link) {
                    continue;
                }
                pairs.push(CollisionPair {
                    a: GeometryId::new(ia),
                    b: GeometryId::new(ib),
                    margin_m: 0.0,
                });
            }
        }
        CollisionPairs::from_pairs(objects.len(), pairs)
    }

    fn from_pairs(n: usize, pairs: Vec<CollisionPair>) -> CollisionPairs {
        let mut lookup = vec![NO_PAIR; n * n];
        for (k, p) in pairs.iter().enumerate() {
            lookup[p.a.index() * n + p.b.index()] = k as u32;
        }
        let max_margin_m = pairs.iter().map(|p| p.margin_m).fold(0.0, f64::max);
        CollisionPairs {
            pairs,
            lookup,
            n,
            max_margin_m,
        }
    }

    /// This set with `exclusions` applied: excluded pairs removed, contact pairs given their
    /// negative margin. Names are resolved against `model` and `geometry`.
    pub fn with_exclusions(
        &self,
        model: &Model,
        geometry: &GeometryModel,
        exclusions: &PairExclusions,
    ) -> Result<CollisionPairs, GeometryError> {
        let mut removed = vec![false; self.pairs.len()];
        let mut pairs = self.pairs.clone();
        for (sa, sb) in &exclusions.excluded {
            let ma = select(model, geometry, sa)?;
            let mb = select(model, geometry, sb)?;
            for (k, p) in self.pairs.iter().enumerate() {
                if matches_pair(&ma, &mb, p) {
                    removed[k] = true;
                }
            }
        }
        for contact in &exclusions.contacts {
            let depth = contact.allowed_penetration_m;
            if !depth.is_finite() || depth < 0.0 {
                return Err(GeometryError::InvalidMargin { margin_m: depth });
            }
            let ma = select(model, geometry, &contact.a)?;
            let mb = select(model, geometry, &contact.b)?;
            for p in pairs.iter_mut() {
                if matches_pair(&ma, &mb, p) {
                    p.margin_m = -depth;
                }
            }
        }
        let kept = pairs
            .into_iter()
            .zip(removed)
            .filter_map(|(p, r)| (!r).then_some(p))
            .collect();
        Ok(CollisionPairs::from_pairs(self.n, kept))
    }

    /// This set with every pair's margin raised to at least `security_margin_m` (m, ≥ 0);
    /// contact pairs (negative margins) are left as they are.
    pub fn with_security_margin(
        &self,
        security_margin_m: f64,
    ) -> Result<CollisionPairs, GeometryError> {
        if !security_margin_m.is_finite() || security_margin_m < 0.0 {
            return Err(GeometryError::InvalidMargin {
                margin_m: security_margin_m,
            });
        }
        let pairs = self
            .pairs
            .iter()
            .map(|p| CollisionPair {
                margin_m: if p.margin_m < 0.0 {
                    p.margin_m
                } else {
                    p.margin_m.max(security_margin_m)
                },
                ..*p
            })
            .collect();
        Ok(CollisionPairs::from_pairs(self.n, pairs))
    }

    /// The pairs.
    #[inline]
    pub fn pairs(&self) -> &[CollisionPair] {
        &self.pairs
    }

    /// Number of pairs.
    #[inline]
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Index (in [`CollisionPairs::pairs`]) of the pair of geometries `a` and `b`, in either
    /// order, if it is checked.
    #[inline]
    pub fn find(&self, a: GeometryId, b: GeometryId) -> Option<usize> {
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        if b.index() >= self.n {
            return None;
        }
        let k = self.lookup[a.index() * self.n + b.index()];
        (k != NO_PAIR).then_some(k as usize)
    }

    /// Whether the pair of `a` and `b` is checked.
    #[inline]
    pub fn contains(&self, a: GeometryId, b: GeometryId) -> bool {
        self.find(a, b).is_some()
    }

    /// The largest margin of the set, or 0 if none is positive (m).
    #[inline]
    pub fn max_margin_m(&self) -> f64 {
        self.max_margin_m
    }

    /// Number of geometries of the model the set was built for.
    #[inline]
    pub(crate) fn geometry_count(&self) -> usize {
        self.n
    }
}

fn matches_pair(ma: &[bool], mb: &[bool], p: &CollisionPair) -> bool {
    let (a, b) = (p.a.index(), p.b.index());
    (ma[a] && mb[b]) || (ma[b] && mb[a])
}

/// Marks the geometries a selector selects; errors on unknown names.
fn select(
    model: &Model,
    geometry: &GeometryModel,
    selector: &GeometrySelector,
) -> Result<Vec<bool>, GeometryError> {
    let objects = geometry.objects();
    match selector {
        GeometrySelector::Body(name) => {
            let body = model
                .body_id(name)
                .ok_or_else(|| GeometryError::UnknownBody { body: name.clone() })?;
            Ok(objects.iter().map(|o| o.body == body).collect())
        }
        GeometrySelector::Link(name) => {
            let frame = model
                .frame_id(name)
                .ok_or_else(|| GeometryError::UnknownLink { link: name.clone() })?;
            let link = model.frame(frame).link;
            Ok(objects.iter().map(|o| o.link == link).collect())
        }
        GeometrySelector::Geometry(name) => {
            let id = geometry
                .geometry_id(name)
                .ok_or_else(|| GeometryError::UnknownGeometry {
                    geometry: name.clone(),
                })?;
            Ok((0..objects.len()).map(|i| i == id.index()).collect())
        }
    }
}
