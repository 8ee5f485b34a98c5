//! [`ConfigurationValidator`]: collision checking of one configuration for the pair set of
//! a graph state: forward kinematics, world placements of the geometries, then
//! [`first_collision`] (or all collisions, or all distances).
//!
//! Conventions: `q` has length `model.nq()`; distances in metres. The validator owns its
//! [`Data`] and [`GeometryData`]; after [`ConfigurationValidator::new`] no call allocates
//! (except output vectors growing on first use).

use crate::geometry::{
    all_collisions, compute_distances, first_collision, Collision, CollisionPairs, GeometryData,
    GeometryModel, PairDistance,
};
use crate::model::{forward_kinematics, Data, Model};

/// Scratch of configuration validation for one model and geometry model.
#[derive(Clone, Debug)]
pub struct ConfigurationValidator {
    data: Data,
    geometry_data: GeometryData,
}

impl ConfigurationValidator {
    /// Allocates the scratch.
    pub fn new(model: &Model, geometry: &GeometryModel) -> ConfigurationValidator {
        ConfigurationValidator {
            data: Data::new(model),
            geometry_data: GeometryData::new(geometry),
        }
    }

    /// Places the geometries for configuration `q` (forward kinematics included).
    ///
    /// # Panics
    /// If `q.len() != model.nq()` or the validator was made for another model.
    pub fn place(&mut self, model: &Model, geometry: &GeometryModel, q: &[f64]) {
        forward_kinematics(model, &mut self.data, q);
        self.geometry_data.update_placements(geometry, &self.data);
    }

    /// `Ok(())` if `q` is collision-free for `pairs`, else the first colliding pair found.
    pub fn validate(
        &mut self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        q: &[f64],
    ) -> Result<(), Collision> {
        self.place(model, geometry, q);
        match first_collision(geometry, &self.geometry_data, pairs) {
            Some(c) => Err(c),
            None => Ok(()),
        }
    }

    /// Every colliding pair of `q` for `pairs`, into `out` (cleared first); returns how many.
    pub fn colliding_pairs(
        &mut self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        q: &[f64],
        out: &mut Vec<Collision>,
    ) -> usize {
        self.place(model, geometry, q);
        all_collisions(geometry, &self.geometry_data, pairs, out)
    }

    /// Signed distance of every pair of `pairs` at `q`, into `out` (cleared first).
    pub fn distances(
        &mut self,
        model: &Model,
        geometry: &GeometryModel,
        pairs: &CollisionPairs,
        q: &[f64],
        out: &mut Vec<PairDistance>,
    ) {
        self.place(model, geometry, q);
        compute_distances(geometry, &self.geometry_data, pairs, out);
    }

    /// The geometry placements of the last configuration placed.
    #[inline]
    pub fn geometry_data(&self) -> &GeometryData {
        &self.geometry_data
    }

    /// The kinematic data of the last configuration placed.
    #[inline]
    pub fn data(&self) -> &Data {
        &self.data
    }
}
