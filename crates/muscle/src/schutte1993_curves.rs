//! The curves of `Schutte1993Muscle_Deprecated` (OpenSim 4.6): class-default splines and the
//! exponential passive force–length relation.
//!
//! The tendon, active and passive force–length curves are `Function` properties of the file.
//! Absent ones are OpenSim's constructed defaults, the `SimmSpline`s below (SIMM's tables: tendon
//! force over strain, active and passive fibre force over `l̃ᶜᴱ`). The passive curve has a quirk
//! (behaviour 63): when the file does **not** state `passive_force_length_curve`, OpenSim does not
//! evaluate its default spline but Raasch and Schutte's exponential `e^{8(l̃ᶜᴱ − 1)}/e⁴`
//! (`calcNonzeroPassiveForce`, 1 at `l̃ᶜᴱ = 1.5`, never 0); a stated curve — even one equal to the
//! default — is evaluated as given.

use handsim_functions::Function;

/// Abscissae (tendon strain) of the default `tendon_force_length_curve`.
pub const TENDON_X: [f64; 17] = [
    -10.0, -0.002, -0.001, 0.0, 0.00131, 0.00281, 0.00431, 0.00581, 0.00731, 0.00881, 0.0103,
    0.0118, 0.0123, 9.2, 9.201, 9.202, 20.0,
];
/// Ordinates (normalized force) of the default `tendon_force_length_curve`.
pub const TENDON_Y: [f64; 17] = [
    0.0, 0.0, 0.0, 0.0, 0.0108, 0.0257, 0.0435, 0.0652, 0.0915, 0.123, 0.161, 0.208, 0.227, 345.0,
    345.0, 345.0, 345.0,
];
/// Abscissae (l̃ᶜᴱ) of the default `active_force_length_curve`.
pub const ACTIVE_X: [f64; 21] = [
    -5.307692, -4.307692, -1.923077, -0.884615, -0.269231, 0.230769, 0.461538, 0.52725, 0.62875,
    0.71875, 0.86125, 1.045, 1.2175, 1.43875, 1.5, 1.615385, 2.0, 2.961538, 3.692308, 5.461538,
    9.901902,
];
/// Ordinates of the default `active_force_length_curve`.
pub const ACTIVE_Y: [f64; 21] = [
    0.012188, 0.021899, 0.036466, 0.052493, 0.075312, 0.114158, 0.157859, 0.226667, 0.636667,
    0.856667, 0.95, 0.993333, 0.77, 0.246667, 0.193821, 0.133252, 0.072683, 0.044417, 0.036341,
    0.021899, 0.007332,
];
/// Abscissae (l̃ᶜᴱ) of the default `passive_force_length_curve` (stated in files OpenSim wrote).
pub const PASSIVE_X: [f64; 13] = [
    -5.0, 0.998, 0.999, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5.0,
];
/// Ordinates of the default `passive_force_length_curve`.
pub const PASSIVE_Y: [f64; 13] = [
    0.0, 0.0, 0.0, 0.0, 0.035, 0.12, 0.26, 0.55, 1.17, 2.0, 2.0, 2.0, 2.0,
];

fn spline(x: &[f64], y: &[f64]) -> Function {
    // the tables are increasing, finite and of equal length: construction cannot fail
    Function::simm_spline(x.to_vec(), y.to_vec()).unwrap_or(Function::Constant(f64::NAN))
}

/// The default tendon force–length curve (normalized force of tendon strain).
pub fn default_tendon_force_length_curve() -> Function {
    spline(&TENDON_X, &TENDON_Y)
}

/// The default active force–length curve (normalized force of `l̃ᶜᴱ`).
pub fn default_active_force_length_curve() -> Function {
    spline(&ACTIVE_X, &ACTIVE_Y)
}

/// The default passive force–length *spline* (what files written by OpenSim state; an absent
/// property means [`exponential_passive_force`] instead).
pub fn default_passive_force_length_curve() -> Function {
    spline(&PASSIVE_X, &PASSIVE_Y)
}

/// Raasch and Schutte's passive force–length relation `e^{8(l̃ᶜᴱ − 1)}/e⁴`.
#[inline]
pub fn exponential_passive_force(norm_fiber_length: f64) -> f64 {
    (8.0 * (norm_fiber_length - 1.0)).exp() / 4.0f64.exp()
}

/// Its slope `8·e^{8(l̃ᶜᴱ − 1)}/e⁴`.
#[inline]
pub fn exponential_passive_force_slope(norm_fiber_length: f64) -> f64 {
    8.0 * exponential_passive_force(norm_fiber_length)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_tables_build_and_exponential_is_one_at_one_and_a_half() {
        for f in [
            default_tendon_force_length_curve(),
            default_active_force_length_curve(),
            default_passive_force_length_curve(),
        ] {
            assert!(matches!(f, Function::SimmSpline(_)));
        }
        assert!((exponential_passive_force(1.5) - 1.0).abs() < 1e-15);
    }
}
