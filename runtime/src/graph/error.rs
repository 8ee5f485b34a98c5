//! [`GraphError`]: an artifact whose references do not resolve.

/// Errors of building the runtime graph from an artifact.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum GraphError {
    /// Two items of one kind share a name.
    #[error("duplicate {what} name `{name}`")]
    DuplicateName {
        /// `"state"`, `"transition"`, `"controller"` or `"constraint"`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A name refers to nothing.
    #[error("{referrer} refers to unknown {what} `{name}`")]
    UnknownReference {
        /// Who refers (`"transition `Loop | f`"`).
        referrer: String,
        /// Kind of item referred to.
        what: &'static str,
        /// The missing name.
        name: String,
    },
}
