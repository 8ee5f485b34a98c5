//! "Did you mean ...": the closest known names to a misspelt one, for every message that
//! names an unknown joint, frame, state or key (the task file's diagnostics, a ROS 2 goal).
//!
//! Closeness is the Damerau-Levenshtein edit distance (a transposition counts once), with a
//! case-insensitive comparison first; a name is offered when it is within a third of the
//! longer length (at least 2 edits) or when one name contains the other.

/// At most three known names closest to `name`, best first (ties in the given order).
pub fn closest_names<'a, I>(name: &str, known: I) -> Vec<String>
where
    I: IntoIterator<Item = &'a str>,
{
    let lower = name.to_lowercase();
    let mut scored: Vec<(usize, usize, &str)> = Vec::new();
    for (order, candidate) in known.into_iter().enumerate() {
        if candidate == name || scored.iter().any(|(_, _, c)| *c == candidate) {
            continue;
        }
        let cand_lower = candidate.to_lowercase();
        let distance = strsim::damerau_levenshtein(&lower, &cand_lower);
        let longest = lower.chars().count().max(cand_lower.chars().count());
        let allowed = (longest / 3).max(2);
        let contains = !lower.is_empty()
            && lower.len() >= 3
            && (cand_lower.contains(&lower) || lower.contains(&cand_lower));
        if distance <= allowed || contains {
            scored.push((distance, order, candidate));
        }
    }
    scored.sort();
    scored
        .into_iter()
        .take(3)
        .map(|(_, _, c)| c.to_string())
        .collect()
}

/// A help text "did you mean `a`, `b` or `c`?", or `None` without candidates.
pub fn did_you_mean(candidates: &[String]) -> Option<String> {
    match candidates {
        [] => None,
        [one] => Some(format!("did you mean `{one}`?")),
        [init @ .., last] => {
            let init: Vec<String> = init.iter().map(|c| format!("`{c}`")).collect();
            Some(format!("did you mean {} or `{last}`?", init.join(", ")))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offers_close_names_best_first() {
        let known = ["base_link", "gripper_link", "tool0", "wrist_3_link"];
        assert_eq!(closest_names("base_lnik", known), vec!["base_link"]);
        assert_eq!(closest_names("wrist3_link", known), vec!["wrist_3_link"]);
        assert!(closest_names("zzzzzz", known).is_empty());
        assert_eq!(
            did_you_mean(&["a".into(), "b".into(), "c".into()]).unwrap(),
            "did you mean `a`, `b` or `c`?"
        );
    }
}
