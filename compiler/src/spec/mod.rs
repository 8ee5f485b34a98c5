//! Task-file types, parsing with source spans, and validation.
//!
//! Entry point: [`load`] (or [`load_source`] for a text in memory) reads a task file,
//! parses the YAML into a node tree with byte spans, deserializes it into the
//! [`TaskFile`] types through a span-aware, error-collecting deserializer, checks it
//! against the URDF/SRDF models it names, and returns a [`crate::ir::Validated`]
//! [`crate::ir::TaskIr`] with its warnings, or **every** [`Diagnostic`] it found.
//!
//! # The task file, version 1
//!
//! ```yaml
//! # yaml-language-server: $schema=../../schemas/task.schema.json
//! version: 1                        # required; the only version
//! name: box-flip                    # optional; default: the file stem
//! robots:                           # required; name -> robot (names contain no `/`)
//!   talos:
//!     urdf: models/talos.urdf       # relative to the task file, file://, or package://
//!     srdf: models/talos.srdf       # optional: groups, group states, <gripper> elements
//!     root_joint: freeflyer         # fixed (default) | freeflyer | planar
//!     base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}        # optional; or quat_xyzw: [x, y, z, w]
//!     translation_bounds: [[-1, 1], [-1, 1], [0, 2]]    # optional, free-flyer/planar root (m)
//!     grippers:                     # optional; more may come from the SRDF
//!       left: {link: gripper_left_base_link, pose: {xyz: [0, 0, -0.13], rpy: [0, 1.5708, 0]},
//!              clearance: 0.03, joints: [gripper_left_joint]}   # pose optional (identity)
//!     balance: {feet: [left_sole_link, right_sole_link]}    # optional (humanoids)
//!     possible_grasps: {left: ["box/h[12]"]}  # optional: gripper -> handle patterns it may hold
//! objects:                          # optional; name -> object
//!   box:
//!     urdf: models/box.urdf
//!     srdf: models/box.srdf         # optional: <handle> and <contact> elements
//!     root_joint: freeflyer         # default freeflyer
//!     handles:                      # x axis of a handle frame = approach direction
//!       h1: {link: base_link, pose: {xyz: [0, 0, 0.1]}, clearance: 0.05,
//!            mask: [1, 1, 1, 1, 1, 1]}          # optional (x y z rx ry rz), default all 1
//!     contacts:                     # convex planar polygons, counter-clockwise seen from outside
//!       bottom: {link: base_link, polygon: [[-0.1, -0.1, -0.1], [-0.1, 0.1, -0.1],
//!                                           [0.1, 0.1, -0.1], [0.1, -0.1, -0.1]]}
//! environment:                      # optional; name -> body (root_joint default fixed)
//!   table:
//!     urdf: models/table.urdf
//!     contacts: {top: {link: base_link, polygon: [[0, -1, 0.8], [1, -1, 0.8], [1, 1, 0.8], [0, 1, 0.8]]}}
//! rules:                            # optional; first applicable rule decides
//!   - {grasps: {talos/left: "box/h[12]", talos/right: "box/h[12]"}, allow: false}
//!   - {grasps: {"talos/.*": ".*"}, allow: true}
//! settings:                         # optional
//!   preplacement_distance: 0.05     # m, > 0 (default 0.05)
//!   placement_margin: 0.0001        # m, >= 0 (default 1e-4)
//! problem:                          # optional
//!   initial:
//!     grasps: {talos/left: box/h1}            # optional (default: `free`); the start is
//!                                             # projected onto this state at planning
//!     group_states: {talos: half_sitting}     # SRDF <group_state> per robot (1-dof joints
//!                                             # and a 7-value free-flyer root)
//!     joints: {talos/arm_left_4_joint: -0.5}  # `<body>/<joint>`: 1-dof joints; win over group states
//!     poses: {box: {xyz: [0.4, 0, 0.875]}}    # body -> root pose (free-flyer/planar bodies)
//!   goal:
//!     grasps: {talos/left: box/h1}            # optional; grippers not listed hold nothing
//!     group_states: {talos: half_sitting}
//!     joints: {}
//!     poses: {box: {xyz: [0.4, 0, 0.875], quat_xyzw: [1, 0, 0, 0]}}
//! ```
//!
//! Units are SI (m, rad); `rpy` is roll, pitch, yaw about the fixed x, y, z axes (URDF);
//! quaternions are (x, y, z, w), and a non-unit one is normalised with a warning. Unknown
//! keys are errors. All names in the IR are qualified `<owner>/<name>` (`talos/left`,
//! `box/h1`, `talos/arm_left_4_joint`); rule patterns, initial and goal grasps and joint
//! names in the file are written qualified, while `link`, `joints` of a gripper, `feet`
//! and the keys of `possible_grasps` are local to their body. Bodies are composed in the
//! order robots, objects, environment, each in file order.
//!
//! # YAML and SRDF definitions
//!
//! Grippers, handles and contacts may be written in the YAML or come from HPP-style SRDF
//! elements (`<gripper>`, `<handle>`, `<contact>`). **A name is defined in one place.** The
//! same name in both, with different values, is an error
//! (`agimus::spec::conflicting_definition`); with the same values (within 1e-9) it is a
//! warning (`agimus::spec::redundant_definition`) and the definition is used once. There is
//! no field-by-field merging. Order: a body's YAML items in file order, then its SRDF-only
//! items in SRDF order. A `<contact>` with several `<shape>` polygons gives `<name>`,
//! `<name>_1`, ...; `use_contacts: [<name>]` selects all of them, as HPP's contact of that
//! name is all its polygons (`<name>_k` alone selects one).
//!
//! Grippers, handles and contacts become extra frames of their body (a contact frame sits at
//! the polygon centroid, z along the outward normal, x along the first edge); their names
//! must differ from each other and from the body's link names.
//!
//! # Rule semantics (applied by the graph factory; validated here)
//!
//! - Patterns are regular expressions matched against the **whole** qualified name: `p` is
//!   compiled as `^(?:p)$`. A handle pattern `""` means "the gripper holds nothing".
//! - A rule applies to a grasp vector when every gripper selected by one of its gripper
//!   patterns holds a handle matching the paired handle pattern (or nothing, for `""`).
//! - The first applicable rule decides (`allow: true` keeps the vector, `false` refuses it);
//!   when no rule applies the vector is refused.
//! - With no `rules` key (or an empty list) every grasp vector is allowed.
//! - An invalid regex is an error at the pattern; a pattern that matches no gripper or no
//!   handle is a warning (the rule can never apply as written).
//! - `possible_grasps` further restricts, per gripper, which handles it may ever hold.
//!
//! # Diagnostics
//!
//! Every [`Diagnostic`] has a severity, a [`Code`], a message, the file, a byte [`Span`],
//! 1-based line and column, the document path (`objects.box.handles.h1.link`), a label, a
//! help text with "did you mean ..." for unknown names, and the spanned text. It implements
//! [`miette::Diagnostic`] (graphical rendering), `serde::Serialize` (JSON), and
//! [`render_plain`] renders a list without colour. Codes (`agimus::spec::` + ):
//! `io`, `yaml_syntax`, `duplicate_key`, `unknown_key`, `invalid_type`, `missing_field`,
//! `invalid_value`, `unsupported_version`, `missing_file`, `unresolved_package`,
//! `xacro_file`, `invalid_urdf`, `invalid_srdf`, `unknown_link`, `unknown_joint`,
//! `unknown_body`, `unknown_gripper`, `unknown_handle`, `unknown_group_state`,
//! `duplicate_name`, `conflicting_definition`, `redundant_definition` (warning),
//! `invalid_regex`, `pattern_matches_nothing` (warning), `degenerate_polygon`,
//! `non_planar_polygon`, `non_convex_polygon`, `clockwise_polygon`, `non_unit_quaternion`
//! (warning),
//! `out_of_limits`.
//!
//! To report everything at once, deserialization records every unknown key (and skips it),
//! and each item of a named map, each rule and each top-level section is [`Tolerant`]: a
//! bad one is reported and skipped while the others are still checked; validation skips
//! the checks that depend on something already reported (a body whose URDF is missing).

mod de;
mod diagnostic;
mod document;
mod load;
mod models;
mod options;
mod path;
mod polygon;
mod pose;
mod rules;
mod schema;
mod source;
use agimus_runtime::suggest;
mod task_file;
mod tolerant;
mod validate;
mod xacro;
mod yaml;

pub use diagnostic::{render_plain, Code, Diagnostic, Severity};
pub use document::Document;
pub use load::{load, load_source, parse_task, read_task_file, LoadResult};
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
