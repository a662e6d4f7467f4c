//! Passive fibre force–length curve `fpe(l̃ᶜᴱ)` (OpenSim `FiberForceLengthCurve`).
//!
//! With `xZ = 1 + e0` (strain_at_zero_force), `xI = 1 + e1` (strain_at_one_norm_force), low-force
//! stiffness `kL`, stiffness at one normalized force `kI` and curviness `c`:
//! `Δ = min(0.1/kI, 0.1(xI − xZ))`, `xL = xZ + Δ`, `yL = kL(xL − (xZ + Δ/2))`, two corners
//! `(xZ, 0, 0) → (xL, yL, kL) → (xI, 1, kI)`; 0 to the left, slope `kI` to the right.
//! The optional `kL`, `kI`, `c` must be all set or all empty; empty ⇒ `kL = 0.2`,
//! `kI = 2/(e1 − e0)`, `c = 0.75`. Dimensionless.

use super::quintic_bezier::{
    scale_curviness, CurveSample, QuinticBezierSegment, SmoothSegmentedCurve,
};
use crate::MuscleError;

const NAME: &str = "FiberForceLengthCurve";

/// Properties of `FiberForceLengthCurve` (OpenSim defaults in [`Default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiberForceLengthParameters {
    /// Fibre strain where the passive force starts (0).
    pub strain_at_zero_force: f64,
    /// Fibre strain where the passive force equals the maximum isometric force (0.7).
    pub strain_at_one_norm_force: f64,
    /// Optional: stiffness at the end of the low-force region.
    pub stiffness_at_low_force: Option<f64>,
    /// Optional: stiffness at one normalized force.
    pub stiffness_at_one_norm_force: Option<f64>,
    /// Optional: curviness in [0, 1].
    pub curviness: Option<f64>,
}

impl Default for FiberForceLengthParameters {
    fn default() -> Self {
        Self {
            strain_at_zero_force: 0.0,
            strain_at_one_norm_force: 0.7,
            stiffness_at_low_force: None,
            stiffness_at_one_norm_force: None,
            curviness: None,
        }
    }
}

/// The passive fibre force–length curve, control points precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct FiberForceLengthCurve {
    params: FiberForceLengthParameters,
    in_use: (f64, f64, f64),
    curve: SmoothSegmentedCurve,
}

impl FiberForceLengthCurve {
    /// Builds the curve; errors as OpenSim: optional parameters partly set, `e1 ≤ e0`,
    /// `kI ≤ 1/(e1 − e0)`, `kL ∉ (0, 1/(e1 − e0))`, curviness outside `[0, 1]`.
    pub fn new(p: FiberForceLengthParameters) -> Result<Self, MuscleError> {
        let bad = |m: String| {
            Err(MuscleError::InvalidCurveParameter {
                curve: NAME,
                message: m,
            })
        };
        let (e0, e1) = (p.strain_at_zero_force, p.strain_at_one_norm_force);
        let (k_low, k_iso, curviness) = match (
            p.stiffness_at_low_force,
            p.stiffness_at_one_norm_force,
            p.curviness,
        ) {
            (Some(kl), Some(ki), Some(c)) => (kl, ki, c),
            (None, None, None) => (0.2, 2.0 / (e1 - e0), 0.75),
            _ => {
                return bad("optional parameters stiffness_at_low_force, \
                                stiffness_at_one_norm_force and curviness must either all be \
                                set or all be empty"
                    .into())
            }
        };
        if !(e1 > e0) {
            return bad(format!(
                "strain_at_one_norm_force ({e1}) must exceed strain_at_zero_force ({e0})"
            ));
        }
        if !(k_iso > 1.0 / (e1 - e0)) {
            return bad(format!(
                "stiffness_at_one_norm_force ({k_iso}) must exceed 1/(e1 - e0) = {}",
                1.0 / (e1 - e0)
            ));
        }
        if !(k_low > 0.0 && k_low < 1.0 / (e1 - e0)) {
            return bad(format!(
                "stiffness_at_low_force ({k_low}) must be in (0, {})",
                1.0 / (e1 - e0)
            ));
        }
        if !(0.0..=1.0).contains(&curviness) {
            return bad(format!("curviness ({curviness}) must be in [0, 1]"));
        }
        let c = scale_curviness(curviness);
        let x_zero = 1.0 + e0;
        let x_iso = 1.0 + e1;
        let delta = (0.1 * (1.0 / k_iso)).min(0.1 * (x_iso - x_zero));
        let x_low = x_zero + delta;
        let x_foot = x_zero + 0.5 * (x_low - x_zero);
        let y_low = k_low * (x_low - x_foot);
        let segments = vec![
            QuinticBezierSegment::corner(NAME, x_zero, 0.0, 0.0, x_low, y_low, k_low, c)?,
            QuinticBezierSegment::corner(NAME, x_low, y_low, k_low, x_iso, 1.0, k_iso, c)?,
        ];
        Ok(Self {
            params: p,
            in_use: (k_low, k_iso, curviness),
            curve: SmoothSegmentedCurve::new(segments, (x_zero, x_iso), (0.0, 1.0), (0.0, k_iso)),
        })
    }

    /// The parameters the curve was built from.
    pub fn parameters(&self) -> &FiberForceLengthParameters {
        &self.params
    }

    /// `(stiffness_at_low_force, stiffness_at_one_norm_force, curviness)` actually used.
    pub fn parameters_in_use(&self) -> (f64, f64, f64) {
        self.in_use
    }

    /// `fpe(l̃)`.
    #[inline]
    pub fn value(&self, norm_fiber_length: f64) -> f64 {
        self.curve.value(norm_fiber_length)
    }

    /// `(fpe, dfpe/dl̃)`.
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
