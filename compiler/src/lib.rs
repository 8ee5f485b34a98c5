//! # agimus-compiler
//!
//! Turns a task file (YAML) into a compiled artifact: `spec` (task-file types, parsing with
//! source spans, validation) -> `factory` (graph enumeration, rules, waypoints, constraint
//! sets) -> `controllers` (task stacks per transition) -> `emit` (artifact writer, DOT, SVG).

#![warn(missing_docs)]

pub mod controllers;
pub mod emit;
pub mod explain;
pub mod factory;
pub mod graph_file;
pub mod ir;
pub mod prune;
pub mod spec;

#[cfg(feature = "test-support")]
pub use emit::compile_ir;
pub use emit::{compile, CompileError, CompileOptions, CompileSummary, Compiled};
