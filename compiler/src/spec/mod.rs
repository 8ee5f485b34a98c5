//! Task-file types, parsing with source spans, and validation.
