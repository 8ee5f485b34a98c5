//! The graph's `settings`: preplacement distance and guide, placement margin, transition
//! weights (by name pattern, `weights.rs`). Distances in metres; an invalid value is
//! reported and the default kept.

use super::checker::{valid, Checker};
use crate::ir::GraphSettings;
use crate::spec::diagnostic::{Code, Diagnostic};
use crate::spec::path::DocPath;
use crate::spec::task_file::TaskFile;

/// The graph settings of `file`, defaults where it says nothing.
pub(super) fn graph_settings(c: &mut Checker<'_>, file: &TaskFile) -> GraphSettings {
    let top = DocPath::root();
    let mut settings = GraphSettings::default();
    if let Some(s) = valid(&file.settings) {
        if let Some(d) = s.preplacement_distance {
            if d.is_finite() && d > 0.0 {
                settings.preplacement_distance = d;
            } else {
                c.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("preplacement_distance must be > 0 (m), found {d}"),
                    )
                    .with_label("not > 0"),
                    &top.key("settings").key("preplacement_distance"),
                );
            }
        }
        if let Some(g) = s.preplace_guide {
            settings.preplace_guide = g;
        }
        if let Some(weights) = &s.transition_weights {
            let path = top.key("settings").key("transition_weights");
            settings.transition_weights = c.transition_weights(weights, &path);
        }
        if let Some(m) = s.placement_margin {
            if m.is_finite() && m >= 0.0 {
                settings.placement_margin = m;
            } else {
                c.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("placement_margin must be >= 0 (m), found {m}"),
                    )
                    .with_label("negative"),
                    &top.key("settings").key("placement_margin"),
                );
            }
        }
    }
    settings
}
