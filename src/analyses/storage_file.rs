//! Result files in the exact layout of OpenSim's legacy `Storage::print`, which AnalyzeTool's
//! analyses use for their `.sto` outputs, so that a handsim result can be diffed against an
//! OpenSim one line by line:
//!
//! ```text
//! <storage name>            e.g. "Length", "MomentArm_flexion", "Positions"
//! version=1
//! nRows=<rows>
//! nColumns=<1 + data columns>
//! inDegrees=yes|no
//! <description>             free text; a final newline is added if missing
//! endheader
//! time<TAB><label>...
//! <t><TAB><v>...            every number printf("%<8+p>.<p>f") with p = output precision
//! ```
//!
//! OpenSim's AnalyzeTool `output_precision` defaults to 8 (`%16.8f`); the reference outputs
//! in `tests/reference/analyze` use 17 (`%25.17f`). Non-finite values print as C's printf
//! does (`nan`, `-nan`, `inf`, `-inf`, right-aligned). Files are written atomically.

use std::fmt::Write as _;
use std::path::Path;

use super::error::{AnalysisError, Result};

/// One OpenSim `Storage`: name, description, labels and rows.
#[derive(Clone, Debug, PartialEq)]
pub struct StorageFile {
    /// The first header line (OpenSim's storage name, e.g. `Length`).
    pub name: String,
    /// `inDegrees=yes` when true.
    pub in_degrees: bool,
    /// Description text printed between the header and `endheader` (may contain newlines).
    pub description: String,
    /// Data column labels (the `time` column is implicit).
    pub labels: Vec<String>,
    /// Time of each row, s.
    pub times: Vec<f64>,
    /// Row-major values, `times.len() × labels.len()`.
    pub values: Vec<f64>,
}

impl StorageFile {
    /// An empty storage with the given name, description and labels.
    pub fn new(
        name: impl Into<String>,
        description: impl Into<String>,
        labels: Vec<String>,
    ) -> Self {
        StorageFile {
            name: name.into(),
            in_degrees: false,
            description: description.into(),
            labels,
            times: Vec::new(),
            values: Vec::new(),
        }
    }

    /// Appends one row (`values.len()` must equal the number of labels).
    pub fn push_row(&mut self, time: f64, values: &[f64]) {
        debug_assert_eq!(values.len(), self.labels.len());
        self.times.push(time);
        self.values.extend_from_slice(values);
    }

    /// Number of rows.
    pub fn num_rows(&self) -> usize {
        self.times.len()
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.labels.len();
        &self.values[i * n..(i + 1) * n]
    }

    /// The file text with `precision` decimals (OpenSim's `output_precision`, 1..=20).
    pub fn to_text(&self, precision: usize) -> String {
        let width = 8 + precision;
        let mut s = String::with_capacity(64 + self.values.len() * (width + 1));
        s.push_str(&self.name);
        s.push('\n');
        let _ = write!(
            s,
            "version=1\nnRows={}\nnColumns={}\ninDegrees={}\n",
            self.times.len(),
            self.labels.len() + 1,
            if self.in_degrees { "yes" } else { "no" }
        );
        if !self.description.is_empty() {
            s.push_str(&self.description);
            if !self.description.ends_with('\n') {
                s.push('\n');
            }
        }
        s.push_str("endheader\ntime");
        for l in &self.labels {
            s.push('\t');
            s.push_str(l);
        }
        s.push('\n');
        for (i, &t) in self.times.iter().enumerate() {
            push_number(&mut s, t, width, precision);
            for &v in self.row(i) {
                s.push('\t');
                push_number(&mut s, v, width, precision);
            }
            s.push('\n');
        }
        s
    }

    /// Writes the file atomically (see [`handsim_storage::write_atomic`]).
    pub fn write(&self, path: &Path, precision: usize) -> Result<()> {
        handsim_storage::write_atomic(path, self.to_text(precision).as_bytes()).map_err(|e| {
            AnalysisError::Write {
                path: path.to_path_buf(),
                message: e.to_string(),
            }
        })
    }
}

/// `printf("%*.*f", width, precision, x)` as glibc prints it (exact decimal expansion,
/// round-half-even on the exact binary value, `-0` keeps its sign, `nan`/`-nan`/`inf`).
fn push_number(s: &mut String, x: f64, width: usize, precision: usize) {
    if x.is_finite() {
        let _ = write!(s, "{x:>width$.precision$}");
    } else {
        let text = match (x.is_nan(), x.is_sign_negative()) {
            (true, false) => "nan",
            (true, true) => "-nan",
            (false, false) => "inf",
            (false, true) => "-inf",
        };
        let _ = write!(s, "{text:>width$}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    // The literals are the decimal expansions printf prints; their excess digits are the point.
    #[allow(clippy::excessive_precision)]
    fn numbers_like_printf() {
        // Expected strings are glibc printf("%25.17f") output (copied from OpenSim files in
        // tests/reference/analyze); exact.
        let mut s = String::new();
        push_number(&mut s, 0.0796330000000000099, 25, 17);
        assert_eq!(s, "      0.07963300000000001");
        s.clear();
        push_number(&mut s, -0.0, 25, 17);
        assert_eq!(s, "     -0.00000000000000000");
        s.clear();
        push_number(&mut s, 89.85983579934264753, 25, 17);
        assert_eq!(s, "     89.85983579934264753");
        s.clear();
        push_number(&mut s, f64::NAN, 16, 8);
        assert_eq!(s, "             nan");
    }

    #[test]
    fn header_layout() {
        let mut f = StorageFile::new("Length", "\nabout\n\n", vec!["a".into(), "b".into()]);
        f.push_row(0.5, &[1.0, -2.0]);
        assert_eq!(
            f.to_text(3),
            "Length\nversion=1\nnRows=1\nnColumns=3\ninDegrees=no\n\nabout\n\nendheader\n\
             time\ta\tb\n      0.500\t      1.000\t     -2.000\n"
        );
    }
}
