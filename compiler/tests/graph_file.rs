//! `graph_file`: the canonical graph description round-trips, equals HPP's export on the
//! shared golden problems, and `diff` reports readable differences.

use agimus_compiler::factory::{build_graph, fixtures};
use agimus_compiler::graph_file::{describe, diff, read_description};

fn hpp_golden(file: &str) -> String {
    let path = format!(
        "{}/../../shared/hpp-golden/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn a_description_reads_back_as_itself() {
    let ir = fixtures::talos_box_flip();
    let d = describe(&ir.name, &build_graph(&ir).unwrap());
    let back = read_description(&d.to_json()).unwrap();
    assert_eq!(back, d);
    assert!(diff(&d, &back).is_empty());
    // Canonical: the same task twice gives the same bytes.
    assert_eq!(
        describe(&ir.name, &build_graph(&ir).unwrap()).to_json(),
        d.to_json()
    );
}

#[test]
fn hpp_exports_read_and_equal_our_graphs() {
    for (file, ir) in [
        ("ur5_1g_1o_1h.json", fixtures::ur5_one_box()),
        ("talos_norules.json", fixtures::talos_no_rules()),
    ] {
        let hpp = read_description(&hpp_golden(file)).unwrap();
        let ours = describe(&ir.name, &build_graph(&ir).unwrap());
        let d = diff(&hpp, &ours);
        assert!(d.is_empty(), "{file}:\n{d}");
        assert_eq!(hpp.counts.states, ours.counts.states);
        assert_eq!(hpp.counts.transitions, ours.counts.transitions);
    }
}

#[test]
fn differences_are_listed_by_name() {
    let hpp = read_description(&hpp_golden("ur5_1g_1o_1h.json")).unwrap();
    let mut changed = hpp.clone();
    changed.states.retain(|s| s.name != "free");
    changed.transitions[0].weight = 7;
    changed.transitions[1]
        .path_constraints
        .push("place_cup".to_owned());
    let d = diff(&hpp, &changed);
    assert!(!d.is_empty());
    let text = d.to_string();
    assert!(text.contains("- state `free`"), "{text}");
    assert!(
        text.contains(&format!(
            "~ transition `{}`: weight",
            hpp.transitions[0].name
        )),
        "{text}"
    );
    assert!(text.contains("+`place_cup`"), "{text}");
    assert_eq!(d.missing_states, ["free"]);
}
