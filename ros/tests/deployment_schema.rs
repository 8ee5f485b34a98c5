//! `schemas/deployment.schema.json` is what the deployment types generate (run with
//! `UPDATE_SCHEMAS=1` to rewrite it), closed (a misspelt key is not valid), and the
//! example's deployment file uses only keys it describes.

use std::path::Path;

use agimus_ros::deployment::deployment_schema_json;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

#[test]
fn deployment_schema_is_up_to_date() {
    let path = root().join("schemas/deployment.schema.json");
    let generated = deployment_schema_json();
    if std::env::var_os("UPDATE_SCHEMAS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == generated,
        "{} is stale: run `UPDATE_SCHEMAS=1 cargo test -p agimus-ros --test deployment_schema`",
        path.display()
    );
}

#[test]
fn the_schema_is_closed_and_knows_the_examples_keys() {
    let schema: serde_json::Value = serde_json::from_str(&deployment_schema_json()).unwrap();
    assert_eq!(schema["additionalProperties"], false);
    assert_eq!(schema["required"], serde_json::json!(["version"]));
    let topics = &schema["$defs"]["Topics"];
    assert_eq!(topics["additionalProperties"], false);
    for key in [
        "joint_states",
        "velocity_command",
        "position_command",
        "execute_task",
    ] {
        assert!(topics["properties"][key].is_object(), "topics.{key}");
    }
    let text = std::fs::read_to_string(root().join("examples/ur5-pick-place/task.deployment.yaml"))
        .unwrap();
    let properties = schema["properties"].as_object().unwrap();
    for line in text.lines() {
        let Some((key, _)) = line.split_once(':') else {
            continue;
        };
        if key.starts_with(['#', ' ']) || key.is_empty() {
            continue;
        }
        assert!(properties.contains_key(key), "`{key}` is not in the schema");
    }
}
