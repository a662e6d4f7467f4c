//! Active force–length curve `fal(l̃ᶜᴱ)` (OpenSim `ActiveForceLengthCurve`): five quintic
//! Bézier corners through the normalized fibre lengths of the ascending limb, the shallow
//! plateau, the optimum (1, 1) and the descending limb; constant `minimum_value` outside.
//!
//! With `x0` = min_norm_active_fiber_length, `x1` = transition_norm_fiber_length, `x2 = 1`,
//! `x3` = max_norm_active_fiber_length, `s` = shallow_ascending_slope, `ylow` =
//! minimum_value and curviness 1 (scaled 0.9): `δ = 0.05·x2`, `xs = x2 − δ`,
//! `y1 = 1 − s(xs − x1)`, and the corners
//! `(x0, ylow, 0) → (x01, y1/2, 1.25·y1/(x1−x0)) → (x1s, (y1+1)/2, s) → (1, 1, 0)
//! → (x23, 0.5, −1/((x3−δ)−(x2+δ))) → (x3, ylow, 0)` with `x01 = x0 + (x1−x0)/2`,
//! `x1s = x1 + (xs−x1)/2`, `x23 = (x2+δ) + (x3−(x2+δ))/2`. Dimensionless in and out.

use super::quintic_bezier::{
    scale_curviness, CurveSample, QuinticBezierSegment, SmoothSegmentedCurve,
};
use crate::MuscleError;

const NAME: &str = "ActiveForceLengthCurve";

/// Properties of `ActiveForceLengthCurve` (OpenSim defaults in [`Default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveForceLengthParameters {
    /// Normalized fibre length where the active force reaches its minimum (0.47 − 0.0259).
    pub min_norm_active_fiber_length: f64,
    /// End of the steep ascending limb (0.73).
    pub transition_norm_fiber_length: f64,
    /// Normalized fibre length where the descending limb reaches its minimum (1.8123).
    pub max_norm_active_fiber_length: f64,
    /// Slope of the shallow ascending plateau (0.8616).
    pub shallow_ascending_slope: f64,
    /// Value outside the active range (0.1; the damped and rigid muscles force it to 0).
    pub minimum_value: f64,
}

impl Default for ActiveForceLengthParameters {
    fn default() -> Self {
        Self {
            min_norm_active_fiber_length: 0.47 - 0.0259,
            transition_norm_fiber_length: 0.73,
            max_norm_active_fiber_length: 1.8123,
            shallow_ascending_slope: 0.8616,
            minimum_value: 0.1,
        }
    }
}

/// The active force–length curve, control points precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveForceLengthCurve {
    params: ActiveForceLengthParameters,
    curve: SmoothSegmentedCurve,
}

fn invalid(message: String) -> MuscleError {
    MuscleError::InvalidCurveParameter {
        curve: NAME,
        message,
    }
}

impl ActiveForceLengthCurve {
    /// Builds the curve; errors as OpenSim's factory (`0 ≤ x0 < x1 < 1 < x3` with gaps of
    /// more than √ε, `minimum_value ≥ 0`, `0 ≤ s < (1 − ylow)/(1 − x1)`).
    pub fn new(p: ActiveForceLengthParameters) -> Result<Self, MuscleError> {
        let x0 = p.min_norm_active_fiber_length;
        let x1 = p.transition_norm_fiber_length;
        let x2 = 1.0;
        let x3 = p.max_norm_active_fiber_length;
        let ylow = p.minimum_value;
        let dydx = p.shallow_ascending_slope;
        let root_eps = f64::EPSILON.sqrt();
        if !(x0 >= 0.0 && x1 > x0 + root_eps && x2 > x1 + root_eps && x3 > x2 + root_eps) {
            return Err(invalid(format!(
                "need 0 <= min_norm_active_fiber_length ({x0}) < transition_norm_fiber_length \
                 ({x1}) < 1 < max_norm_active_fiber_length ({x3})"
            )));
        }
        if !(ylow >= 0.0) {
            return Err(invalid(format!("minimum_value ({ylow}) must be >= 0")));
        }
        let upper = (1.0 - ylow) / (x2 - x1);
        if !(dydx >= 0.0 && dydx < upper) {
            return Err(invalid(format!(
                "shallow_ascending_slope ({dydx}) must be in [0, {upper})"
            )));
        }
        let c = scale_curviness(1.0);
        // shoulder and the intermediate points
        let x_delta = 0.05 * x2;
        let xs = x2 - x_delta;
        let y0 = 0.0;
        let y1 = 1.0 - dydx * (xs - x1);
        let dydx01 = 1.25 * (y1 - y0) / (x1 - x0);
        let x01 = x0 + 0.5 * (x1 - x0);
        let y01 = y0 + 0.5 * (y1 - y0);
        let x1s = x1 + 0.5 * (xs - x1);
        let y1s = y1 + 0.5 * (1.0 - y1);
        let (y2, y3) = (1.0, 0.0);
        let x23 = (x2 + x_delta) + 0.5 * (x3 - (x2 + x_delta));
        let y23 = y2 + 0.5 * (y3 - y2);
        let dydx23 = (y3 - y2) / ((x3 - x_delta) - (x2 + x_delta));
        let seg = |a: (f64, f64, f64), b: (f64, f64, f64)| {
            QuinticBezierSegment::corner(NAME, a.0, a.1, a.2, b.0, b.1, b.2, c)
        };
        let segments = vec![
            seg((x0, ylow, 0.0), (x01, y01, dydx01))?,
            seg((x01, y01, dydx01), (x1s, y1s, dydx))?,
            seg((x1s, y1s, dydx), (x2, y2, 0.0))?,
            seg((x2, y2, 0.0), (x23, y23, dydx23))?,
            seg((x23, y23, dydx23), (x3, ylow, 0.0))?,
        ];
        Ok(Self {
            params: p,
            curve: SmoothSegmentedCurve::new(segments, (x0, x3), (ylow, ylow), (0.0, 0.0)),
        })
    }

    /// The parameters the curve was built from.
    pub fn parameters(&self) -> &ActiveForceLengthParameters {
        &self.params
    }

    /// `fal(l̃)`.
    #[inline]
    pub fn value(&self, norm_fiber_length: f64) -> f64 {
        self.curve.value(norm_fiber_length)
    }

    /// `(fal, dfal/dl̃)`.
    #[inline]
    pub fn value_and_derivative(&self, norm_fiber_length: f64) -> (f64, f64) {
        self.curve.value_and_derivative(norm_fiber_length)
    }

    /// Value, first and second derivative.
    #[inline]
    pub fn sample(&self, norm_fiber_length: f64) -> CurveSample {
        self.curve.sample(norm_fiber_length)
    }

    /// The underlying segmented curve.
    pub fn curve(&self) -> &SmoothSegmentedCurve {
        &self.curve
    }
}
