//! Tabulated data points shared by the tabulated function types, their validation, and the
//! interval search OpenSim's SIMM-derived functions use.

use crate::FunctionError;

/// Abscissae and ordinates of a tabulated function.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Knots {
    /// Abscissae (non-decreasing or strictly increasing after validation, depending on the
    /// function type).
    pub x: Vec<f64>,
    /// Ordinates, same length as `x`.
    pub y: Vec<f64>,
}

/// How strictly the abscissae must increase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Monotonic {
    /// `x[i] <= x[i+1]`: repeated abscissae are tolerated (OpenSim floors the interval width).
    NonDecreasing,
    /// `x[i] < x[i+1]`.
    Strict,
}

impl Knots {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Checks lengths, finiteness, point count and ordering, and builds the knots.
    pub(crate) fn validated(
        function: &'static str,
        x: Vec<f64>,
        y: Vec<f64>,
        needed: usize,
        hint: &'static str,
        order: Monotonic,
    ) -> Result<Knots, FunctionError> {
        // lengths first: they are the most common authoring mistake
        if x.len() != y.len() {
            return Err(FunctionError::LengthMismatch {
                x: x.len(),
                y: y.len(),
            });
        }
        if x.len() < needed {
            return Err(FunctionError::TooFewPoints {
                function,
                needed,
                got: x.len(),
                hint,
            });
        }
        check_finite(function, "x", &x)?;
        check_finite(function, "y", &y)?;
        // ordering
        for i in 1..x.len() {
            let bad = match order {
                Monotonic::NonDecreasing => x[i] < x[i - 1],
                Monotonic::Strict => x[i] <= x[i - 1],
            };
            if bad {
                return Err(FunctionError::NotIncreasing {
                    function,
                    requirement: match order {
                        Monotonic::NonDecreasing => "non-decreasing",
                        Monotonic::Strict => "strictly increasing",
                    },
                    index: i,
                    x_prev: x[i - 1],
                    x_here: x[i],
                });
            }
        }
        Ok(Knots { x, y })
    }
}

/// Rejects NaN and infinities in `values`.
pub(crate) fn check_finite(
    function: &'static str,
    what: &'static str,
    values: &[f64],
) -> Result<(), FunctionError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(FunctionError::NotFinite {
            function,
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Tolerance within which an argument counts as sitting on an end knot (OpenSim's
/// `ROUNDOFF_ERROR`, `SimmMacros.h`).
pub(crate) const END_TOLERANCE: f64 = 2e-13;

/// Floor on interval widths (OpenSim's `TINY_NUMBER`): `h = max(1e-7, x[i+1] − x[i])`.
pub(crate) const TINY_NUMBER: f64 = 1e-7;

/// OpenSim's `MAX(a, b)` macro: `a >= b ? a : b` (returns `b` when `a` is NaN).
#[inline]
pub(crate) fn simm_max(a: f64, b: f64) -> f64 {
    if a >= b {
        a
    } else {
        b
    }
}

/// The bisection OpenSim's SimmSpline, PiecewiseLinearFunction and PiecewiseConstantFunction use
/// to find the interval `k` with `x[k] <= t <= x[k+1]`.
///
/// The caller guarantees `x[0] <= t <= x[n−1]`, `n >= 2` and a non-decreasing `x`. At an interior
/// knot both neighbouring intervals qualify; this search picks the same one OpenSim does (it
/// matters for PiecewiseConstantFunction). Never panics: if the guarantees are broken it returns
/// an in-range index.
#[inline]
pub(crate) fn simm_bisect(x: &[f64], t: f64) -> usize {
    let n = x.len();
    if n < 2 {
        return 0;
    }
    let (mut i, mut j) = (0usize, n);
    // at most ~log2(n)+2 steps for valid input; the cap only guards against broken invariants
    for _ in 0..(2 * usize::BITS) {
        let k = ((i + j) / 2).min(n - 2);
        if t < x[k] {
            j = k;
        } else if t > x[k + 1] {
            i = k;
        } else {
            return k;
        }
    }
    0
}
