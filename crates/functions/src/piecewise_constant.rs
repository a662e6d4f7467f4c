//! OpenSim's `PiecewiseConstantFunction` (`OpenSim/Common/PiecewiseConstantFunction.cpp`).
//!
//! ```text
//! f(x) = y_0      for x <= x_0 (or within 2e-13 of it)
//! f(x) = y_{n−1}  for x >= x_{n−1} (or within 2e-13 of it)
//! f(x) = y_k      inside, k the interval x_k <= x <= x_{k+1} found by OpenSim's bisection
//! f'(x) = f''(x) = 0
//! ```
//!
//! At an interior knot `x = x_j` both `[x_{j−1}, x_j]` and `[x_j, x_{j+1}]` bracket the argument;
//! the bisection decides (reproduced exactly), so the value there is `y_{j−1}` or `y_j`.

use crate::knots::{simm_bisect, Knots, Monotonic, END_TOLERANCE};
use crate::FunctionError;

/// Validates the knots of a PiecewiseConstantFunction: `n >= 1`, finite, non-decreasing `x`.
pub(crate) fn knots(x: Vec<f64>, y: Vec<f64>) -> Result<Knots, FunctionError> {
    Knots::validated(
        "PiecewiseConstantFunction",
        x,
        y,
        1,
        "",
        Monotonic::NonDecreasing,
    )
}

/// Value at `t`. A NaN argument gives NaN (OpenSim returns `y[n/2]`).
#[inline]
pub(crate) fn value(knots: &Knots, t: f64) -> f64 {
    let (x, y) = (&knots.x, &knots.y);
    let n = x.len();
    if n == 0 || y.len() != n {
        return f64::NAN;
    }
    if t < x[0] || (t - x[0]).abs() <= END_TOLERANCE {
        return y[0];
    }
    if t > x[n - 1] || (t - x[n - 1]).abs() <= END_TOLERANCE {
        return y[n - 1];
    }
    if t.is_nan() || n < 2 {
        return f64::NAN;
    }
    y[simm_bisect(x, t)]
}
