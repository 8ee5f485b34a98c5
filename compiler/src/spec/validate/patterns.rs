//! Warnings about rule and `possible_grasps` patterns that select nothing.
//!
//! agimus matches a pattern against the **whole** qualified name (`^(?:p)$`); HPP's factory
//! uses Python's `re.match`, which only anchors at the start (a prefix match). A pattern
//! that selects nothing here but would select names as a prefix is the usual trace of a
//! script ported from HPP, and the warning says so. A handle pattern that matches the empty
//! name (`"^$"`, HPP's "holds nothing") selects the empty hand and is not warned about; nor
//! is a gripper pattern that matches the empty name (it selects no gripper on purpose).

use regex::RegexBuilder;

use super::{closest_names, Code, Diagnostic};

/// The warning for a (valid) pattern of `what` (`"gripper"` or `"handle"`) that matches
/// none of `names` as a whole name; `None` when it is meaningful anyway (a handle pattern
/// that selects the empty hand).
pub(super) fn no_match(what: &str, pattern: &str, names: &[String]) -> Option<Diagnostic> {
    let build = |anchored: String| {
        RegexBuilder::new(&anchored)
            .size_limit(1 << 20)
            .build()
            .ok()
    };
    // `""` / `"^$"`: a handle pattern naming the empty hand, a gripper pattern that selects
    // no gripper on purpose (HPP's `Rule([""], [""], True)` applies to every combination).
    if build(format!("^(?:{pattern})$")).is_some_and(|r| r.is_match("")) {
        return None;
    }
    let listed = |items: &[&str]| {
        items
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let prefix: Vec<&str> = build(format!("^(?:{pattern})"))
        .map(|r| {
            names
                .iter()
                .filter(|n| r.is_match(n))
                .map(String::as_str)
                .collect()
        })
        .unwrap_or_default();
    if !prefix.is_empty() {
        return Some(
            Diagnostic::warning(
                Code::PatternMatchesNothing,
                format!(
                    "pattern `{pattern}` matches no {what} as a whole name; HPP (`re.match`, a prefix match) would select {}",
                    listed(&prefix)
                ),
            )
            .with_label("matches nothing whole")
            .with_help(format!(
                "agimus matches whole names: write `{pattern}.*` to keep HPP's meaning"
            )),
        );
    }
    let all: Vec<&str> = names.iter().map(String::as_str).collect();
    Some(
        Diagnostic::warning(
            Code::PatternMatchesNothing,
            format!("pattern `{pattern}` matches no {what}"),
        )
        .with_label("matches nothing")
        .with_help(format!(
            "patterns match whole qualified names ({what}s: {})",
            if all.is_empty() {
                "none".to_string()
            } else {
                listed(&all)
            }
        ))
        .with_suggestions(closest_names(pattern, all)),
    )
}

#[cfg(test)]
mod tests {
    use super::no_match;

    fn names() -> Vec<String> {
        ["box/handle1", "box/handle2"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    #[test]
    fn the_empty_hand_pattern_is_quiet() {
        assert!(no_match("handle", "^$", &names()).is_none());
        assert!(no_match("handle", "", &names()).is_none());
    }

    #[test]
    fn a_prefix_only_match_names_hpp_and_the_fix() {
        let d = no_match("handle", "box/handle", &names()).expect("a warning");
        assert!(d.message.contains("HPP"), "{}", d.message);
        assert!(d.message.contains("`box/handle1`, `box/handle2`"));
        assert!(d.help.as_deref().unwrap_or("").contains("box/handle.*"));
        let d = no_match("handle", "cup/.*", &names()).expect("a warning");
        assert!(!d.message.contains("HPP"), "{}", d.message);
    }
}
