//! [`ModelError`]: why a model could not be built, a URI not resolved, or an SRDF not read.
//!
//! Every variant names what failed (body, joint, link, file) so the message stands alone.
//! SRDF positions are 1-based line and column numbers in the SRDF text.

use std::path::PathBuf;

/// An error building a [`super::Model`], resolving a `package://` URI or reading an SRDF.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The file is not a regular file, is over its size bound, or is not UTF-8.
    #[error(transparent)]
    Read(#[from] crate::files::ReadError),
    /// A URDF is a xacro file.
    #[error("the URDF of body `{body}` ({origin}) is a xacro file: run xacro first to expand it to a plain URDF")]
    Xacro {
        /// The body.
        body: String,
        /// The file name, or `inline text`.
        origin: String,
    },
    /// The URDF is not valid XML or URDF.
    #[error("the URDF of body `{body}` cannot be parsed: {source}")]
    Urdf {
        /// The body.
        body: String,
        /// The parser's error.
        source: urdf_rs::UrdfError,
    },
    /// A URDF has no root link or more than one.
    #[error("the URDF of body `{body}` must have exactly one root link, found [{}]", roots.join(", "))]
    RootLinks {
        /// The body.
        body: String,
        /// The links without a parent joint.
        roots: Vec<String>,
    },
    /// A number of a URDF that is not finite (or a size, mass or limit out of its range).
    #[error("in body `{body}`, {element} has an invalid number: {reason}")]
    InvalidNumber {
        /// The body.
        body: String,
        /// The element, e.g. "joint `elbow` origin", "link `base` collision 0 size".
        element: String,
        /// What is wrong ("not finite", "negative").
        reason: &'static str,
    },
    /// Links that the tree walk from the root never reaches: their joints form a cycle.
    #[error("in body `{body}`, the joints between links [{}] form a cycle (a URDF is a tree)", links.join(", "))]
    JointCycle {
        /// The body.
        body: String,
        /// The links on or below the cycle.
        links: Vec<String>,
    },
    /// A link is the child of two joints.
    #[error(
        "in body `{body}`, link `{link}` is the child of two joints: `{first}` and `{second}`"
    )]
    LinkWithTwoParents {
        /// The body.
        body: String,
        /// The link.
        link: String,
        /// The first parent joint.
        first: String,
        /// The second parent joint.
        second: String,
    },
    /// A name refers to a link the body does not have.
    #[error("body `{body}` has no link `{link}` (referenced by {referenced_by})")]
    UnknownLink {
        /// The body.
        body: String,
        /// The missing link.
        link: String,
        /// What referenced it (joint, extra frame).
        referenced_by: String,
    },
    /// A mimic tag refers to a joint the body does not have.
    #[error(
        "in body `{body}`, joint `{joint}` mimics `{mimicked}`, which is not a joint of the body"
    )]
    UnknownMimickedJoint {
        /// The body.
        body: String,
        /// The mimic joint.
        joint: String,
        /// The missing joint.
        mimicked: String,
    },
    /// A mimic joint mimics a joint that is itself a mimic, or not a one-coordinate joint, or
    /// is not itself one-coordinate.
    #[error("in body `{body}`, joint `{joint}` cannot mimic `{mimicked}`: both must be revolute, continuous or prismatic, and the mimicked joint must not be a mimic itself")]
    InvalidMimic {
        /// The body.
        body: String,
        /// The mimic joint.
        joint: String,
        /// The mimicked joint.
        mimicked: String,
    },
    /// A joint axis has zero length.
    #[error("in body `{body}`, joint `{joint}` has a zero axis")]
    ZeroAxis {
        /// The body.
        body: String,
        /// The joint.
        joint: String,
    },
    /// A joint kind that agimus does not model.
    #[error("in body `{body}`, joint `{joint}` has unsupported type `{kind}` ({hint})")]
    UnsupportedJoint {
        /// The body.
        body: String,
        /// The joint.
        joint: String,
        /// The URDF type.
        kind: String,
        /// What is supported instead.
        hint: &'static str,
    },
    /// Joint limits with lower > upper.
    #[error("joint `{joint}` has lower limit {lower} > upper limit {upper} (rad or m)")]
    InvalidLimits {
        /// The joint.
        joint: String,
        /// Lower limit (rad or m).
        lower: f64,
        /// Upper limit (rad or m).
        upper: f64,
    },
    /// Two frames, joints or bodies share a name.
    #[error("the name `{name}` is used twice in the system")]
    DuplicateName {
        /// The name.
        name: String,
    },
    /// A pose has a zero or non-finite quaternion or translation.
    #[error("the placement of `{name}` is invalid: quaternion (x, y, z, w) must be finite and non-zero and translation finite")]
    InvalidPlacement {
        /// What the placement belongs to.
        name: String,
    },
    /// A URI that is neither `package://`, `file://` nor a path.
    #[error("unsupported URI `{uri}`: expected package://<package>/<path>, file://<path> or a file path")]
    UnsupportedUri {
        /// The URI.
        uri: String,
    },
    /// A `package://` package was not found.
    #[error("cannot resolve `{uri}`: package `{package}` not found in ROS_PACKAGE_PATH, AMENT_PREFIX_PATH (<prefix>/share/<package>) or the --package-path directories (searched: [{}])", searched.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    UnresolvedPackage {
        /// The URI.
        uri: String,
        /// The package.
        package: String,
        /// The directories searched.
        searched: Vec<PathBuf>,
    },
    /// A mesh file does not exist (under [`super::MeshPolicy::Require`]).
    #[error("mesh `{uri}` of link `{link}` resolves to `{path}`, which does not exist")]
    MissingMesh {
        /// The URI as written.
        uri: String,
        /// The link (system name).
        link: String,
        /// The resolved path.
        path: PathBuf,
    },
    /// A random configuration was requested for a coordinate without finite bounds.
    #[error("joint `{joint}` coordinate {coordinate} has no finite bounds [{lower}, {upper}]: set bounds before sampling")]
    UnboundedJoint {
        /// The joint.
        joint: String,
        /// Index of the coordinate inside the joint's q.
        coordinate: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// Bounds of the wrong length.
    #[error("bounds for joint `{joint}` must have {expected} values, got {found}")]
    BoundsLength {
        /// The joint.
        joint: String,
        /// nq of the joint.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// The SRDF is not well-formed XML.
    #[error("the SRDF is not well-formed XML: {source}")]
    SrdfXml {
        /// The XML parser's error (it carries the position).
        source: roxmltree::Error,
    },
    /// An SRDF element lacks a required attribute.
    #[error("SRDF line {line}, column {column}: <{element}> requires the attribute `{attribute}`")]
    SrdfMissingAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// Line (1-based).
        line: u32,
        /// Column (1-based).
        column: u32,
    },
    /// An SRDF element lacks a required child element.
    #[error("SRDF line {line}, column {column}: <{element}> requires a <{child}> child")]
    SrdfMissingChild {
        /// The element.
        element: String,
        /// The child element.
        child: &'static str,
        /// Line (1-based).
        line: u32,
        /// Column (1-based).
        column: u32,
    },
    /// An SRDF value is not a number (or a 0/1/true/false flag).
    #[error("SRDF line {line}, column {column}: in <{element}>, `{text}` is not a number")]
    SrdfInvalidNumber {
        /// The element.
        element: String,
        /// The offending text.
        text: String,
        /// Line (1-based).
        line: u32,
        /// Column (1-based).
        column: u32,
    },
    /// An SRDF list has the wrong number of values.
    #[error(
        "SRDF line {line}, column {column}: <{element}> expects {expected}, found {found} values"
    )]
    SrdfValueCount {
        /// The element.
        element: String,
        /// What is expected, e.g. `7 values (x y z qw qx qy qz)`.
        expected: &'static str,
        /// Number of values found.
        found: usize,
        /// Line (1-based).
        line: u32,
        /// Column (1-based).
        column: u32,
    },
    /// An SRDF contact shape refers to a point index out of range.
    #[error("SRDF line {line}, column {column}: contact `{contact}` uses point index {index} but has {points} points")]
    SrdfContactIndex {
        /// The contact.
        contact: String,
        /// The index.
        index: usize,
        /// Number of points.
        points: usize,
        /// Line (1-based).
        line: u32,
        /// Column (1-based).
        column: u32,
    },
}
