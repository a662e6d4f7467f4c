//! `Schutte1993Muscle_Deprecated` (OpenSim 4.6, `OpenSim/Actuators/Schutte1993Muscle_Deprecated.cpp`):
//! parameters with OpenSim's class defaults and the per-evaluation quantities
//! (`computeActuation`).
//!
//! An `ActivationFiberLengthMuscle_Deprecated` with two states, activation `a` and fibre length
//! `lᶜᴱ`, both used as they are (no clamps), computed in SIMM's normalized units — lengths over
//! `l_opt`, time over `time_scale` τ — and converted back at the end:
//! 1. `ȧ = (e − a)(a₁e + a₂)/τ` if the excitation `e ≥ a`, else `(e − a)a₂/τ`
//!    (`activation1` a₁, `activation2` a₂; `e` the control as given);
//! 2. `l̃ᶜᴱ = lᶜᴱ/l_opt`, `φ` from [`calc_pennation`]`(l̃ᶜᴱ, 1, φ_opt)`, normalized tendon length
//!    `l̃ᵀ = L/l_opt − l̃ᶜᴱ cos φ`, tendon strain `ε = (l̃ᵀ − l̃_s)/l̃_s` with `l̃_s = l_s/l_opt`,
//!    `fse = 0` if `ε < 0` else the tendon curve at `ε`;
//! 3. `fpe` the passive curve at `l̃ᶜᴱ` (the exponential when the file states none, behaviour 63),
//!    `fal = max(0, active curve)`;
//! 4. `|cos φ| ≤ 2e-13` (fibres at 90°): `l̇ᶜᴱ = 0` while the tendon is slack, otherwise a stiff-tendon
//!    estimate `L̇·τ/l_opt·cos φ'` with `φ'` the pennation of a fibre `√(h² + w²)/l_opt` long,
//!    `h = L/l_opt − l_s` (OpenSim mixes a normalized and a metric length here; kept), `w = l_opt
//!    sin φ_opt`; otherwise `F_v = max(0, fse/cos φ − fpe)` and `l̇ᶜᴱ` from
//!    [`crate::schutte1993_force_velocity::fiber_velocity`];
//! 5. `d(lᶜᴱ)/dt = ṽ·l_opt/τ`, tendon force (the path's tension) `F_iso·fse`, passive force
//!    `F_iso·fpe`.
//!
//! OpenSim checks none of the properties; [`Schutte1993Muscle::new`] rejects the values that
//! only give NaN or division by zero (`l_opt`, `l_s`, τ, damping ≤ 0; F_iso < 0) and, as every
//! `ActivationFiberLengthMuscle_Deprecated` in OpenSim 4.6 (`addToSystem` throws "flag is not
//! currently implemented"), `ignore_tendon_compliance` and `ignore_activation_dynamics`.
//!
//! The reported quantities are OpenSim's getters: pennation from
//! `calc_pennation(lᶜᴱ, l_opt, φ_opt)` (metres, as `calcMuscleLengthInfo`; it can differ from the
//! normalized call of step 2 in the last bit), fibre force `F_T/cos φ`, active fibre force = fibre
//! force − passive force. What OpenSim does not compute for this class (tendon and pennation
//! velocities, force–velocity multiplier, stiffnesses) is NaN.

use handsim_functions::Function;

use crate::deprecated_isometric_force::{
    compute_isometric_force, FirstGuess, IsometricConstants, IsometricCurves, IsometricForce,
    ROUNDOFF_ERROR,
};
use crate::deprecated_pennation::calc_pennation;
use crate::millard2012::{DynamicsInfo, LengthInfo, MuscleEvaluation, MuscleInput, VelocityInfo};
use crate::schutte1993_curves::{
    default_active_force_length_curve, default_tendon_force_length_curve,
    exponential_passive_force, exponential_passive_force_slope,
};
use crate::schutte1993_force_velocity::fiber_velocity;
use crate::MuscleError;

/// Properties of a `Schutte1993Muscle_Deprecated` as they appear in an .osim file. [`Default`]
/// gives OpenSim 4.6's class defaults; an absent curve is `None` (the class-default spline, and
/// for the passive curve the exponential).
#[derive(Debug, Clone, PartialEq)]
pub struct Schutte1993Parameters {
    /// `max_isometric_force` F_iso (N), default 1000.
    pub max_isometric_force: f64,
    /// `optimal_fiber_length` l_opt (m), default 0.1.
    pub optimal_fiber_length: f64,
    /// `tendon_slack_length` l_s (m), default 0.2.
    pub tendon_slack_length: f64,
    /// `pennation_angle_at_optimal` φ_opt (rad), default 0.
    pub pennation_angle_at_optimal: f64,
    /// `max_contraction_velocity` (l_opt/s), default 10; only reported (normalized velocity).
    pub max_contraction_velocity: f64,
    /// `ignore_tendon_compliance`, default false; true is rejected (not implemented in OpenSim).
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics`, default false; true is rejected (not implemented in OpenSim).
    pub ignore_activation_dynamics: bool,
    /// `time_scale` τ (s), default 0.1.
    pub time_scale: f64,
    /// `activation1` a₁, default 7.667.
    pub activation1: f64,
    /// `activation2` a₂, default 1.459854.
    pub activation2: f64,
    /// `damping` d, default 0.1.
    pub damping: f64,
    /// `tendon_force_length_curve` (normalized force of tendon strain), `None` = default spline.
    pub tendon_force_length_curve: Option<Function>,
    /// `active_force_length_curve` (of `l̃ᶜᴱ`), `None` = default spline.
    pub active_force_length_curve: Option<Function>,
    /// `passive_force_length_curve` (of `l̃ᶜᴱ`), `None` = the exponential (behaviour 63).
    pub passive_force_length_curve: Option<Function>,
    /// Initial activation state (not a property: OpenSim starts the state at 0).
    pub default_activation: f64,
    /// Initial fibre-length state before equilibrium (m; not a property: OpenSim starts at 0).
    pub default_fiber_length: f64,
}

impl Default for Schutte1993Parameters {
    fn default() -> Self {
        Self {
            max_isometric_force: 1000.0,
            optimal_fiber_length: 0.1,
            tendon_slack_length: 0.2,
            pennation_angle_at_optimal: 0.0,
            max_contraction_velocity: 10.0,
            ignore_tendon_compliance: false,
            ignore_activation_dynamics: false,
            time_scale: 0.1,
            activation1: 7.667,
            activation2: 1.459854,
            damping: 0.1,
            tendon_force_length_curve: None,
            active_force_length_curve: None,
            passive_force_length_curve: None,
            default_activation: 0.0,
            default_fiber_length: 0.0,
        }
    }
}

/// The passive force–length relation in use.
#[derive(Debug, Clone, PartialEq)]
enum Passive {
    /// `e^{8(l̃ − 1)}/e⁴` (no curve in the file).
    Exponential,
    /// The file's curve.
    Curve(Function),
}

/// The curves as the muscle evaluates them.
#[derive(Debug, Clone, PartialEq)]
struct Curves {
    tendon: Function,
    active: Function,
    passive: Passive,
}

impl IsometricCurves for Curves {
    fn active(&self, norm_fiber_length: f64) -> f64 {
        self.active.value1(norm_fiber_length)
    }
    fn passive(&self, norm_fiber_length: f64) -> f64 {
        match &self.passive {
            Passive::Exponential => exponential_passive_force(norm_fiber_length),
            Passive::Curve(f) => f.value1(norm_fiber_length),
        }
    }
    fn tendon(&self, strain: f64) -> f64 {
        self.tendon.value1(strain)
    }
}

/// A finalized Schutte1993Muscle_Deprecated. Immutable, `Send + Sync`.
#[derive(Debug, Clone, PartialEq)]
pub struct Schutte1993Muscle {
    params: Schutte1993Parameters,
    curves: Curves,
}

impl Schutte1993Muscle {
    /// Checks the properties (see the module documentation) and builds the curves.
    pub fn new(params: Schutte1993Parameters) -> Result<Self, MuscleError> {
        let p = &params;
        if p.ignore_activation_dynamics {
            return Err(MuscleError::invalid_property(
                "ignore_activation_dynamics",
                1.0,
                "Schutte1993Muscle_Deprecated::ignore_activation_dynamics flag is not currently implemented",
            ));
        }
        if p.ignore_tendon_compliance {
            return Err(MuscleError::invalid_property(
                "ignore_tendon_compliance",
                1.0,
                "Schutte1993Muscle_Deprecated::ignore_tendon_compliance flag is not currently implemented",
            ));
        }
        let positive = [
            ("optimal_fiber_length", p.optimal_fiber_length),
            ("tendon_slack_length", p.tendon_slack_length),
            ("time_scale", p.time_scale),
            ("damping", p.damping),
        ];
        for (name, value) in positive {
            if !(value >= ROUNDOFF_ERROR) {
                return Err(MuscleError::invalid_property(name, value, "must be > 0"));
            }
        }
        if !(p.max_isometric_force >= 0.0) {
            return Err(MuscleError::invalid_property(
                "max_isometric_force",
                p.max_isometric_force,
                "must be >= 0",
            ));
        }
        let curves = Curves {
            tendon: p
                .tendon_force_length_curve
                .clone()
                .unwrap_or_else(default_tendon_force_length_curve),
            active: p
                .active_force_length_curve
                .clone()
                .unwrap_or_else(default_active_force_length_curve),
            passive: match &p.passive_force_length_curve {
                None => Passive::Exponential,
                Some(f) => Passive::Curve(f.clone()),
            },
        };
        Ok(Self { params, curves })
    }

    /// The properties.
    pub fn parameters(&self) -> &Schutte1993Parameters {
        &self.params
    }

    /// Whether the passive force is Raasch and Schutte's exponential (no curve in the file).
    pub fn passive_is_exponential(&self) -> bool {
        self.curves.passive == Passive::Exponential
    }

    /// The passive force–length value at `l̃ᶜᴱ` (OpenSim's `calcNonzeroPassiveForce` at zero
    /// velocity).
    pub fn passive_force_multiplier(&self, norm_fiber_length: f64) -> f64 {
        self.curves.passive(norm_fiber_length)
    }

    /// The active force–length curve value at `l̃ᶜᴱ` (not clamped).
    pub fn active_force_length_multiplier(&self, norm_fiber_length: f64) -> f64 {
        self.curves.active(norm_fiber_length)
    }

    /// Tendon force–length value at normalized tendon length `l̃ᵀ = lᵀ/l_opt` (OpenSim's
    /// `calcTendonForce`: 0 for a negative strain).
    pub fn tendon_force_multiplier(&self, norm_tendon_length: f64) -> f64 {
        let p = &self.params;
        let norm_resting_length = p.tendon_slack_length / p.optimal_fiber_length;
        let strain = (norm_tendon_length - norm_resting_length) / norm_resting_length;
        if strain < 0.0 {
            0.0
        } else {
            self.curves.tendon(strain)
        }
    }

    /// The initial fibre length OpenSim computes (`computeIsometricForce`) at activation
    /// `activation` (the state, as given) and path length `path_length` (m).
    pub fn isometric_force(&self, activation: f64, path_length: f64) -> IsometricForce {
        let p = &self.params;
        compute_isometric_force(
            &self.curves,
            &IsometricConstants {
                max_isometric_force: p.max_isometric_force,
                optimal_fiber_length: p.optimal_fiber_length,
                tendon_slack_length: p.tendon_slack_length,
                pennation_angle_at_optimal: p.pennation_angle_at_optimal,
                clamp_passive_without_tendon: false,
                first_guess: FirstGuess::OptimalFiberLength,
            },
            activation,
            path_length,
        )
    }

    /// One evaluation (`computeActuation` and OpenSim's getters); `input.activation` and
    /// `input.fiber_length` are the states. A caller whose muscle is disabled sets the
    /// derivatives to 0, as OpenSim does.
    pub fn evaluate(&self, input: &MuscleInput) -> Result<MuscleEvaluation, MuscleError> {
        let p = &self.params;
        let (ofl, tsl, fiso, pen, tau) = (
            p.optimal_fiber_length,
            p.tendon_slack_length,
            p.max_isometric_force,
            p.pennation_angle_at_optimal,
            p.time_scale,
        );
        let e = input.excitation;
        let a = input.activation;
        let lce = input.fiber_length;
        let lce_n = lce / ofl;

        let activation_rate = if e >= a {
            (e - a) * (p.activation1 * e + p.activation2)
        } else {
            (e - a) * p.activation2
        };
        let ca = calc_pennation(lce_n, 1.0, pen).cos();
        let path_n = input.path_length / ofl;
        let tendon_n = path_n - lce_n * ca;
        let fse = self.tendon_force_multiplier(tendon_n);
        // calcNonzeroPassiveForce(l̃, 0): the damping term is d·0
        let fpe = self.curves.passive(lce_n) + p.damping * 0.0;
        let fal_raw = self.curves.active(lce_n);
        let fal = if fal_raw < 0.0 { 0.0 } else { fal_raw };

        let dlce_n = if ca.abs() <= ROUNDOFF_ERROR {
            if fse.abs() <= ROUNDOFF_ERROR {
                0.0
            } else {
                // OpenSim subtracts the slack length in metres from a normalized length
                let h = path_n - tsl;
                let w = ofl * pen.sin();
                let new_lce_n = (h * h + w * w).sqrt() / ofl;
                let new_ca = calc_pennation(new_lce_n, 1.0, pen).cos();
                input.lengthening_speed * tau / ofl * new_ca
            }
        } else {
            let mut vdf = fse / ca - fpe;
            if vdf < 0.0 {
                vdf = 0.0;
            }
            fiber_velocity(a, fal, vdf, p.damping)
        };
        let activation_derivative = activation_rate / tau;
        let fiber_velocity = dlce_n * ofl / tau;
        let tendon_force = fse * fiso;
        let passive_force = fpe * fiso;

        // OpenSim's getters (calcMuscleLengthInfo works in metres)
        let phi = calc_pennation(lce, ofl, pen);
        let (cos_phi, sin_phi) = (phi.cos(), phi.sin());
        let tendon_length = input.path_length - lce * cos_phi;
        let passive_slope = match &self.curves.passive {
            Passive::Exponential => exponential_passive_force_slope(lce_n),
            Passive::Curve(f) => f.d1(lce_n),
        };
        let length = LengthInfo {
            fiber_length: lce,
            norm_fiber_length: lce_n,
            pennation_angle: phi,
            cos_pennation_angle: cos_phi,
            sin_pennation_angle: sin_phi,
            fiber_length_along_tendon: lce * cos_phi,
            tendon_length,
            norm_tendon_length: tendon_length / tsl,
            tendon_strain: tendon_length / tsl - 1.0,
            active_force_length_multiplier: fal_raw,
            active_force_length_slope: self.curves.active.d1(lce_n),
            passive_force_multiplier: fpe,
            passive_force_slope: passive_slope,
        };
        let velocity = VelocityInfo {
            fiber_velocity,
            norm_fiber_velocity: fiber_velocity / (ofl * p.max_contraction_velocity),
            fiber_velocity_along_tendon: f64::NAN,
            pennation_angular_velocity: f64::NAN,
            tendon_velocity: f64::NAN,
            norm_tendon_velocity: f64::NAN,
            force_velocity_multiplier: f64::NAN,
            fiber_state_clamped: false,
            tendon_force_multiplier: fse,
            tendon_stiffness: f64::NAN,
        };
        // OpenSim's getFiberForce guards |cos φ| < SimTK::Zero, which is 0: it always divides
        let fiber_force = tendon_force / cos_phi;
        let dynamics = DynamicsInfo {
            activation: a,
            fiber_force,
            fiber_force_along_tendon: tendon_force,
            norm_fiber_force: fiber_force / fiso,
            active_fiber_force: fiber_force - passive_force,
            passive_fiber_force: passive_force,
            passive_fiber_elastic_force: passive_force,
            passive_fiber_damping_force: 0.0,
            tendon_force,
            norm_tendon_force: fse,
            fiber_stiffness: f64::NAN,
            fiber_stiffness_along_tendon: f64::NAN,
            tendon_stiffness: f64::NAN,
        };
        Ok(MuscleEvaluation {
            length,
            velocity,
            dynamics,
            activation_derivative,
            fiber_length_derivative: fiber_velocity,
        })
    }
}

#[cfg(test)]
mod tests {
    // The design needs an immutable, shareable model: muscles must be Send + Sync.
    #[test]
    fn muscle_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<super::Schutte1993Muscle>();
    }
}
