//! Reading OpenSim tables: legacy `Storage` files (`version=1` and older) and
//! STOFileAdapter version 3 files, `.sto` and `.mot` alike.
//!
//! Format (both flavours):
//! ```text
//! <name>                     optional in version 3 files
//! key=value                  e.g. version=1, nRows=22, nColumns=5, inDegrees=yes, DataType=double
//! free text                  e.g. "Angles are in degrees." (pre-version files)
//! endheader
//! time<TAB>label1<TAB>...    column labels (tabs; whitespace if the line has no tab)
//! 0<TAB>0.1<TAB>...          one row per line, fields separated by tabs and/or spaces
//! ```
//!
//! Decisions where OpenSim's two readers disagree (checked against OpenSim 4.6):
//! * `nRows` differing from the rows present is **not** an error: `TimeSeriesTable` ignores
//!   `nRows`, legacy `Storage` silently reads `min(nRows, present)`. We read every row and
//!   report a [`Warning`]. An `nColumns` mismatch is likewise a warning (as in `Storage`).
//! * A row with the wrong number of fields is an error (as in `TimeSeriesTable`; `Storage`
//!   silently mis-assigns values).
//! * An unparsable number is an error (`TimeSeriesTable` reads it as NaN, `Storage` stops
//!   reading there); `NaN`/`nan`/`inf` are accepted.
//! * `inDegrees`: the explicit key wins; else the sentence "Angles are in degrees." means
//!   yes; else a file with no `version` key is an old file and, as in `Storage`, in degrees;
//!   else no.
//! * `DataType` other than `double` (Vec3 tables etc.) is an error: only scalar tables.

use std::fmt;
use std::path::Path;

use crate::error::{Result, StorageError};
use crate::number::parse_f64;
use crate::table::Table;

/// A non-fatal oddity found while reading (e.g. `nRows` disagreeing with the rows present).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// File path or caller-chosen source name.
    pub source_name: String,
    /// 1-based line the warning refers to.
    pub line: usize,
    /// What is odd.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: warning: {}",
            self.source_name, self.line, self.message
        )
    }
}

/// Reads a `.sto`/`.mot` file; warnings are discarded (see [`read_file_with_warnings`]).
pub fn read_file(path: impl AsRef<Path>) -> Result<Table> {
    read_file_with_warnings(path).map(|(t, _)| t)
}

/// Reads a `.sto`/`.mot` file and returns the table with any [`Warning`]s.
pub fn read_file_with_warnings(path: impl AsRef<Path>) -> Result<(Table, Vec<Warning>)> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| StorageError::Io {
        path: path.to_path_buf(),
        action: "reading",
        source,
    })?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| {
        let line = 1 + e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        StorageError::Parse {
            source_name: name.clone(),
            line,
            message: "file is not valid UTF-8 text".to_string(),
        }
    })?;
    parse_str(&text, &name)
}

/// Parses table text; `source_name` is used in messages (a path, or e.g. `"<memory>"`).
pub fn parse_str(text: &str, source_name: &str) -> Result<(Table, Vec<Warning>)> {
    Parser {
        source_name,
        warnings: Vec::new(),
    }
    .parse(text)
}

struct Parser<'s> {
    source_name: &'s str,
    warnings: Vec<Warning>,
}

/// Header facts gathered before `endheader`.
#[derive(Default)]
struct Header {
    name: String,
    metadata: Vec<(String, String)>,
    description: Vec<String>,
    n_rows: Option<(usize, usize)>,
    n_columns: Option<(usize, usize)>,
    in_degrees_key: Option<bool>,
    degrees_sentence: Option<bool>,
    has_version: bool,
}

impl Parser<'_> {
    fn err(&self, line: usize, message: impl Into<String>) -> StorageError {
        StorageError::Parse {
            source_name: self.source_name.to_string(),
            line,
            message: message.into(),
        }
    }

    fn warn(&mut self, line: usize, message: impl Into<String>) {
        self.warnings.push(Warning {
            source_name: self.source_name.to_string(),
            line,
            message: message.into(),
        });
    }

    fn parse(mut self, text: &str) -> Result<(Table, Vec<Warning>)> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // (1-based line number, line without its end-of-line)
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
        let n_lines = text.lines().count();

        // Header up to `endheader`.
        let mut header = Header::default();
        let mut found_end = false;
        for (ln, raw) in lines.by_ref() {
            let line = raw.trim();
            if line == "endheader" {
                found_end = true;
                break;
            }
            self.header_line(&mut header, ln, line)?;
        }
        if !found_end {
            return Err(self.err(
                n_lines + 1,
                "no 'endheader' line: OpenSim tables need a header ended by a line \
                 'endheader' before the column labels",
            ));
        }

        // Column labels: first non-blank line after the header.
        let (label_line, labels_raw) = loop {
            match lines.next() {
                Some((_, l)) if l.trim().is_empty() => continue,
                Some((ln, l)) => break (ln, l),
                None => {
                    return Err(self.err(
                        n_lines + 1,
                        "no column-label line after 'endheader' (expected 'time<TAB>...')",
                    ))
                }
            }
        };
        let mut labels: Vec<String> = if labels_raw.contains('\t') {
            let mut v: Vec<String> = labels_raw
                .split('\t')
                .map(|s| s.trim().to_string())
                .collect();
            while v.last().is_some_and(|s| s.is_empty()) {
                v.pop();
            }
            if let Some(k) = v.iter().position(|s| s.is_empty()) {
                return Err(self.err(
                    label_line,
                    format!("empty column label in field {} (two tabs in a row?)", k + 1),
                ));
            }
            v
        } else {
            labels_raw.split_whitespace().map(str::to_string).collect()
        };
        let time_label = labels.remove(0);
        if !time_label.eq_ignore_ascii_case("time") {
            self.warn(
                label_line,
                format!(
                    "first column is '{time_label}', not 'time'; it is used as the time column"
                ),
            );
        }
        let n_cols = labels.len();

        let mut table = Table::new(std::mem::take(&mut header.name), labels);
        table.set_time_label(time_label);

        // Data rows.
        let mut values = Vec::with_capacity(n_cols);
        for (ln, raw) in lines {
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            values.clear();
            let mut time = 0.0;
            let mut count = 0usize;
            for (k, field) in line.split_whitespace().enumerate() {
                count += 1;
                if k > n_cols {
                    continue;
                }
                let v = parse_f64(field).ok_or_else(|| {
                    let col = if k == 0 {
                        table.time_label().to_string()
                    } else {
                        table.labels()[k - 1].clone()
                    };
                    self.err(
                        ln,
                        format!("bad number '{field}' in column {} ('{col}')", k + 1),
                    )
                })?;
                if k == 0 {
                    time = v;
                } else {
                    values.push(v);
                }
            }
            if count != n_cols + 1 {
                return Err(self.err(
                    ln,
                    format!(
                        "row {} has {count} fields, expected {} (time + {n_cols} labelled columns)",
                        table.num_rows() + 1,
                        n_cols + 1
                    ),
                ));
            }
            table.push_row(time, &values)?;
        }

        // Consistency of the declared sizes (warnings, as OpenSim does not reject these).
        if let Some((n, ln)) = header.n_rows {
            if n != table.num_rows() {
                self.warn(
                    ln,
                    format!(
                        "header says {n} rows but {} were read (all were kept)",
                        table.num_rows()
                    ),
                );
            }
        }
        if let Some((n, ln)) = header.n_columns {
            if n != n_cols + 1 {
                self.warn(
                    ln,
                    format!(
                        "header says {n} columns but the label line (line {label_line}) has {} \
                         (time included)",
                        n_cols + 1
                    ),
                );
            }
        }

        let in_degrees = header
            .in_degrees_key
            .or(header.degrees_sentence)
            .unwrap_or(!header.has_version);
        table.set_in_degrees(in_degrees);
        *table.metadata_mut() = header.metadata;
        for d in header.description {
            table.push_description(d);
        }
        Ok((table, self.warnings))
    }

    fn header_line(&mut self, h: &mut Header, ln: usize, line: &str) -> Result<()> {
        if line.is_empty() {
            return Ok(());
        }
        let (key, value) = match line.split_once('=') {
            Some((k, v)) => (k.trim(), v.trim()),
            None => {
                if ln == 1 {
                    h.name = line
                        .strip_prefix("name ")
                        .unwrap_or(line)
                        .trim()
                        .to_string();
                    return Ok(());
                }
                // SIMM-style "key value" forms of the size keys.
                let mut it = line.splitn(2, char::is_whitespace);
                let k = it.next().unwrap_or("");
                let v = it.next().unwrap_or("").trim();
                let lower = k.to_ascii_lowercase();
                if matches!(
                    lower.as_str(),
                    "nrows" | "datarows" | "ncolumns" | "datacolumns"
                ) && !v.is_empty()
                {
                    (k, v)
                } else if lower == "name" && !v.is_empty() {
                    h.name = v.to_string();
                    return Ok(());
                } else {
                    let l = line.to_ascii_lowercase();
                    if l.contains("angles are in degrees") {
                        h.degrees_sentence = Some(true);
                    } else if l.contains("angles are in radians") {
                        h.degrees_sentence = Some(false);
                    }
                    h.description.push(line.to_string());
                    return Ok(());
                }
            }
        };
        match key.to_ascii_lowercase().as_str() {
            "nrows" | "nr" | "datarows" => {
                let n = value.parse::<usize>().map_err(|_| {
                    self.err(
                        ln,
                        format!("{key}={value}: expected a non-negative integer"),
                    )
                })?;
                h.n_rows = Some((n, ln));
            }
            "ncolumns" | "nc" | "datacolumns" => {
                let n = value.parse::<usize>().map_err(|_| {
                    self.err(
                        ln,
                        format!("{key}={value}: expected a non-negative integer"),
                    )
                })?;
                h.n_columns = Some((n, ln));
            }
            "indegrees" => {
                let v = match value.to_ascii_lowercase().as_str() {
                    "yes" | "true" => true,
                    "no" | "false" => false,
                    _ => {
                        return Err(
                            self.err(ln, format!("inDegrees={value}: expected 'yes' or 'no'"))
                        )
                    }
                };
                h.in_degrees_key = Some(v);
            }
            "version" => h.has_version = true,
            "datatype" if value != "double" => {
                return Err(self.err(
                    ln,
                    format!("DataType={value}: only scalar tables (DataType=double) are supported"),
                ));
            }
            _ => {}
        }
        h.metadata.push((key.to_string(), value.to_string()));
        Ok(())
    }
}
