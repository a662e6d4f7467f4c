//! Errors raised when function data cannot describe a function OpenSim would evaluate sensibly.

/// Invalid function data, found while constructing a [`crate::Function`].
///
/// Messages name the OpenSim function type and the offending index so that a caller (the `.osim`
/// reader) can prefix the element path and file location.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FunctionError {
    /// `x` and `y` differ in length.
    #[error("x has {x} values but y has {y}")]
    LengthMismatch {
        /// Length of x.
        x: usize,
        /// Length of y.
        y: usize,
    },
    /// Fewer data points than the function type needs.
    #[error("{function} needs at least {needed} points but has {got}{hint}")]
    TooFewPoints {
        /// OpenSim type name, e.g. `SimmSpline`.
        function: &'static str,
        /// Minimum number of points.
        needed: usize,
        /// Number of points given.
        got: usize,
        /// Extra explanation (may be empty), starting with `"; "`.
        hint: &'static str,
    },
    /// The abscissae are not (strictly) increasing where the type requires it.
    #[error(
        "{function}: x must be {requirement} but x[{index}] = {x_here} follows x[{prev}] = {x_prev}",
        prev = index - 1
    )]
    NotIncreasing {
        /// OpenSim type name.
        function: &'static str,
        /// `"strictly increasing"` or `"non-decreasing"`.
        requirement: &'static str,
        /// Index of the first offending abscissa (≥ 1).
        index: usize,
        /// `x[index − 1]`.
        x_prev: f64,
        /// `x[index]`.
        x_here: f64,
    },
    /// A NaN or infinite number in the data.
    #[error("{function}: {what}[{index}] = {value} is not a finite number")]
    NotFinite {
        /// OpenSim type name.
        function: &'static str,
        /// Which array (`"x"`, `"y"`, `"coefficients"`, ...).
        what: &'static str,
        /// Index in that array.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Any other problem, described.
    #[error("{0}")]
    Invalid(String),
}
