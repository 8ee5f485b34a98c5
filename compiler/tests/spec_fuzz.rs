//! Mutated and truncated task files never panic: loading yields either success or
//! diagnostics whose spans lie within the source, on character boundaries, whose
//! line/column agree with the span start, and which each carry a hint.

use std::path::Path;

use agimus_compiler::spec::{load_source, LoadOptions, SourceFile};
use proptest::prelude::*;

const GOOD: &str = include_str!("in/good.yaml");
const MANY: &str = include_str!("in/many_errors.yaml");

/// One edit of a text.
#[derive(Clone, Debug)]
enum Edit {
    DeleteBytes {
        at: usize,
        len: usize,
    },
    DeleteLine {
        line: usize,
    },
    SwapLines {
        a: usize,
        b: usize,
    },
    InsertKey {
        line: usize,
        indent: usize,
        key: String,
    },
    InsertText {
        at: usize,
        text: String,
    },
    Truncate {
        at: usize,
    },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0usize..2000, 1usize..20).prop_map(|(at, len)| Edit::DeleteBytes { at, len }),
        (0usize..60).prop_map(|line| Edit::DeleteLine { line }),
        (0usize..60, 0usize..60).prop_map(|(a, b)| Edit::SwapLines { a, b }),
        (0usize..60, 0usize..8, "[a-z_]{1,10}").prop_map(|(line, indent, key)| Edit::InsertKey {
            line,
            indent,
            key
        }),
        (
            0usize..2000,
            prop::sample::select(vec![
                ":",
                "- ",
                "{",
                "}",
                "[",
                "]",
                "\"",
                "'",
                "&a ",
                "*a",
                "\t",
                "é",
                "\n",
                " #",
                "---\n",
                "? ",
                "!!str ",
                ",",
                "\u{0}",
                "\u{1b}[1m",
                "\u{7f}",
                "nan",
                "1e300",
                ".inf",
                "-1",
                "&b [*b, *b]",
                "*b",
                "\"\\x07\"",
                "\u{feff}",
            ])
        )
            .prop_map(|(at, t)| Edit::InsertText {
                at,
                text: t.to_string()
            }),
        (0usize..2000).prop_map(|at| Edit::Truncate { at }),
    ]
}

fn floor_boundary(s: &str, at: usize) -> usize {
    let mut at = at.min(s.len());
    while !s.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(text: &str, e: &Edit) -> String {
    let mut lines: Vec<String> = text.split_inclusive('\n').map(str::to_string).collect();
    match e {
        Edit::DeleteBytes { at, len } => {
            let a = floor_boundary(text, *at);
            let b = floor_boundary(text, a + len);
            format!("{}{}", &text[..a], &text[b..])
        }
        Edit::DeleteLine { line } => {
            if !lines.is_empty() {
                let n = lines.len();
                lines.remove(line % n);
            }
            lines.concat()
        }
        Edit::SwapLines { a, b } => {
            if !lines.is_empty() {
                let n = lines.len();
                lines.swap(a % n, b % n);
            }
            lines.concat()
        }
        Edit::InsertKey { line, indent, key } => {
            let n = lines.len() + 1;
            lines.insert(line % n, format!("{}{key}: 1\n", " ".repeat(*indent)));
            lines.concat()
        }
        Edit::InsertText { at, text: t } => {
            let a = floor_boundary(text, *at);
            format!("{}{t}{}", &text[..a], &text[a..])
        }
        Edit::Truncate { at } => text[..floor_boundary(text, *at)].to_string(),
    }
}

fn check(text: &str) {
    let source = SourceFile::new(Path::new("tests/in/mutated.yaml"), text.to_string());
    let options = LoadOptions {
        package_paths: Vec::new(),
        use_environment: false,
        xacro: None,
    };
    let diagnostics = match load_source(&source, &options) {
        Ok((_, warnings)) => warnings,
        Err(d) => {
            assert!(d.iter().any(|d| d.is_error()), "failure without an error");
            d
        }
    };
    for d in &diagnostics {
        let span = d
            .span
            .unwrap_or_else(|| panic!("diagnostic without a span: {d:?}"));
        assert!(span.start <= span.end && span.end <= text.len(), "{d:?}");
        assert!(
            text.is_char_boundary(span.start) && text.is_char_boundary(span.end),
            "{d:?}"
        );
        let (line, column) = (d.line.unwrap(), d.column.unwrap());
        assert!(line >= 1 && column >= 1);
        let line_start: usize = text
            .split_inclusive('\n')
            .take(line - 1)
            .map(str::len)
            .sum();
        assert!(line_start <= span.start, "{d:?}");
        assert_eq!(
            text[line_start..span.start].chars().count() + 1,
            column,
            "{d:?}"
        );
        assert!(!text[line_start..span.start].contains('\n'), "{d:?}");
        assert!(
            d.help.as_deref().is_some_and(|h| !h.is_empty()),
            "diagnostic without a hint: {d:?}"
        );
    }
    let _ = agimus_compiler::spec::render_plain(&diagnostics);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha, rng_seed: prop::test_runner::RngSeed::Fixed(0x5eed_7a5c), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_good_file_never_panics(edits in prop::collection::vec(edit(), 1..4)) {
        let mut text = GOOD.to_string();
        for e in &edits {
            text = apply(&text, e);
        }
        check(&text);
    }

    #[test]
    fn mutated_bad_file_never_panics(edits in prop::collection::vec(edit(), 1..4)) {
        let mut text = MANY.to_string();
        for e in &edits {
            text = apply(&text, e);
        }
        check(&text);
    }
}

#[test]
fn every_truncation_of_the_good_file_is_handled() {
    for at in (0..GOOD.len()).step_by(7) {
        check(&GOOD[..floor_boundary(GOOD, at)]);
    }
}
