//! [`GeometryError`] and [`MeshError`]: everything that can go wrong while loading meshes and
//! building collision geometry.
//!
//! Every variant names the file (and, where a link is involved, the link and geometry) so
//! that a user can find the faulty asset without a debugger. Lengths are in metres.

use std::path::PathBuf;

/// What is structurally wrong inside a COLLADA (`.dae`) document.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum DaeProblem {
    /// The root element is not `<COLLADA>`.
    #[error("the root element is <{found}>, expected <COLLADA>")]
    NotCollada {
        /// Name of the root element found.
        found: String,
    },
    /// A `url`, `source` or `target` reference names an element that does not exist.
    #[error("reference `{reference}` does not name any element of the document")]
    DanglingReference {
        /// The reference as written (with or without `#`).
        reference: String,
    },
    /// A `<mesh>` primitive (`<triangles>`, `<polylist>`, …) has no `VERTEX` input.
    #[error("a <{primitive}> element has no input with semantic VERTEX")]
    MissingVertexInput {
        /// The primitive element name.
        primitive: String,
    },
    /// A number list (`<float_array>`, `<p>`, `<vcount>`, `<matrix>`, …) holds a token that is
    /// not a number.
    #[error("<{element}> holds `{token}`, which is not a number")]
    BadNumber {
        /// Element holding the list.
        element: String,
        /// The offending token.
        token: String,
    },
    /// A number list has fewer values than its context requires.
    #[error("<{element}> has {found} values, expected {expected}")]
    WrongCount {
        /// Element holding the list.
        element: String,
        /// Number of values found.
        found: usize,
        /// Number of values required.
        expected: usize,
    },
}

/// An error while reading one mesh file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The file is not a regular file, is over its size bound, or is not UTF-8.
    #[error(transparent)]
    Read(#[from] crate::files::ReadError),
    /// The file extension is not one of `stl`, `obj`, `dae` (case-insensitive).
    #[error("mesh file `{}` has unsupported extension `{extension}` (supported: stl, obj, dae)", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
        /// The extension found (empty when there is none).
        extension: String,
    },
    /// The STL reader rejected the file (ASCII or binary).
    #[error("mesh file `{}` is not a valid STL file", path.display())]
    Stl {
        /// The file.
        path: PathBuf,
        /// What the STL reader said.
        #[source]
        source: std::io::Error,
    },
    /// The OBJ reader rejected the file.
    #[error("mesh file `{}` is not a valid OBJ file", path.display())]
    Obj {
        /// The file.
        path: PathBuf,
        /// What the OBJ reader said.
        #[source]
        source: tobj::LoadError,
    },
    /// The COLLADA file is not well-formed XML.
    #[error("mesh file `{}` is not well-formed XML", path.display())]
    DaeXml {
        /// The file.
        path: PathBuf,
        /// What the XML parser said.
        #[source]
        source: roxmltree::Error,
    },
    /// The COLLADA file is XML but its geometry cannot be read.
    #[error("mesh file `{}`: {problem}", path.display())]
    Dae {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: DaeProblem,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("mesh file `{}`: triangle refers to vertex {index} but there are only {vertex_count} vertices", path.display())]
    IndexOutOfRange {
        /// The file.
        path: PathBuf,
        /// The index found.
        index: usize,
        /// Number of vertices.
        vertex_count: usize,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("mesh file `{}`: vertex {index} has a non-finite coordinate", path.display())]
    NonFiniteVertex {
        /// The file.
        path: PathBuf,
        /// Index of the vertex.
        index: usize,
    },
    /// The file holds no triangle at all.
    #[error("mesh file `{}` contains no triangle", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
}

/// An error while building the collision geometry of a model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A mesh of a link could not be read.
    #[error("link `{link}`, geometry `{geometry}`: cannot load its mesh")]
    Mesh {
        /// The link (system name `<body>/<link>`).
        link: String,
        /// The geometry name.
        geometry: String,
        /// The mesh error, which names the file.
        #[source]
        source: MeshError,
    },
    /// The convex hull of a mesh could not be computed (all vertices coplanar or fewer than 4).
    #[error("link `{link}`, geometry `{geometry}`: the convex hull of mesh `{}` is degenerate (flat or fewer than 4 distinct vertices)", path.display())]
    DegenerateHull {
        /// The link.
        link: String,
        /// The geometry name.
        geometry: String,
        /// The mesh file.
        path: PathBuf,
    },
    /// A triangle mesh could not be built (its BVH or topology).
    #[error("link `{link}`, geometry `{geometry}`: mesh `{}` cannot be used as a triangle mesh", path.display())]
    TriMesh {
        /// The link.
        link: String,
        /// The geometry name.
        geometry: String,
        /// The mesh file.
        path: PathBuf,
        /// What parry said.
        #[source]
        source: parry3d_f64::shape::TriMeshBuilderError,
    },
    /// The convex decomposition of a mesh produced no part (a mesh enclosing no volume at
    /// the decomposition's resolution).
    #[error("link `{link}`, geometry `{geometry}`: the convex decomposition of mesh `{}` has no part; raise `collision.decomposition.resolution` or use `convex_hull` or `mesh` for this link", path.display())]
    EmptyDecomposition {
        /// The link.
        link: String,
        /// The geometry name.
        geometry: String,
        /// The mesh file.
        path: PathBuf,
    },
    /// A primitive dimension is negative, zero where it must not be, or not finite.
    #[error("link `{link}`, geometry `{geometry}`: {field} = {value_m} m is not a positive finite length")]
    InvalidDimension {
        /// The link.
        link: String,
        /// The geometry name.
        geometry: String,
        /// Which dimension (`radius`, `half_length`, `half_extents.x`, `scale.y`, …).
        field: &'static str,
        /// The value given (m, or unitless for a scale).
        value_m: f64,
    },
    /// The model describes a shape kind this version cannot build.
    #[error(
        "link `{link}`, geometry `{geometry}`: this shape kind is not supported for collision"
    )]
    UnsupportedShape {
        /// The link.
        link: String,
        /// The geometry name.
        geometry: String,
    },
    /// A collision pair or exclusion names a body that does not exist.
    #[error("collision pair names body `{body}`, which is not a body of the model")]
    UnknownBody {
        /// The body name as given.
        body: String,
    },
    /// A collision pair or exclusion names a link that has no geometry in the model.
    #[error("collision pair names link `{link}`, which is not a frame of the model")]
    UnknownLink {
        /// The link name as given.
        link: String,
    },
    /// A collision pair or exclusion names a geometry that does not exist.
    #[error("collision pair names geometry `{geometry}`, which is not a geometry of the model")]
    UnknownGeometry {
        /// The geometry name as given.
        geometry: String,
    },
    /// A margin is not finite.
    #[error("collision margin {margin_m} m is not finite")]
    InvalidMargin {
        /// The value given (m).
        margin_m: f64,
    },
}
