//! Errors of reading, writing and querying tables.

use std::path::PathBuf;

/// Everything that can go wrong in this crate. Every variant says where.
#[derive(Debug, thiserror::Error)]
pub enum StorageError {
    /// The file could not be opened, read, written, synced or renamed.
    #[error("{path}: {action}: {source}")]
    Io {
        /// The file (or temporary file) concerned.
        path: PathBuf,
        /// What was being done ("reading", "writing temporary file", ...).
        action: &'static str,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a valid OpenSim table. `line` is 1-based.
    #[error("{source_name}:{line}: {message}")]
    Parse {
        /// File path, or a caller-chosen name for in-memory text.
        source_name: String,
        /// 1-based line number of the offending line (the last line + 1 at end of file).
        line: usize,
        /// What is wrong and, where possible, how to fix it.
        message: String,
    },
    /// A row handed to [`crate::Table::push_row`] has the wrong number of values.
    #[error(
        "table '{table}': row {row} has {got} values but the table has {expected} data columns"
    )]
    RowLength {
        /// Table name.
        table: String,
        /// 0-based index the row would have had.
        row: usize,
        /// Number of values supplied.
        got: usize,
        /// Number of data columns (labels, time excluded).
        expected: usize,
    },
    /// `Table::from_rows` was given a different number of times and rows.
    #[error("table '{table}': {times} times but {rows} rows")]
    TimeCount {
        /// Table name.
        table: String,
        /// Number of time values.
        times: usize,
        /// Number of rows.
        rows: usize,
    },
    /// A column lookup found no column or more than one.
    #[error("table '{table}': column '{key}': {message}")]
    Column {
        /// Table name.
        table: String,
        /// The name or path that was looked up.
        key: String,
        /// "not found (labels are ...)" or "ambiguous: matches ...".
        message: String,
    },
    /// The table cannot be written as asked (e.g. a label containing a tab or newline).
    #[error("table '{table}': cannot write: {message}")]
    Unwritable {
        /// Table name.
        table: String,
        /// Why not.
        message: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, StorageError>;
