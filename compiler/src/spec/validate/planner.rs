//! The `planner:` section: the settings an HPP script gives its problem solver
//! (`setErrorThreshold`, `setMaxIterProjection`, `setMaxIterPathPlanning`, the step of the
//! progressive path projector) and how much the search follows shortest state sequences,
//! carried to the planner through the artifact.

use super::{Checker, Code, Diagnostic, DocPath};
use crate::ir::PlannerIr;
use crate::spec::task_file::PlannerSpec;

/// Checks the planner settings; an invalid value is reported and left at the default.
pub(super) fn planner_settings(c: &mut Checker<'_>, spec: Option<&PlannerSpec>) -> PlannerIr {
    let mut out = PlannerIr::default();
    let Some(spec) = spec else {
        return out;
    };
    let path = DocPath::root().key("planner");
    let positive = |c: &mut Checker<'_>, key: &str, value: Option<f64>, unit: &str| {
        let v = value?;
        if v.is_finite() && v > 0.0 {
            return Some(v);
        }
        c.report(
            Diagnostic::error(
                Code::InvalidValue,
                format!("{key} must be > 0 ({unit}), found {v}"),
            )
            .with_label("not > 0"),
            &path.key(key),
        );
        None
    };
    out.error_threshold = positive(c, "error_threshold", spec.error_threshold, "m and rad");
    out.path_projection_step = positive(
        c,
        "path_projection_step",
        spec.path_projection_step,
        "configuration-space distance",
    );
    let mut unit_interval = |key: &str, value: Option<f64>, what: &str| {
        value.and_then(|v| {
            if (0.0..=1.0).contains(&v) {
                return Some(v);
            }
            c.report(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("{key} is a {what}, from 0 to 1, found {v}"),
                )
                .with_label("not in [0, 1]"),
                &path.key(key),
            );
            None
        })
    };
    out.state_guidance = unit_interval("state_guidance", spec.state_guidance, "probability");
    out.sequence_walk = unit_interval("sequence_walk", spec.sequence_walk, "share of the budgets");
    for (key, value, slot) in [
        (
            "max_projection_iterations",
            spec.max_projection_iterations,
            &mut out.max_projection_iterations,
        ),
        (
            "max_iterations",
            spec.max_iterations,
            &mut out.max_iterations,
        ),
    ] {
        match value {
            Some(0) => c.report(
                Diagnostic::error(Code::InvalidValue, format!("{key} must be at least 1"))
                    .with_label("zero"),
                &path.key(key),
            ),
            v => *slot = v,
        }
    }
    out
}
