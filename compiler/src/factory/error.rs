//! [`FactoryError`]: a task the factory cannot turn into a graph.

/// Errors of the graph factory (inconsistencies validation should have caught, or limits).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FactoryError {
    /// A rule pattern is not a valid regular expression.
    #[error("rule {rule}: pattern `{pattern}` is not a valid regular expression: {source}")]
    InvalidRulePattern {
        /// Index of the rule.
        rule: usize,
        /// The pattern.
        pattern: String,
        /// Cause.
        source: regex::Error,
    },
    /// A gripper's `possible_handles` names an unknown handle.
    #[error("gripper `{gripper}`: possible handle `{handle}` is not a handle of the task")]
    UnknownPossibleHandle {
        /// Gripper.
        gripper: String,
        /// Unknown handle.
        handle: String,
    },
    /// A pruned grasp set names an unknown gripper or handle.
    #[error("pruned grasp `{gripper}` > `{handle}`: no such gripper or handle in the task")]
    UnknownPrunedGrasp {
        /// Gripper.
        gripper: String,
        /// Handle.
        handle: String,
    },
    /// Too many grippers, handles or objects for the compact ids.
    #[error("too many {what}: {count} (at most {max})")]
    TooMany {
        /// `"grippers"`, `"handles"` or `"objects"`.
        what: &'static str,
        /// How many the task has.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// An object lists a handle index outside [`crate::ir::TaskIr::handles`], or a handle's
    /// object is not the object listing it.
    #[error("object `{object}` lists handle index {index}, which is not one of its handles")]
    BadHandleIndex {
        /// Object.
        object: String,
        /// The index.
        index: usize,
    },
    /// A handle belongs to no object.
    #[error("handle `{handle}` belongs to no object's handle list")]
    OrphanHandle {
        /// Handle.
        handle: String,
    },
    /// Two grippers, handles or objects share a name.
    #[error("duplicate {what} name `{name}`")]
    DuplicateName {
        /// `"gripper"`, `"handle"` or `"object"`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A handle's mask constrains nothing, so it cannot be grasped.
    #[error("handle `{handle}` has an all-false mask: a grasp of it constrains nothing")]
    EmptyMask {
        /// Handle.
        handle: String,
    },
    /// The rules refuse every grasp vector, so the graph would have no state.
    #[error("the rules refuse every grasp combination, `free` included: the graph would have no state; add a rule allowing the states the problem goes through, e.g. {{grasps: {{\".*\": \"\"}}, allow: true}}")]
    EveryVectorRefused,
}
