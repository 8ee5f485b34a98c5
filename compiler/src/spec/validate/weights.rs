//! `settings.transition_weights`: (pattern, weight) entries, HPP's `graph.setWeight` by
//! name pattern. A pattern is a full-match regular expression on transition names (checked
//! here; which transitions it selects is the factory's business, since the names exist only
//! once the graph is built); a weight is an integer in [0, 100].

use super::checker::regex_error;
use super::{Checker, Code, Diagnostic, DocPath};
use crate::spec::rules::full_match_regex;
use crate::spec::task_file::TransitionWeightSpec;

/// The largest weight (the planner draws among a state's transitions by weight).
const MAX_WEIGHT: i64 = 100;

impl Checker<'_> {
    /// The valid entries of `weights` (the others reported).
    pub(super) fn transition_weights(
        &mut self,
        weights: &[TransitionWeightSpec],
        path: &DocPath,
    ) -> Vec<(String, i8)> {
        let mut out = Vec::with_capacity(weights.len());
        for (i, w) in weights.iter().enumerate() {
            let entry = path.index(i);
            let pattern_ok = match full_match_regex(&w.transitions) {
                Ok(_) => true,
                Err(e) => {
                    self.report(regex_error(&w.transitions, &e), &entry.key("transitions"));
                    false
                }
            };
            let weight_ok = (0..=MAX_WEIGHT).contains(&w.weight);
            if !weight_ok {
                self.report(
                    Diagnostic::error(
                        Code::InvalidValue,
                        format!("a transition weight is an integer in [0, {MAX_WEIGHT}], found {}", w.weight),
                    )
                    .with_label("out of range")
                    .with_help("0: never chosen to extend a state (still used to connect); larger: chosen more often"),
                    &entry.key("weight"),
                );
            }
            if pattern_ok && weight_ok {
                out.push((w.transitions.clone(), w.weight as i8));
            }
        }
        out
    }
}
