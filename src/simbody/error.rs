//! The error type of the Simbody bridge.

/// A failure inside Simbody (an exception it threw, with its message) or a description the
/// bridge rejected before reaching Simbody. `message` says what was being done and, for
/// exceptions, carries Simbody's own text unchanged.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SimbodyError {
    /// What failed, with Simbody's message when it came from Simbody.
    pub message: String,
}

impl SimbodyError {
    /// An error with the given message.
    pub fn new(message: impl Into<String>) -> SimbodyError {
        SimbodyError {
            message: message.into(),
        }
    }

    /// Wraps a C++ exception caught by cxx: "`context`: `what()`".
    pub(crate) fn from_cxx(context: impl std::fmt::Display, e: &cxx::Exception) -> SimbodyError {
        SimbodyError {
            message: format!("{context}: {}", e.what()),
        }
    }
}

/// Adds context to a cxx result.
pub(crate) trait Context<T> {
    /// Maps the exception to a [`SimbodyError`] prefixed with `context`.
    fn context(self, context: impl std::fmt::Display) -> Result<T, SimbodyError>;
}

impl<T> Context<T> for Result<T, cxx::Exception> {
    fn context(self, context: impl std::fmt::Display) -> Result<T, SimbodyError> {
        self.map_err(|e| SimbodyError::from_cxx(context, &e))
    }
}
