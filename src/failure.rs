//! [`Failure`]: why a command did not succeed, mapped to the exit status; [`CliError`]: an
//! error outside the task (a file, the standard streams, a model that does not build) with
//! what the command was doing and the error that caused it.
//!
//! Contract: [`CliError::report`] is the one line the user reads: the context, the cause
//! and the cause's own causes (each once, see [`agimus_runtime::error_chain`]), then the
//! hint on a line of its own.

use std::error::Error;
use std::fmt;

/// Why a command did not succeed, mapped to the exit status.
#[derive(Debug)]
pub enum Failure {
    /// Invalid input (exit status 2); the diagnostics were already printed.
    InvalidInput,
    /// The task or run failed (exit status 1); the message says why.
    Failed(String),
    /// A file could not be read or written, or another error outside the task (status 2).
    Error(CliError),
}

impl Failure {
    /// What the command was doing (`cannot compile `task.yaml``) when `cause` stopped it.
    pub fn error(
        context: impl Into<String>,
        cause: impl Into<Box<dyn Error + Send + Sync>>,
    ) -> Failure {
        Failure::Error(CliError {
            context: Some(context.into()),
            cause: Some(cause.into()),
            hint: None,
        })
    }

    /// An error whose own message says what failed.
    pub fn caused_by(cause: impl Into<Box<dyn Error + Send + Sync>>) -> Failure {
        Failure::Error(CliError {
            context: None,
            cause: Some(cause.into()),
            hint: None,
        })
    }

    /// An error found by the command itself (no other error caused it).
    pub fn message(text: impl Into<String>) -> Failure {
        Failure::Error(CliError {
            context: Some(text.into()),
            cause: None,
            hint: None,
        })
    }

    /// The same failure with a hint (what to do about it); only an [`Failure::Error`] takes one.
    pub fn with_hint(self, hint: impl Into<String>) -> Failure {
        match self {
            Failure::Error(e) => Failure::Error(CliError {
                hint: Some(hint.into()),
                ..e
            }),
            other => other,
        }
    }
}

/// An error outside the task: what the command was doing, the error that caused it, and
/// what to do about it.
#[derive(Debug)]
pub struct CliError {
    /// What failed, when the cause does not say it itself.
    context: Option<String>,
    /// The error that caused it.
    cause: Option<Box<dyn Error + Send + Sync>>,
    /// What to do about it.
    hint: Option<String>,
}

impl CliError {
    /// The message, the causes of the cause that it does not already say, and the hint.
    pub fn report(&self) -> String {
        let mut text = self.head();
        if let Some(cause) = &self.cause {
            let chain = agimus_runtime::error_chain(cause.as_ref());
            if let Some(rest) = chain.strip_prefix(&cause.to_string()) {
                text.push_str(rest);
            }
        }
        if let Some(hint) = &self.hint {
            text.push_str("\n  hint: ");
            text.push_str(hint);
        }
        text
    }

    /// The context and the cause's own message, joined by ": ".
    fn head(&self) -> String {
        match (&self.context, &self.cause) {
            (Some(c), Some(e)) => format!("{c}: {e}"),
            (Some(c), None) => c.clone(),
            (None, Some(e)) => e.to_string(),
            (None, None) => String::new(),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.head())?;
        if let Some(hint) = &self.hint {
            write!(f, "\n  hint: {hint}")?;
        }
        Ok(())
    }
}

impl Error for CliError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        self.cause.as_deref().map(|e| e as &(dyn Error + 'static))
    }
}
