//! OpenSim's `PiecewiseLinearFunction` (`OpenSim/Common/PiecewiseLinearFunction.cpp`).
//!
//! With segment slopes `b_k = (y_{k+1} − y_k) / max(1e-7, x_{k+1} − x_k)` (and `b_{n−1} = b_{n−2}`):
//!
//! ```text
//! f(x) = y_0     + (x − x_0)·b_0        for x < x_0        (linear extrapolation)
//! f(x) = y_{n−1} + (x − x_{n−1})·b_{n−1} for x > x_{n−1}
//! f(x) = y_k     + (x − x_k)·b_k        for x_k <= x <= x_{k+1} (k found by OpenSim's bisection)
//! f'(x) = b_k,   f''(x) = 0
//! ```
//!
//! Within `2e-13` of an end knot the end value and end slope are returned.

use crate::knots::{simm_bisect, simm_max, Knots, Monotonic, END_TOLERANCE, TINY_NUMBER};
use crate::FunctionError;

/// Validates the knots of a PiecewiseLinearFunction: `n >= 2`, finite, non-decreasing `x`.
///
/// OpenSim reads out of bounds for `n < 2`; repeated abscissae are tolerated (width floored).
pub(crate) fn knots(x: Vec<f64>, y: Vec<f64>) -> Result<Knots, FunctionError> {
    Knots::validated(
        "PiecewiseLinearFunction",
        x,
        y,
        2,
        "",
        Monotonic::NonDecreasing,
    )
}

/// Slope of segment `k` (`k = n − 1` gives the last segment's slope), as OpenSim precomputes it.
#[inline]
fn slope(knots: &Knots, k: usize) -> f64 {
    let (x, y) = (&knots.x, &knots.y);
    let k = k.min(x.len().saturating_sub(2));
    let range = simm_max(TINY_NUMBER, x[k + 1] - x[k]);
    (y[k + 1] - y[k]) / range
}

/// Value at `t`.
#[inline]
pub(crate) fn value(knots: &Knots, t: f64) -> f64 {
    let (x, y) = (&knots.x, &knots.y);
    let n = x.len();
    if n < 2 || y.len() != n {
        return f64::NAN;
    }
    if t < x[0] {
        return y[0] + (t - x[0]) * slope(knots, 0);
    } else if t > x[n - 1] {
        return y[n - 1] + (t - x[n - 1]) * slope(knots, n - 1);
    }
    if t.is_nan() {
        return f64::NAN;
    }
    if (t - x[0]).abs() <= END_TOLERANCE {
        return y[0];
    } else if (t - x[n - 1]).abs() <= END_TOLERANCE {
        return y[n - 1];
    }
    let k = simm_bisect(x, t);
    y[k] + (t - x[k]) * slope(knots, k)
}

/// Derivative of order `order >= 1` at `t` (order 0 gives the value).
#[inline]
pub(crate) fn derivative(knots: &Knots, order: usize, t: f64) -> f64 {
    let x = &knots.x;
    let n = x.len();
    if order == 0 {
        return value(knots, t);
    }
    if n < 2 || knots.y.len() != n {
        return f64::NAN;
    }
    if order > 1 {
        return 0.0;
    }
    if t < x[0] {
        return slope(knots, 0);
    } else if t > x[n - 1] {
        return slope(knots, n - 1);
    }
    if t.is_nan() {
        return f64::NAN;
    }
    if (t - x[0]).abs() <= END_TOLERANCE {
        return slope(knots, 0);
    } else if (t - x[n - 1]).abs() <= END_TOLERANCE {
        return slope(knots, n - 1);
    }
    slope(knots, simm_bisect(x, t))
}
