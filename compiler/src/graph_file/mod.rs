//! Golden-file testing of constraint graphs: [`describe`] writes a graph as a canonical,
//! diffable JSON document ([`GraphDescription`]), [`read_description`] reads one back (or
//! HPP's graph export, which uses the same vocabulary), and [`diff`] compares two.
//!
//! The description holds the graph's structure only: state names with their numerical
//! constraint names, transitions with their endpoints, weight, waypoint structure,
//! containing state, `short` flag, path constraints and level-set constraints. No model,
//! no hash, no geometry. It is canonical: states and transitions sorted by name, constraint
//! lists sorted (they are sets), so that two compilations of one task, or a task and HPP's
//! factory on the same inputs, give equal documents when their graphs are equal. The field
//! names are those of HPP's export (`../shared/hpp-golden/*.json`: `numerical_constraints`,
//! `containing_state`, `waypoint_sub_transitions`, ...), so one reader serves both.

mod describe;
mod diff;

pub use describe::{
    describe, GraphCounts, GraphDescription, LevelSetDescription, StateDescription,
    TransitionDescription, FORMAT,
};
pub use diff::{diff, GraphDiff};

/// Reads a graph description: this crate's format or HPP's graph export (extra fields such
/// as HPP's `inputs`, `versions` or `notes` are ignored; lists are sorted on reading).
pub fn read_description(text: &str) -> Result<GraphDescription, String> {
    let mut d: GraphDescription = serde_json::from_str(text).map_err(|e| e.to_string())?;
    d.canonicalise();
    Ok(d)
}
