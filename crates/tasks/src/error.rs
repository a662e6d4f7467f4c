//! Task errors: every one names where it comes from (file:line:column and the key path, e.g.
//! `tasks/arms-grip.toml:12:20: edits[1].remove_muscles[3]`), like the `.osim` reader's errors.

use std::fmt;
use std::path::PathBuf;

/// Where in a task file a value is: the file, 1-based line and column, and the key path.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Location {
    /// The task file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// Key path from the document root, e.g. `edits[3].remove_muscles[0]` (empty at the root).
    pub key: String,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)?;
        if !self.key.is_empty() {
            write!(f, ": {}", self.key)?;
        }
        Ok(())
    }
}

/// What went wrong, for callers that branch on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum ErrorKind {
    /// The file cannot be read.
    Io,
    /// Not valid TOML.
    Syntax,
    /// Valid TOML but not the `handsim-task-1` schema (unknown key, wrong type, missing key).
    Schema,
    /// A value with a unit that is not allowed there (e.g. `"35 mm"` for an angle).
    Unit,
    /// A name the model does not have (muscle, coordinate, body, geometry, output, control).
    UnknownName,
    /// A name that is already taken (a body, joint, geometry or control added twice).
    DuplicateName,
    /// A value outside what it may be (negative mass, bounds reversed, ...).
    InvalidValue,
    /// The base model cannot be found or read.
    Model,
    /// A mesh could not be generated, read or written.
    Mesh,
    /// The edit needs the simulator (muscle-tendon lengths, poses) and none was given.
    NeedsSimulator,
    /// Contact geometry placed wrongly at the start (e.g. inside a bone or too deep in another
    /// surface).
    Geometry,
    /// The task cannot be exported as an experiment OpenSim runs the same way (the message
    /// names the component).
    Unexportable,
}

/// A task error: kind, location (absent only for errors about a whole file) and message.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct TaskError {
    /// What went wrong.
    pub kind: ErrorKind,
    /// Where (the file alone when no line applies).
    pub location: Option<Location>,
    /// The message, without the location.
    pub message: String,
}

impl fmt::Display for TaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Some(loc) => write!(f, "{loc}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl TaskError {
    /// An error at `location`.
    pub fn at(kind: ErrorKind, location: &Location, message: impl Into<String>) -> TaskError {
        TaskError {
            kind,
            location: Some(location.clone()),
            message: message.into(),
        }
    }

    /// An error with no location.
    pub fn bare(kind: ErrorKind, message: impl Into<String>) -> TaskError {
        TaskError {
            kind,
            location: None,
            message: message.into(),
        }
    }
}
