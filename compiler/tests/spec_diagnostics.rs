//! Bad task files: every one yields the expected diagnostic (code, line, column and the
//! suggested name, checked in code against positions counted by hand in the input), and the
//! whole rendered no-colour report is kept as an insta snapshot.

use std::path::Path;

use agimus_compiler::spec::{load, render_plain, Code, Diagnostic, LoadOptions, Severity};

/// One expected diagnostic: code, 1-based line and column, a suggestion it must offer.
struct Expect {
    code: Code,
    line: usize,
    column: usize,
    suggestion: Option<&'static str>,
}

const fn at(code: Code, line: usize, column: usize) -> Expect {
    Expect {
        code,
        line,
        column,
        suggestion: None,
    }
}

const fn suggest(code: Code, line: usize, column: usize, name: &'static str) -> Expect {
    Expect {
        code,
        line,
        column,
        suggestion: Some(name),
    }
}

fn options() -> LoadOptions {
    LoadOptions {
        package_paths: vec!["tests/in/packages".into()],
        use_environment: false,
        xacro: None,
    }
}

/// Loads `tests/in/<name>.yaml`; returns all diagnostics and whether loading succeeded.
fn diagnostics(name: &str) -> (Vec<Diagnostic>, bool) {
    let path = format!("tests/in/{name}.yaml");
    match load(Path::new(&path), &options()) {
        Ok((_, warnings)) => (warnings, true),
        Err(d) => (d, false),
    }
}

fn check(name: &str, succeeds: bool, expected: &[Expect]) {
    let (diags, ok) = diagnostics(name);
    let text = render_plain(&diags);
    assert_eq!(ok, succeeds, "{name}: load succeeded = {ok}\n{text}");
    for e in expected {
        let found = diags
            .iter()
            .find(|d| d.code == e.code && d.line == Some(e.line) && d.column == Some(e.column));
        let Some(d) = found else {
            panic!(
                "{name}: no {} at {}:{}\n{text}\n{diags:#?}",
                e.code, e.line, e.column
            );
        };
        if let Some(s) = e.suggestion {
            assert!(
                d.suggestions.iter().any(|x| x == s),
                "{name}: {s} not suggested: {:?}",
                d.suggestions
            );
            assert!(
                d.help
                    .as_deref()
                    .unwrap_or("")
                    .contains(&format!("did you mean `{s}`")),
                "{name}: {:?}",
                d.help
            );
        }
        // Spans lie in the file and start where line/column say.
        let span = d.span.expect("placed");
        let source = std::fs::read_to_string(format!("tests/in/{name}.yaml")).unwrap();
        assert!(span.end <= source.len());
        let line_start: usize = source
            .split_inclusive('\n')
            .take(e.line - 1)
            .map(str::len)
            .sum();
        assert_eq!(
            source[line_start..span.start].chars().count() + 1,
            e.column,
            "{name}"
        );
    }
    insta::assert_snapshot!(name, text);
}

#[test]
fn yaml_syntax() {
    let (diags, ok) = diagnostics("yaml_syntax");
    assert!(!ok);
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].code, Code::YamlSyntax);
    assert_eq!(diags[0].line, Some(5));
    check("yaml_syntax", false, &[]);
}

#[test]
fn duplicate_key() {
    check("duplicate_key", false, &[at(Code::DuplicateKey, 6, 5)]);
}

#[test]
fn unknown_key() {
    check(
        "unknown_key",
        false,
        &[
            suggest(Code::UnknownKey, 2, 1, "robots"),
            suggest(Code::UnknownKey, 7, 28, "clearance"),
            at(Code::MissingField, 7, 14),
        ],
    );
}

#[test]
fn invalid_type() {
    check("invalid_type", false, &[at(Code::InvalidType, 6, 39)]);
}

#[test]
fn missing_field() {
    check("missing_field", false, &[at(Code::MissingField, 9, 7)]);
}

#[test]
fn unsupported_version() {
    check(
        "unsupported_version",
        false,
        &[at(Code::UnsupportedVersion, 1, 10)],
    );
}

#[test]
fn missing_file() {
    check("missing_file", false, &[at(Code::MissingFile, 5, 11)]);
}

#[test]
fn unresolved_package() {
    check(
        "unresolved_package",
        false,
        &[at(Code::UnresolvedPackage, 4, 11)],
    );
}

#[test]
fn xacro_file() {
    check(
        "xacro_file",
        false,
        &[at(Code::XacroFile, 4, 11), at(Code::XacroFile, 6, 11)],
    );
}

#[test]
fn unknown_link() {
    check(
        "unknown_link",
        false,
        &[suggest(Code::UnknownLink, 8, 20, "base_link")],
    );
}

#[test]
fn unknown_joint() {
    check(
        "unknown_joint",
        false,
        &[suggest(Code::UnknownJoint, 6, 54, "finger_joint")],
    );
}

#[test]
fn duplicate_body() {
    check("duplicate_body", false, &[at(Code::DuplicateName, 5, 3)]);
}

#[test]
fn duplicate_frame() {
    check("duplicate_frame", false, &[at(Code::DuplicateName, 10, 7)]);
}

#[test]
fn srdf_conflict() {
    check(
        "srdf_conflict",
        false,
        &[at(Code::ConflictingDefinition, 7, 7)],
    );
}

#[test]
fn invalid_regex() {
    check("invalid_regex", false, &[at(Code::InvalidRegex, 7, 25)]);
}

#[test]
fn pattern_matches_nothing() {
    check(
        "pattern_matches_nothing",
        true,
        &[
            suggest(Code::PatternMatchesNothing, 7, 15, "arm/hand"),
            suggest(Code::PatternMatchesNothing, 8, 25, "box/top"),
        ],
    );
    let (diags, _) = diagnostics("pattern_matches_nothing");
    assert!(diags.iter().all(|d| d.severity == Severity::Warning));
}

#[test]
fn polygon_too_few_points() {
    check(
        "polygon_too_few_points",
        false,
        &[at(Code::DegeneratePolygon, 8, 39)],
    );
}

#[test]
fn polygon_not_planar() {
    let (diags, _) = diagnostics("polygon_not_planar");
    let d = diags
        .iter()
        .find(|d| d.code == Code::NonPlanarPolygon)
        .expect("non-planar reported");
    // The lifted corner (index 2) is the farthest from the mean plane.
    assert_eq!(
        d.path.as_deref(),
        Some("environment.table.contacts.top.polygon[2]")
    );
    check("polygon_not_planar", false, &[]);
}

#[test]
fn polygon_not_convex() {
    check(
        "polygon_not_convex",
        false,
        &[at(Code::NonConvexPolygon, 13, 13)],
    );
}

#[test]
fn non_unit_quaternion() {
    check(
        "non_unit_quaternion",
        true,
        &[at(Code::NonUnitQuaternion, 5, 46)],
    );
}

#[test]
fn unknown_initial_joint() {
    check(
        "unknown_initial_joint",
        false,
        &[
            suggest(Code::UnknownJoint, 8, 7, "arm/elbow_joint"),
            suggest(Code::UnknownJoint, 9, 7, "arm/elbow_joint"),
        ],
    );
}

#[test]
fn out_of_limits() {
    check("out_of_limits", false, &[at(Code::OutOfLimits, 7, 24)]);
}

#[test]
fn unknown_goal_grasp() {
    check(
        "unknown_goal_grasp",
        false,
        &[
            suggest(Code::UnknownGripper, 9, 7, "arm/hand"),
            suggest(Code::UnknownHandle, 10, 17, "box/top"),
        ],
    );
}

#[test]
fn unknown_body_pose() {
    check(
        "unknown_body_pose",
        false,
        &[suggest(Code::UnknownBody, 9, 7, "box")],
    );
}

#[test]
fn unknown_group_state() {
    check(
        "unknown_group_state",
        false,
        &[suggest(Code::UnknownGroupState, 6, 25, "home")],
    );
}

#[test]
fn many_errors_are_all_reported() {
    check(
        "many_errors",
        false,
        &[
            at(Code::InvalidValue, 6, 17),
            suggest(Code::UnknownLink, 8, 18, "tool0"),
            at(Code::InvalidValue, 9, 36),
            at(Code::InvalidValue, 14, 62),
            at(Code::InvalidValue, 15, 46),
            at(Code::InvalidRegex, 17, 23),
            at(Code::InvalidType, 18, 39),
        ],
    );
}

#[test]
fn json_form_has_the_place_and_code() {
    let (diags, _) = diagnostics("unknown_link");
    let json = serde_json::to_value(&diags[0]).unwrap();
    assert_eq!(json["code"], "agimus::spec::unknown_link");
    assert_eq!(json["severity"], "error");
    assert_eq!(json["line"], 8);
    assert_eq!(json["column"], 20);
    assert_eq!(json["path"], "objects.box.handles.side.link");
    assert_eq!(json["suggestions"][0], "base_link");
    assert_eq!(json["snippet"], "base_lnik");
    assert_eq!(json["file"], "tests/in/unknown_link.yaml");
}

#[test]
fn physics_and_transition_weights_out_of_range() {
    check(
        "bad_physics",
        false,
        &[
            at(Code::InvalidValue, 21, 25),
            at(Code::InvalidValue, 21, 44),
            at(Code::InvalidValue, 21, 68),
            at(Code::InvalidValue, 33, 46),
            at(Code::InvalidRegex, 34, 21),
        ],
    );
}

#[test]
fn planner_settings_out_of_range() {
    check(
        "bad_planner",
        false,
        &[
            at(Code::InvalidValue, 33, 19),
            at(Code::InvalidValue, 34, 18),
        ],
    );
}

#[test]
fn contact_off_geometry() {
    check(
        "contact_off_geometry",
        true,
        &[
            at(Code::ContactOffGeometry, 12, 9),
            at(Code::ContactOffGeometry, 19, 9),
        ],
    );
}

#[test]
fn bad_collision() {
    check(
        "bad_collision",
        false,
        &[
            suggest(Code::InvalidValue, 11, 14, "convex_hull"),
            suggest(Code::UnknownLink, 12, 25, "fore_link"),
            at(Code::InvalidValue, 13, 35),
            at(Code::InvalidValue, 13, 49),
            at(Code::InvalidValue, 13, 63),
        ],
    );
}

#[test]
fn initial_state_refused() {
    // The rules refuse `free` and the problem starts there (no `initial.grasps`): the
    // refusing rule is pointed at.
    check(
        "initial_state_refused",
        false,
        &[at(Code::InvalidValue, 7, 5)],
    );
}

#[test]
fn goal_state_refused() {
    check("goal_state_refused", false, &[at(Code::InvalidValue, 7, 5)]);
}

#[test]
fn initial_state_no_rule() {
    // No rule applies to the initial grasps: they are pointed at.
    check(
        "initial_state_no_rule",
        false,
        &[at(Code::InvalidValue, 10, 13)],
    );
}

#[test]
fn unknown_initial_grasp() {
    check(
        "unknown_initial_grasp",
        false,
        &[
            suggest(Code::UnknownGripper, 9, 7, "arm/hand"),
            suggest(Code::UnknownHandle, 10, 17, "box/top"),
        ],
    );
}

#[test]
fn free_refused_start_held_is_valid() {
    // Only `free` is refused, and the problem neither starts nor ends there.
    let (diags, ok) = diagnostics("free_refused_start_held");
    assert!(ok, "{}", render_plain(&diags));
    assert!(diags.is_empty(), "{}", render_plain(&diags));
}
