//! OpenSim's function types, evaluated exactly as OpenSim 4.6 evaluates them.
//!
//! Every function gives its value and first and second derivatives. Construction validates the
//! data (lengths, increasing abscissae, ...) and returns a [`FunctionError`] instead of panicking.
//!
//! SKELETON: the data types and constructor signatures below are the contract other crates code
//! against (the `.osim` reader builds these); evaluation is being written in this crate.
#![warn(missing_docs)]

/// A function of one or more arguments, as an OpenSim `Function` element describes it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Function {
    /// `Constant`: the same value for any argument (argument count 0, accepts any).
    Constant(f64),
    /// `LinearFunction`: `slope·x + intercept`.
    Linear {
        /// Slope (OpenSim `coefficients[0]`).
        slope: f64,
        /// Intercept (OpenSim `coefficients[1]`).
        intercept: f64,
    },
    /// `PolynomialFunction`: coefficients highest power first.
    Polynomial(Vec<f64>),
    /// `MultiplierFunction`: `scale · f(x)`.
    Multiplier {
        /// The wrapped function.
        function: Box<Function>,
        /// The factor.
        scale: f64,
    },
    /// `PiecewiseLinearFunction` (linear extrapolation).
    PiecewiseLinear(Knots),
    /// `PiecewiseConstantFunction`.
    PiecewiseConstant(Knots),
    /// `SimmSpline` (also read for `NaturalCubicSpline`/`natCubicSpline`): FMM cubic with linear
    /// extrapolation.
    SimmSpline(SimmSpline),
    /// `GCVSpline`: interpolating/smoothing natural spline of odd degree `2·half_order − 1`.
    GcvSpline(GcvSpline),
}

/// Abscissae and ordinates of a tabulated function.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Knots {
    /// Abscissae (strictly increasing after validation).
    pub x: Vec<f64>,
    /// Ordinates, same length as `x`.
    pub y: Vec<f64>,
}

/// A SimmSpline with its precomputed cubic coefficients.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SimmSpline {
    /// The knots.
    pub knots: Knots,
    /// Per-knot coefficients `b, c, d` of `y_k + dx(b + dx(c + dx d))`.
    pub b: Vec<f64>,
    /// See `b`.
    pub c: Vec<f64>,
    /// See `b`.
    pub d: Vec<f64>,
}

/// A GCVSpline with its fitted representation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GcvSpline {
    /// Half order m (degree 2m − 1).
    pub half_order: usize,
    /// Error variance used for the fit (0 = interpolating).
    pub error_variance: f64,
    /// The data points.
    pub knots: Knots,
    /// Spline coefficients (layout defined by the implementation).
    pub coefficients: Vec<f64>,
}

/// Invalid function data.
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
    /// Any other problem, described.
    #[error("{0}")]
    Invalid(String),
}
