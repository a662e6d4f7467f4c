//! `PolynomialFunction` (OpenSim) = `SimTK::Function::Polynomial`: coefficients highest power
//! first, evaluated by Horner's rule.
//!
//! ```text
//! p(x) = c_0·x^N + c_1·x^(N−1) + … + c_N           (N = len − 1)
//! p^(r)(x) = Σ_{i <= N−r} c_i·(N−i)(N−i−1)…(N−i−r+1)·x^(N−i−r)
//! ```
//!
//! Both are accumulated from zero as Simbody does (`v = v·x + c'_i`), so the floating-point
//! results are identical.

/// Value `p(t)`.
#[inline]
pub(crate) fn value(coefficients: &[f64], t: f64) -> f64 {
    let mut v = 0.0;
    for &c in coefficients {
        v = v * t + c;
    }
    v
}

/// Derivative of order `order` (0 gives the value); orders above the degree give 0.
#[inline]
pub(crate) fn derivative(coefficients: &[f64], order: usize, t: f64) -> f64 {
    let len = coefficients.len();
    if order == 0 {
        return value(coefficients, t);
    }
    if len == 0 || order > len - 1 {
        return 0.0;
    }
    let degree = len - 1;
    let mut v = 0.0;
    for (i, &c) in coefficients[..=degree - order].iter().enumerate() {
        // c_i times the falling factorial (degree−i)(degree−i−1)…, one factor at a time
        let mut coeff = c;
        for j in 0..order {
            coeff *= (degree - i - j) as f64;
        }
        v = v * t + coeff;
    }
    v
}
