//! Grasp-rule patterns: compilation as full-match regular expressions.
//!
//! A pattern `p` is compiled as `^(?:p)$`, so `box/h1` does not match `box/h10`; `""` as a
//! handle pattern means "holds nothing" and is not compiled. The rule semantics (applied
//! by the graph factory) are documented in [`crate::spec`].

use regex::Regex;

/// Compiles a pattern as a full-match regex; the error text is the regex crate's.
pub fn full_match_regex(pattern: &str) -> Result<Regex, String> {
    // Check the pattern alone first, so error positions refer to what the user wrote.
    regex::RegexBuilder::new(pattern)
        .size_limit(1 << 20)
        .build()
        .map_err(|e| e.to_string())?;
    regex::RegexBuilder::new(&format!("^(?:{pattern})$"))
        .size_limit(1 << 20)
        .build()
        .map_err(|e| e.to_string())
}

/// The names a pattern matches, in order.
pub fn matching<'a>(regex: &Regex, names: &'a [String]) -> Vec<&'a str> {
    names
        .iter()
        .filter(|n| regex.is_match(n))
        .map(String::as_str)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_match_whole_names_only() {
        let names = vec![
            "box/h1".to_string(),
            "box/h10".to_string(),
            "cup/h1".to_string(),
        ];
        let r = full_match_regex("box/h1").unwrap();
        assert_eq!(matching(&r, &names), vec!["box/h1"]);
        let r = full_match_regex(".*/h1").unwrap();
        assert_eq!(matching(&r, &names), vec!["box/h1", "cup/h1"]);
        // An alternation stays inside the anchors.
        let r = full_match_regex("box/h1|cup/h1").unwrap();
        assert_eq!(matching(&r, &names), vec!["box/h1", "cup/h1"]);
        assert!(full_match_regex("box/h[12").is_err());
    }
}
