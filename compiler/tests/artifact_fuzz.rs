//! Mutated artifacts never panic the runtime's loader: `artifact_from_json` either refuses
//! the document with an error, or returns an artifact whose model and graph then build or
//! fail with an error. The mutations edit a compiled artifact's JSON values (hostile
//! numbers, emptied strings and lists, removed entries) and its bytes (truncation,
//! insertion); the run is seeded and bounded (a fixed number of cases).

use agimus_compiler::emit::{artifact_json, to_artifact};
use agimus_compiler::factory::fixtures;
use agimus_compiler::{compile_ir, CompileOptions};
use agimus_runtime::artifact::artifact_from_json;
use agimus_runtime::graph::ConstraintGraph;
use agimus_runtime::model::{Model, PackageResolver};
use proptest::prelude::*;
use serde_json::Value;

fn artifact_text() -> String {
    let compiled = compile_ir(&fixtures::ur5_one_box(), &CompileOptions::default()).unwrap();
    artifact_json(&to_artifact(&compiled).unwrap()).unwrap()
}

/// One edit of a JSON document: the `index`-th value in document order is replaced.
#[derive(Clone, Debug)]
enum Edit {
    Replace { index: usize, with: Value },
    Remove { index: usize },
    Truncate { at: usize },
    Insert { at: usize, text: &'static str },
}

fn hostile_value() -> impl Strategy<Value = Value> {
    prop::sample::select(vec![
        Value::Null,
        serde_json::json!(-1),
        serde_json::json!(0),
        serde_json::json!(1e300),
        serde_json::json!(-1e300),
        serde_json::json!(u64::MAX),
        serde_json::json!(""),
        serde_json::json!("\u{0}"),
        serde_json::json!([]),
        serde_json::json!({}),
        serde_json::json!(true),
        serde_json::json!([1e300, 1e300, 1e300]),
        serde_json::json!("<robot name=\"r\"><link name=\"a\"/></robot>"),
    ])
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0usize..4000, hostile_value()).prop_map(|(index, with)| Edit::Replace { index, with }),
        (0usize..4000).prop_map(|index| Edit::Remove { index }),
        (0usize..200_000).prop_map(|at| Edit::Truncate { at }),
        (
            0usize..200_000,
            prop::sample::select(vec!["{", "}", "]", ",", "\"", "null", "\\u0000", "1e999"])
        )
            .prop_map(|(at, text)| Edit::Insert { at, text }),
    ]
}

/// Visits values in document order; `f` returns true when it edited (stop there).
fn visit(v: &mut Value, counter: &mut usize, f: &mut dyn FnMut(&mut Value, usize) -> bool) -> bool {
    let here = *counter;
    *counter += 1;
    if f(v, here) {
        return true;
    }
    match v {
        Value::Array(items) => items.iter_mut().any(|x| visit(x, counter, f)),
        Value::Object(map) => map.values_mut().any(|x| visit(x, counter, f)),
        _ => false,
    }
}

fn apply(text: &str, e: &Edit) -> String {
    let floor = |at: usize| {
        let mut at = at.min(text.len());
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        at
    };
    match e {
        Edit::Truncate { at } => text[..floor(*at)].to_owned(),
        Edit::Insert { at, text: t } => {
            let a = floor(*at);
            format!("{}{t}{}", &text[..a], &text[a..])
        }
        Edit::Replace { index, with } => {
            let mut doc: Value = serde_json::from_str(text).unwrap();
            let _ = visit(&mut doc, &mut 0, &mut |v, i| {
                if i == *index {
                    *v = with.clone();
                }
                i == *index
            });
            doc.to_string()
        }
        Edit::Remove { index } => {
            let mut doc: Value = serde_json::from_str(text).unwrap();
            let _ = visit(&mut doc, &mut 0, &mut |v, i| {
                // Removes the `index`-th child of a container.
                let mut n = i;
                match v {
                    Value::Array(items) if !items.is_empty() => {
                        n %= items.len();
                        let _ = items.remove(n);
                        true
                    }
                    Value::Object(map) if !map.is_empty() && i >= *index => {
                        let key = map.keys().nth(n % map.len()).cloned().unwrap_or_default();
                        let _ = map.remove(&key);
                        true
                    }
                    _ => false,
                }
            });
            doc.to_string()
        }
    }
}

fn load(text: &str) {
    let Ok(artifact) = artifact_from_json(text) else {
        return;
    };
    let Ok(model) = Model::build(&artifact.system, &PackageResolver::new()) else {
        return;
    };
    let _ = ConstraintGraph::from_artifact(&artifact);
    let _ = model.nq();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha, rng_seed: prop::test_runner::RngSeed::Fixed(0xa27f_ac75), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_artifacts_never_panic_the_loader(edits in prop::collection::vec(edit(), 1..3)) {
        let mut text = artifact_text();
        for e in &edits {
            if serde_json::from_str::<Value>(&text).is_err()
                && matches!(e, Edit::Replace { .. } | Edit::Remove { .. })
            {
                continue;
            }
            text = apply(&text, e);
        }
        load(&text);
    }
}

#[test]
fn a_model_whose_hash_entry_is_lost_is_refused() {
    let mut doc: Value = serde_json::from_str(&artifact_text()).unwrap();
    let hashes = doc["model_hashes"].as_array_mut().unwrap();
    assert!(!hashes.is_empty());
    let _ = hashes.remove(0);
    let e = artifact_from_json(&doc.to_string()).unwrap_err();
    assert!(e.to_string().contains("hash"), "{e}");
    // The whole list gone: refused too.
    let _ = doc.as_object_mut().unwrap().remove("model_hashes");
    assert!(artifact_from_json(&doc.to_string()).is_err());
}
