//! `schemas/artifact.schema.json` is generated from [`Artifact`] with schemars; this test
//! fails when the checked-in file is stale. Regenerate with
//! `UPDATE_SCHEMA=1 cargo test -p agimus-runtime --test artifact_schema`.

use agimus_runtime::artifact::Artifact;

#[test]
fn artifact_schema_is_up_to_date() {
    let schema = schemars::schema_for!(Artifact);
    let mut text = serde_json::to_string_pretty(&schema).unwrap();
    text.push('\n');
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../schemas/artifact.schema.json"
    );
    if std::env::var_os("UPDATE_SCHEMA").is_some() {
        std::fs::write(path, &text).unwrap();
    }
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        on_disk == text,
        "schemas/artifact.schema.json is stale: rerun with UPDATE_SCHEMA=1"
    );
}
