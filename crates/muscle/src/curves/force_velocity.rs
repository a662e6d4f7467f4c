//! Force–velocity curve `fv(ṽ)` (OpenSim `ForceVelocityCurve`), `ṽ = l̇ᶜᴱ/(l_opt·v_max)`
//! (positive = lengthening), domain `[−1, 1]`.
//!
//! Four quintic Bézier corners, the first two with the concentric curviness, the last two with
//! the eccentric one:
//! `(−1, 0, sC) → (−0.9, yNC, sNC) → (0, 1, s_iso) → (0.9, yNE, sNE) → (1, fmax, sE)` with
//! `yNC = 0 + ½·sNC·0.1 + ½·sC·0.1` and `yNE = fmax − ½·sNE·0.1 − ½·sE·0.1`. Outside the domain the
//! curve continues linearly with slope `sC` (left) and `sE` (right). Dimensionless.

use super::quintic_bezier::{
    scale_curviness, CurveSample, QuinticBezierSegment, SmoothSegmentedCurve,
};
use crate::MuscleError;

const NAME: &str = "ForceVelocityCurve";

/// Properties of `ForceVelocityCurve` (OpenSim defaults in [`Default`]); also used by
/// [`super::ForceVelocityInverseCurve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceVelocityParameters {
    /// Slope at ṽ = −1 (0; `ForceVelocityInverseCurve` default 0.1).
    pub concentric_slope_at_vmax: f64,
    /// Slope at ṽ = −0.9 (0.25).
    pub concentric_slope_near_vmax: f64,
    /// Slope at ṽ = 0 (5).
    pub isometric_slope: f64,
    /// Slope at ṽ = 1 (0; `ForceVelocityInverseCurve` default 0.1).
    pub eccentric_slope_at_vmax: f64,
    /// Slope at ṽ = 0.9 (0.15).
    pub eccentric_slope_near_vmax: f64,
    /// fv at ṽ = 1 (1.4).
    pub max_eccentric_velocity_force_multiplier: f64,
    /// Curviness of the concentric corners (0.6).
    pub concentric_curviness: f64,
    /// Curviness of the eccentric corners (0.9).
    pub eccentric_curviness: f64,
}

impl Default for ForceVelocityParameters {
    fn default() -> Self {
        Self {
            concentric_slope_at_vmax: 0.0,
            concentric_slope_near_vmax: 0.25,
            isometric_slope: 5.0,
            eccentric_slope_at_vmax: 0.0,
            eccentric_slope_near_vmax: 0.15,
            max_eccentric_velocity_force_multiplier: 1.4,
            concentric_curviness: 0.6,
            eccentric_curviness: 0.9,
        }
    }
}

impl ForceVelocityParameters {
    /// The class defaults of `ForceVelocityInverseCurve` (slopes at vmax 0.1).
    pub fn inverse_defaults() -> Self {
        Self {
            concentric_slope_at_vmax: 0.1,
            eccentric_slope_at_vmax: 0.1,
            ..Self::default()
        }
    }
}

/// The four corners in (ṽ, fv) coordinates, shared by the curve and its inverse.
pub(crate) fn corners(
    curve: &'static str,
    p: &ForceVelocityParameters,
) -> Result<Vec<QuinticBezierSegment>, MuscleError> {
    let cc = scale_curviness(p.concentric_curviness);
    let ce = scale_curviness(p.eccentric_curviness);
    let (x_c, y_c, s_c) = (-1.0, 0.0, p.concentric_slope_at_vmax);
    let (x_nc, s_nc) = (-0.9, p.concentric_slope_near_vmax);
    let y_nc = y_c + 0.5 * s_nc * (x_nc - x_c) + 0.5 * s_c * (x_nc - x_c);
    let (x_iso, y_iso, s_iso) = (0.0, 1.0, p.isometric_slope);
    let (x_e, y_e, s_e) = (
        1.0,
        p.max_eccentric_velocity_force_multiplier,
        p.eccentric_slope_at_vmax,
    );
    let (x_ne, s_ne) = (0.9, p.eccentric_slope_near_vmax);
    let y_ne = y_e + 0.5 * s_ne * (x_ne - x_e) + 0.5 * s_e * (x_ne - x_e);
    Ok(vec![
        QuinticBezierSegment::corner(curve, x_c, y_c, s_c, x_nc, y_nc, s_nc, cc)?,
        QuinticBezierSegment::corner(curve, x_nc, y_nc, s_nc, x_iso, y_iso, s_iso, cc)?,
        QuinticBezierSegment::corner(curve, x_iso, y_iso, s_iso, x_ne, y_ne, s_ne, ce)?,
        QuinticBezierSegment::corner(curve, x_ne, y_ne, s_ne, x_e, y_e, s_e, ce)?,
    ])
}

pub(crate) fn check_curviness(
    curve: &'static str,
    p: &ForceVelocityParameters,
) -> Result<(), MuscleError> {
    for (name, c) in [
        ("concentric_curviness", p.concentric_curviness),
        ("eccentric_curviness", p.eccentric_curviness),
    ] {
        if !(0.0..=1.0).contains(&c) {
            return Err(MuscleError::InvalidCurveParameter {
                curve,
                message: format!("{name} ({c}) must be in [0, 1]"),
            });
        }
    }
    Ok(())
}

/// The force–velocity curve, control points precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceVelocityCurve {
    params: ForceVelocityParameters,
    curve: SmoothSegmentedCurve,
}

impl ForceVelocityCurve {
    /// Builds the curve; errors as OpenSim's factory: `fmax > 1`, `0 ≤ sC < 1`,
    /// `sC < sNC ≤ 1`, `s_iso > 1`, `0 ≤ sE < fmax − 1`, `sE ≤ sNE < fmax − 1`, curviness in
    /// `[0, 1]`.
    pub fn new(p: ForceVelocityParameters) -> Result<Self, MuscleError> {
        let fmax = p.max_eccentric_velocity_force_multiplier;
        let bad = |m: String| {
            Err(MuscleError::InvalidCurveParameter {
                curve: NAME,
                message: m,
            })
        };
        if !(fmax > 1.0) {
            return bad(format!(
                "max_eccentric_velocity_force_multiplier ({fmax}) must be > 1"
            ));
        }
        let (sc, snc, siso, se, sne) = (
            p.concentric_slope_at_vmax,
            p.concentric_slope_near_vmax,
            p.isometric_slope,
            p.eccentric_slope_at_vmax,
            p.eccentric_slope_near_vmax,
        );
        if !(sc >= 0.0 && sc < 1.0) {
            return bad(format!("concentric_slope_at_vmax ({sc}) must be in [0, 1)"));
        }
        if !(snc > sc && snc <= 1.0) {
            return bad(format!(
                "concentric_slope_near_vmax ({snc}) must be in (concentric_slope_at_vmax, 1]"
            ));
        }
        if !(siso > 1.0) {
            return bad(format!("isometric_slope ({siso}) must be > 1"));
        }
        if !(se >= 0.0 && se < fmax - 1.0) {
            return bad(format!(
                "eccentric_slope_at_vmax ({se}) must be in [0, {})",
                fmax - 1.0
            ));
        }
        if !(sne >= se && sne < fmax - 1.0) {
            return bad(format!(
                "eccentric_slope_near_vmax ({sne}) must be in [eccentric_slope_at_vmax, {})",
                fmax - 1.0
            ));
        }
        check_curviness(NAME, &p)?;
        let segments = corners(NAME, &p)?;
        Ok(Self {
            params: p,
            curve: SmoothSegmentedCurve::new(segments, (-1.0, 1.0), (0.0, fmax), (sc, se)),
        })
    }

    /// The parameters the curve was built from.
    pub fn parameters(&self) -> &ForceVelocityParameters {
        &self.params
    }

    /// `fv(ṽ)`.
    #[inline]
    pub fn value(&self, norm_fiber_velocity: f64) -> f64 {
        self.curve.value(norm_fiber_velocity)
    }

    /// `(fv, dfv/dṽ)`.
    #[inline]
    pub fn value_and_derivative(&self, norm_fiber_velocity: f64) -> (f64, f64) {
        self.curve.value_and_derivative(norm_fiber_velocity)
    }

    /// Value, first and second derivative.
    #[inline]
    pub fn sample(&self, norm_fiber_velocity: f64) -> CurveSample {
        self.curve.sample(norm_fiber_velocity)
    }

    /// The underlying segmented curve.
    pub fn curve(&self) -> &SmoothSegmentedCurve {
        &self.curve
    }
}
