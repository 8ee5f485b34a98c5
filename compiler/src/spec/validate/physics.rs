//! An object's `physics`: friction (>= 0), restitution (in [0, 1]) and the grasp break
//! force (N, > 0) the simulated world uses; absent keys keep the simulation's defaults.

use super::{Checker, Code, Diagnostic, DocPath};
use crate::spec::task_file::PhysicsSpec;
use agimus_runtime::artifact::ObjectPhysics;

impl Checker<'_> {
    /// The physical parameters written at `path`, `None` (reported) when one is out of its
    /// range.
    pub(super) fn physics(&mut self, spec: &PhysicsSpec, path: &DocPath) -> Option<ObjectPhysics> {
        let mut ok = true;
        let mut check =
            |c: &mut Self, value: Option<f64>, key: &str, valid: fn(f64) -> bool, range: &str| {
                if let Some(v) = value {
                    if !(v.is_finite() && valid(v)) {
                        c.report(
                            Diagnostic::error(
                                Code::InvalidValue,
                                format!("`{key}` must be {range}, found {v}"),
                            )
                            .with_label("out of range"),
                            &path.key(key),
                        );
                        ok = false;
                    }
                }
            };
        check(
            self,
            spec.friction,
            "friction",
            |v| v >= 0.0,
            "a coefficient >= 0",
        );
        check(
            self,
            spec.restitution,
            "restitution",
            |v| (0.0..=1.0).contains(&v),
            "in [0, 1]",
        );
        check(
            self,
            spec.grasp_break_force,
            "grasp_break_force",
            |v| v > 0.0,
            "a force > 0 (N)",
        );
        ok.then_some(ObjectPhysics {
            friction: spec.friction,
            restitution: spec.restitution,
            grasp_break_force_n: spec.grasp_break_force,
        })
    }
}
