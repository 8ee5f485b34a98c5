//! Task-file types, parsing with source spans, and validation.
//!
//! (Format documentation: see the end of this block.)

mod de;
mod diagnostic;
mod load;
mod models;
mod options;
mod path;
mod polygon;
mod pose;
mod rules;
mod schema;
mod source;
mod suggest;
mod task_file;
mod tolerant;
mod validate;
mod yaml;

pub use diagnostic::{render_plain, Code, Diagnostic, Severity};
pub use load::{load, load_source, parse_task, LoadResult};
pub use options::{LoadOptions, Unresolved};
pub use path::{DocPath, Segment};
pub use polygon::{check_polygon, PolygonProblem};
pub use pose::{quat_from_rpy, QUATERNION_NORM_TOLERANCE};
pub use rules::full_match_regex;
pub use schema::task_schema_json;
pub use source::{SourceFile, Span};
pub use suggest::{closest_names, did_you_mean};
pub use task_file::*;
pub use tolerant::{NamedMap, Tolerant};
