//! [`error_chain`]: an error and its causes as one line, for messages that must stand alone
//! (the run report, the command line, diagnostics).
//!
//! Contract: the error's own message first, then each cause joined by ": ", outermost
//! first; a cause whose message the text already holds (an error that prints its source
//! in its own message) is not repeated.

use std::error::Error;

/// The message of `e` followed by those of its causes.
pub fn error_chain(e: &dyn Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let cause = s.to_string();
        if !text.contains(&cause) {
            text.push_str(": ");
            text.push_str(&cause);
        }
        source = s.source();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    enum Outer {
        #[error("cannot build")]
        Quiet(#[source] std::num::ParseIntError),
        #[error("cannot build: {0}")]
        Loud(#[source] std::num::ParseIntError),
    }

    #[test]
    fn causes_follow_once() {
        let cause = "x".parse::<i32>().unwrap_err();
        let text = cause.to_string();
        assert_eq!(
            error_chain(&Outer::Quiet(cause.clone())),
            format!("cannot build: {text}")
        );
        assert_eq!(
            error_chain(&Outer::Loud(cause)),
            format!("cannot build: {text}")
        );
    }
}
