//! `schemas/plan.schema.json` is generated from [`Plan`] with schemars; this test fails when
//! the checked-in file is stale. Regenerate with
//! `UPDATE_SCHEMA=1 cargo test -p agimus-runtime --test plan_schema`. (That the plans the
//! examples produce validate against it is checked end to end in `tests/run_logs.rs`.)

use agimus_runtime::planner::Plan;

#[test]
fn plan_schema_is_up_to_date() {
    let schema = schemars::schema_for!(Plan);
    let mut text = serde_json::to_string_pretty(&schema).unwrap();
    text.push('\n');
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../schemas/plan.schema.json");
    if std::env::var_os("UPDATE_SCHEMA").is_some() {
        std::fs::write(path, &text).unwrap();
    }
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        on_disk == text,
        "schemas/plan.schema.json is stale: rerun with UPDATE_SCHEMA=1"
    );
}
