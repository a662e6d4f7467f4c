//! The class-default force–velocity curve of `Delp1990Muscle_Deprecated` (OpenSim 4.6); its
//! tendon, active and passive force–length defaults are Schutte's tables
//! ([`crate::schutte1993_curves`]), and an absent passive curve is that spline (no exponential).

use handsim_functions::Function;

/// Abscissae (normalized fibre velocity, l_opt per `time_scale`) of the default
/// `force_velocity_curve`.
pub const FORCE_VELOCITY_X: [f64; 42] = [
    -1.001, -1.0, -0.95, -0.9, -0.85, -0.8, -0.75, -0.7, -0.65, -0.6, -0.55, -0.5, -0.45, -0.4,
    -0.35, -0.3, -0.25, -0.2, -0.15, -0.1, -0.05, 0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4,
    0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0,
];
/// Ordinates (force–velocity multiplier) of the default `force_velocity_curve`.
pub const FORCE_VELOCITY_Y: [f64; 42] = [
    0.0, 0.0, 0.010417, 0.021739, 0.034091, 0.047619, 0.0625, 0.078947, 0.097222, 0.117647,
    0.140625, 0.166667, 0.196429, 0.230769, 0.270833, 0.318182, 0.375, 0.444444, 0.53125, 0.642857,
    0.791667, 1.0, 1.482014, 1.601571, 1.655791, 1.686739, 1.706751, 1.720753, 1.731099, 1.739055,
    1.745365, 1.75049, 1.754736, 1.758312, 1.761364, 1.763999, 1.766298, 1.768321, 1.770115,
    1.771717, 1.773155, 1.774455,
];

/// The default force–velocity curve.
pub fn default_force_velocity_curve() -> Function {
    // the table is increasing, finite and of equal lengths: construction cannot fail
    Function::simm_spline(FORCE_VELOCITY_X.to_vec(), FORCE_VELOCITY_Y.to_vec())
        .unwrap_or(Function::Constant(f64::NAN))
}
