//! `schemas/task.schema.json` is what the types generate (run with `UPDATE_SCHEMAS=1` to
//! rewrite it), and it describes the examples' files.

use std::path::Path;

use agimus_compiler::spec::task_schema_json;

#[test]
fn task_schema_is_up_to_date() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../schemas/task.schema.json");
    let generated = task_schema_json();
    if std::env::var_os("UPDATE_SCHEMAS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == generated,
        "{} is stale: run `UPDATE_SCHEMAS=1 cargo test -p agimus-compiler --test spec_schema`",
        path.display()
    );
}

#[test]
fn schema_states_the_required_keys_and_closed_objects() {
    let schema: serde_json::Value = serde_json::from_str(&task_schema_json()).unwrap();
    let required: Vec<&str> = schema["required"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(required, vec!["version", "robots"]);
    assert_eq!(schema["additionalProperties"], false);
    let handle = &schema["$defs"]["HandleSpec"];
    assert_eq!(handle["additionalProperties"], false);
    let handle_required: Vec<&str> = handle["required"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(handle_required, vec!["link", "clearance"]);
    assert!(
        schema["properties"]["robots"]["additionalProperties"]["$ref"]
            .as_str()
            .unwrap()
            .ends_with("RobotSpec")
    );
}
