//! Tendon force–length curve `fse(l̃ᵀ)` (OpenSim `TendonForceLengthCurve`), `l̃ᵀ = lᵀ/l_slack`.
//!
//! With `e` = strain_at_one_norm_force, stiffness `kI`, toe-end force `fT` and curviness `c`:
//! `xI = 1 + e`, `xT = (fT − 1)/kI + xI`, `xF = 1 + (xT − 1)/10`, `yM = fT/2`,
//! `xM = (yM − 1)/kI + xI`, `sM = yM/(xM − xF)`, `xC = xF + (xM − xF)/2`, `yC = sM(xC − xF)`, two
//! corners `(1, 0, 0) → (xC, yC, sM) → (xT, fT, kI)`; 0 to the left, linear with slope `kI` to the
//! right of the toe (through `(1 + e, 1)`). Optional `kI`, `fT`, `c` all set or all empty; empty ⇒
//! `kI = 1.375/e`, `fT = 2/3`, `c = 0.5`. Dimensionless.

use super::quintic_bezier::{
    scale_curviness, CurveSample, QuinticBezierSegment, SmoothSegmentedCurve,
};
use crate::MuscleError;

const NAME: &str = "TendonForceLengthCurve";

/// Properties of `TendonForceLengthCurve` (OpenSim defaults in [`Default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TendonForceLengthParameters {
    /// Tendon strain at one normalized force (0.049).
    pub strain_at_one_norm_force: f64,
    /// Optional: stiffness at one normalized force.
    pub stiffness_at_one_norm_force: Option<f64>,
    /// Optional: normalized force at the end of the toe region, in (0, 1).
    pub norm_force_at_toe_end: Option<f64>,
    /// Optional: curviness in [0, 1].
    pub curviness: Option<f64>,
}

impl Default for TendonForceLengthParameters {
    fn default() -> Self {
        Self {
            strain_at_one_norm_force: 0.049,
            stiffness_at_one_norm_force: None,
            norm_force_at_toe_end: None,
            curviness: None,
        }
    }
}

/// The tendon force–length curve, control points precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct TendonForceLengthCurve {
    params: TendonForceLengthParameters,
    in_use: (f64, f64, f64),
    curve: SmoothSegmentedCurve,
}

impl TendonForceLengthCurve {
    /// Builds the curve; errors as OpenSim: optional parameters partly set, `e ≤ 0`,
    /// `fT ∉ (0, 1)`, `kI ≤ 1/e`, curviness outside `[0, 1]`.
    pub fn new(p: TendonForceLengthParameters) -> Result<Self, MuscleError> {
        let bad = |m: String| {
            Err(MuscleError::InvalidCurveParameter {
                curve: NAME,
                message: m,
            })
        };
        let e = p.strain_at_one_norm_force;
        let (k_iso, f_toe, curviness) = match (
            p.stiffness_at_one_norm_force,
            p.norm_force_at_toe_end,
            p.curviness,
        ) {
            (Some(k), Some(f), Some(c)) => (k, f, c),
            (None, None, None) => (1.375 / e, 2.0 / 3.0, 0.5),
            _ => {
                return bad("optional parameters stiffness_at_one_norm_force, \
                                norm_force_at_toe_end and curviness must either all be set or \
                                all be empty"
                    .into())
            }
        };
        if !(e > 0.0) {
            return bad(format!("strain_at_one_norm_force ({e}) must be > 0"));
        }
        if !(f_toe > 0.0 && f_toe < 1.0) {
            return bad(format!("norm_force_at_toe_end ({f_toe}) must be in (0, 1)"));
        }
        if !(k_iso > 1.0 / e) {
            return bad(format!(
                "stiffness_at_one_norm_force ({k_iso}) must exceed 1/strain = {}",
                1.0 / e
            ));
        }
        if !(0.0..=1.0).contains(&curviness) {
            return bad(format!("curviness ({curviness}) must be in [0, 1]"));
        }
        let c = scale_curviness(curviness);
        let x_iso = 1.0 + e;
        let y_iso = 1.0;
        let x_toe = (f_toe - 1.0) / k_iso + x_iso;
        let x_foot = 1.0 + (x_toe - 1.0) / 10.0;
        let y_foot = 0.0;
        let y_mid = f_toe * 0.5;
        let x_mid = (y_mid - y_iso) / k_iso + x_iso;
        let s_mid = (y_mid - y_foot) / (x_mid - x_foot);
        let x_ctrl = x_foot + 0.5 * (x_mid - x_foot);
        let y_ctrl = y_foot + s_mid * (x_ctrl - x_foot);
        let segments = vec![
            QuinticBezierSegment::corner(NAME, 1.0, 0.0, 0.0, x_ctrl, y_ctrl, s_mid, c)?,
            QuinticBezierSegment::corner(NAME, x_ctrl, y_ctrl, s_mid, x_toe, f_toe, k_iso, c)?,
        ];
        Ok(Self {
            params: p,
            in_use: (k_iso, f_toe, curviness),
            curve: SmoothSegmentedCurve::new(segments, (1.0, x_toe), (0.0, f_toe), (0.0, k_iso)),
        })
    }

    /// The parameters the curve was built from.
    pub fn parameters(&self) -> &TendonForceLengthParameters {
        &self.params
    }

    /// `(stiffness_at_one_norm_force, norm_force_at_toe_end, curviness)` actually used.
    pub fn parameters_in_use(&self) -> (f64, f64, f64) {
        self.in_use
    }

    /// `fse(l̃ᵀ)`.
    #[inline]
    pub fn value(&self, norm_tendon_length: f64) -> f64 {
        self.curve.value(norm_tendon_length)
    }

    /// `(fse, dfse/dl̃ᵀ)`.
    #[inline]
    pub fn value_and_derivative(&self, norm_tendon_length: f64) -> (f64, f64) {
        self.curve.value_and_derivative(norm_tendon_length)
    }

    /// Value, first and second derivative.
    #[inline]
    pub fn sample(&self, norm_tendon_length: f64) -> CurveSample {
        self.curve.sample(norm_tendon_length)
    }

    /// The underlying segmented curve.
    pub fn curve(&self) -> &SmoothSegmentedCurve {
        &self.curve
    }
}
