//! The initial fibre length of OpenSim's deprecated muscles: `computeIsometricForce`
//! (`Schutte1993Muscle_Deprecated`, `Delp1990Muscle_Deprecated`, called by
//! `ActivationFiberLengthMuscle_Deprecated::computeInitialFiberEquilibrium` with the activation
//! *state*, which `initSystem` has just set to 0).
//!
//! Find `lᶜᴱ` with `F_T = F_iso·fse(ε)` equal to `F_iso(a·fal⁺ + fpe⁺)·cos φ`, `ε = lᵀ/l_s − 1`,
//! `lᵀ = L − lᶜᴱ cos φ` (`fal⁺`, `fpe⁺` the curves clamped at 0, `fse = 0` for `ε < 0`), reproduced
//! step for step from SIMM's old routine:
//! * `l_s` below 2e-13 m: no tendon, `lᶜᴱ = L / cos(atan(w/L))`, `w = l_opt sin φ_opt`;
//! * `L < l_s`: slack, `lᶜᴱ = w`, no force;
//! * otherwise a first guess (Schutte: `l_opt`; Delp: `L − l_s`); a tendon shorter than `l_s` is
//!   set to `l_s` and `lᶜᴱ = (L − l_s)/cos(atan(w/(L − l_s)))`, at least `w`;
//! * at most 100 iterations until `|F_T − F_M cos φ| ≤ 0.01 N`: when the error changes sign, a
//!   secant step back towards the previous length (fraction `|e|/(|e| + |e_old|)`); otherwise a
//!   step of `|e|/(k_M/cos φ + k_T)` towards equilibrium (at most `l_opt/2`), with
//!   `k_T = max(F_iso·fse(ε)/l_s, (a·fal⁺ + fpe⁺)·1200·F_iso/(32·l_s))` (the curve's *value*, not
//!   its slope, as in SIMM) and `k_M = F_iso/l_opt·(fal + fpe)`; after each step a tendon below
//!   `l_s` is reset as above (without the `w` floor).
//!
//! OpenSim never reports failure: after 100 iterations the last length is used (behaviour 65).

use crate::deprecated_pennation::calc_pennation;

/// SIMM's `ROUNDOFF_ERROR` (2e-13), OpenSim's zero test in these muscles.
pub const ROUNDOFF_ERROR: f64 = 0.000_000_000_000_2;

/// Iteration cap (OpenSim's `MAX_ITERATIONS`, 100).
pub const MAX_ITERATIONS: usize = 100;

/// Force tolerance in N (OpenSim's `ERROR_LIMIT`, 0.01 whatever `F_iso` is).
pub const ERROR_LIMIT: f64 = 0.01;

/// What the solver needs of a deprecated muscle (normalized curves and its constants).
pub(crate) trait IsometricCurves {
    /// Active force–length curve value at `l̃ᶜᴱ` (not clamped).
    fn active(&self, norm_fiber_length: f64) -> f64;
    /// Passive force–length value at `l̃ᶜᴱ` and zero fibre velocity (not clamped).
    fn passive(&self, norm_fiber_length: f64) -> f64;
    /// Tendon force–length curve value at strain `ε` (not clamped).
    fn tendon(&self, strain: f64) -> f64;
}

/// The muscle constants the solver uses (SI).
#[derive(Debug, Clone, Copy)]
pub(crate) struct IsometricConstants {
    pub max_isometric_force: f64,
    pub optimal_fiber_length: f64,
    pub tendon_slack_length: f64,
    pub pennation_angle_at_optimal: f64,
    /// Delp clamps the passive force at 0 in the no-tendon branch, Schutte does not.
    pub clamp_passive_without_tendon: bool,
    /// The first fibre-length guess.
    pub first_guess: FirstGuess,
}

/// The first guess of the iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FirstGuess {
    /// `l_opt` (Schutte).
    OptimalFiberLength,
    /// `L − l_s` (Delp).
    PathMinusSlack,
}

/// The solver's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsometricForce {
    /// The fibre-length state to set (m).
    pub fiber_length: f64,
    /// Tendon force at the last iterate (N).
    pub tendon_force: f64,
    /// Passive fibre force at the last iterate (N).
    pub passive_force: f64,
    /// Last force error `F_T − F_M cos φ` (N).
    pub error_force: f64,
    /// Iterations taken (0 for the closed-form branches).
    pub iterations: usize,
}

/// SIMM's `DSIGN`: 1 for `x ≥ 0`, else −1 (−1 for NaN).
fn dsign(x: f64) -> i32 {
    if x >= 0.0 {
        1
    } else {
        -1
    }
}

/// `computeIsometricForce` at activation `activation` (used as given, not clamped) and path
/// length `path_length` (m).
pub(crate) fn compute_isometric_force(
    curves: &impl IsometricCurves,
    c: &IsometricConstants,
    activation: f64,
    path_length: f64,
) -> IsometricForce {
    let (fiso, ofl, tsl, pen) = (
        c.max_isometric_force,
        c.optimal_fiber_length,
        c.tendon_slack_length,
        c.pennation_angle_at_optimal,
    );
    let length = path_length;
    let muscle_width = ofl * pen.sin();
    if tsl < ROUNDOFF_ERROR {
        let cos_factor = (muscle_width / length).atan().cos();
        let lce = length / cos_factor;
        let mut active = curves.active(lce / ofl) * activation * fiso;
        if active < 0.0 {
            active = 0.0;
        }
        let mut passive = curves.passive(lce / ofl) * fiso;
        if c.clamp_passive_without_tendon && passive < 0.0 {
            passive = 0.0;
        }
        return IsometricForce {
            fiber_length: lce,
            tendon_force: (active + passive) * cos_factor,
            passive_force: passive,
            error_force: 0.0,
            iterations: 0,
        };
    }
    if length < tsl {
        return IsometricForce {
            fiber_length: muscle_width,
            tendon_force: 0.0,
            passive_force: 0.0,
            error_force: 0.0,
            iterations: 0,
        };
    }
    let mut lce = match c.first_guess {
        FirstGuess::OptimalFiberLength => ofl,
        FirstGuess::PathMinusSlack => length - tsl,
    };
    let mut cos_factor = calc_pennation(lce, ofl, pen).cos();
    let mut tendon_length = length - lce * cos_factor;
    if tendon_length < tsl {
        tendon_length = tsl;
        cos_factor = (muscle_width / (length - tendon_length)).atan().cos();
        lce = (length - tendon_length) / cos_factor;
        if lce < muscle_width {
            lce = muscle_width;
        }
    }

    let mut old_fiber_length = f64::NAN;
    let mut error_force = 0.0;
    let mut tendon_force = 0.0;
    let mut passive = 0.0;
    let mut iterations = 0;
    for i in 0..MAX_ITERATIONS {
        iterations = i + 1;
        let lce_n = lce / ofl;
        let mut active = curves.active(lce_n) * activation;
        if active < 0.0 {
            active = 0.0;
        }
        passive = curves.passive(lce_n);
        if passive < 0.0 {
            passive = 0.0;
        }
        let fiber_force = (active + passive) * fiso * cos_factor;
        let tendon_strain = tendon_length / tsl - 1.0;
        tendon_force = if tendon_strain < 0.0 {
            0.0
        } else {
            curves.tendon(tendon_strain) * fiso
        };
        let mut old_error_force = error_force;
        error_force = tendon_force - fiber_force;
        if error_force.abs() <= ERROR_LIMIT {
            break;
        }
        if i == 0 {
            old_error_force = error_force;
        }
        if dsign(error_force) != dsign(old_error_force) {
            let percent = error_force.abs() / (error_force.abs() + old_error_force.abs());
            let tmp_fiber_length = old_fiber_length;
            old_fiber_length = lce;
            lce += percent * (tmp_fiber_length - lce);
        } else {
            // SIMM's constants: tendon elastic modulus 1200, maximum stress 32
            let mut tendon_stiffness = curves.tendon(tendon_strain) * fiso / tsl;
            let min_tendon_stiffness = (active + passive) * 1200.0 * fiso / (32.0 * tsl);
            if tendon_stiffness < min_tendon_stiffness {
                tendon_stiffness = min_tendon_stiffness;
            }
            let fiber_stiffness = fiso / ofl * (curves.active(lce_n) + curves.passive(lce_n));
            let mut length_change =
                (error_force / (fiber_stiffness / cos_factor + tendon_stiffness)).abs();
            if (length_change / ofl).abs() > 0.5 {
                length_change = 0.5 * ofl;
            }
            old_fiber_length = lce;
            if error_force > 0.0 {
                lce += length_change;
            } else {
                lce -= length_change;
            }
        }
        cos_factor = calc_pennation(lce, ofl, pen).cos();
        tendon_length = length - lce * cos_factor;
        if tendon_length < tsl {
            tendon_length = tsl;
            cos_factor = (muscle_width / (length - tendon_length)).atan().cos();
            lce = (length - tendon_length) / cos_factor;
        }
    }
    IsometricForce {
        fiber_length: lce,
        tendon_force,
        passive_force: passive * fiso,
        error_force,
        iterations,
    }
}
