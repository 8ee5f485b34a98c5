//! The JSON Schema of the task file, generated from [`TaskFile`] with schemars.
//!
//! Checked in as `schemas/task.schema.json` (editors use it through
//! `# yaml-language-server: $schema=...`); a test fails when the file is stale.

use super::task_file::TaskFile;

/// The task-file JSON Schema, pretty-printed, with a trailing newline.
pub fn task_schema_json() -> String {
    let schema = schemars::schema_for!(TaskFile);
    let mut text = serde_json::to_string_pretty(&schema).unwrap_or_default();
    text.push('\n');
    text
}
