//! `Delp1990Muscle_Deprecated` (OpenSim 4.6, `OpenSim/Actuators/Delp1990Muscle_Deprecated.cpp`):
//! parameters with OpenSim's class defaults and the per-evaluation quantities
//! (`computeActuation`).
//!
//! An `ActivationFiberLengthMuscle_Deprecated` with a *third* state, the fibre velocity `v`: the
//! fibre has a mass between tendon and fibres, so its length is integrated twice. In SIMM's
//! normalized units (lengths over `l_opt`, time over `time_scale` τ, forces over F_iso), with the
//! states used as they are (no clamps, behaviour 65):
//! 1. `ȧ` as Schutte's ([`crate::schutte1993`]): `(e − a)(a₁e + a₂)/τ` if `e ≥ a`, else
//!    `(e − a)a₂/τ`;
//! 2. `ṽ = v·τ/l_opt`, `l̃ᶜᴱ = lᶜᴱ/l_opt`, `φ` = [`calc_pennation`]`(l̃ᶜᴱ, 1, φ_opt)`,
//!    `l̃ᵀ = L/l_opt − l̃ᶜᴱ cos φ`, `fse` from the tendon strain `(l̃ᵀ − l̃_s)/l̃_s` (0 if negative);
//! 3. fibre force `F̃ = a·fal(l̃ᶜᴱ)·fv(ṽ) + fpe(l̃ᶜᴱ)` (curves not clamped);
//! 4. `dṽ/dt̃ = (fse cos φ − F̃ cos²φ)/m̃ + ṽ² tan²φ / l̃ᶜᴱ`, `m̃ = mass·(l_opt/τ)²`;
//! 5. `d(lᶜᴱ)/dt = ṽ·l_opt/τ`, `dv/dt = (dṽ/dt̃)·l_opt/τ²`, tendon force `F_iso·fse`.
//!
//! Reported as Schutte's (pennation from `calc_pennation(lᶜᴱ, l_opt, φ_opt)`, active fibre force
//! `F_T/cos φ − F_iso·fpe`; NaN for what OpenSim does not compute). Its initial fibre length is
//! [`crate::deprecated_isometric_force`] starting from `L − l_s`; the velocity state starts at 0.

use handsim_functions::Function;

use crate::delp1990_curves::default_force_velocity_curve;
use crate::deprecated_isometric_force::{
    compute_isometric_force, FirstGuess, IsometricConstants, IsometricCurves, IsometricForce,
    ROUNDOFF_ERROR,
};
use crate::deprecated_pennation::calc_pennation;
use crate::millard2012::{DynamicsInfo, LengthInfo, MuscleEvaluation, MuscleInput, VelocityInfo};
use crate::schutte1993_curves::{
    default_active_force_length_curve, default_passive_force_length_curve,
    default_tendon_force_length_curve,
};
use crate::MuscleError;

/// Properties of a `Delp1990Muscle_Deprecated` as they appear in an .osim file. [`Default`]
/// gives OpenSim 4.6's class defaults; an absent curve is `None` (the class-default spline).
#[derive(Debug, Clone, PartialEq)]
pub struct Delp1990Parameters {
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
    /// `mass`, normalized mass between tendon and fibres, default 0.00287.
    pub mass: f64,
    /// `tendon_force_length_curve` (normalized force of tendon strain), `None` = default spline.
    pub tendon_force_length_curve: Option<Function>,
    /// `active_force_length_curve` (of `l̃ᶜᴱ`), `None` = default spline.
    pub active_force_length_curve: Option<Function>,
    /// `passive_force_length_curve` (of `l̃ᶜᴱ`), `None` = default spline.
    pub passive_force_length_curve: Option<Function>,
    /// `force_velocity_curve` (of the normalized fibre velocity), `None` = default spline.
    pub force_velocity_curve: Option<Function>,
}

impl Default for Delp1990Parameters {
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
            mass: 0.00287,
            tendon_force_length_curve: None,
            active_force_length_curve: None,
            passive_force_length_curve: None,
            force_velocity_curve: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Curves {
    tendon: Function,
    active: Function,
    passive: Function,
    force_velocity: Function,
}

impl IsometricCurves for Curves {
    fn active(&self, norm_fiber_length: f64) -> f64 {
        self.active.value1(norm_fiber_length)
    }
    fn passive(&self, norm_fiber_length: f64) -> f64 {
        self.passive.value1(norm_fiber_length)
    }
    fn tendon(&self, strain: f64) -> f64 {
        self.tendon.value1(strain)
    }
}

/// One evaluation: the two-state quantities plus the fibre-velocity state's derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delp1990Evaluation {
    /// Lengths, forces, `ȧ` and `d(lᶜᴱ)/dt` as for the other muscles.
    pub evaluation: MuscleEvaluation,
    /// `dv/dt` (m/s²), the derivative of the fibre-velocity state.
    pub fiber_velocity_derivative: f64,
}

/// A finalized Delp1990Muscle_Deprecated. Immutable, `Send + Sync`.
#[derive(Debug, Clone, PartialEq)]
pub struct Delp1990Muscle {
    params: Delp1990Parameters,
    curves: Curves,
}

impl Delp1990Muscle {
    /// Checks the properties (OpenSim checks none; as for Schutte, values that only give NaN or
    /// a division by zero — `l_opt`, `l_s`, τ, `mass` ≤ 0, F_iso < 0 — and the two `ignore_*`
    /// flags are rejected) and builds the curves.
    pub fn new(params: Delp1990Parameters) -> Result<Self, MuscleError> {
        let p = &params;
        if p.ignore_activation_dynamics {
            return Err(MuscleError::invalid_property(
                "ignore_activation_dynamics",
                1.0,
                "Delp1990Muscle_Deprecated::ignore_activation_dynamics flag is not currently implemented",
            ));
        }
        if p.ignore_tendon_compliance {
            return Err(MuscleError::invalid_property(
                "ignore_tendon_compliance",
                1.0,
                "Delp1990Muscle_Deprecated::ignore_tendon_compliance flag is not currently implemented",
            ));
        }
        let positive = [
            ("optimal_fiber_length", p.optimal_fiber_length),
            ("tendon_slack_length", p.tendon_slack_length),
            ("time_scale", p.time_scale),
            ("mass", p.mass),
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
        let or = |f: &Option<Function>, d: fn() -> Function| f.clone().unwrap_or_else(d);
        let curves = Curves {
            tendon: or(
                &p.tendon_force_length_curve,
                default_tendon_force_length_curve,
            ),
            active: or(
                &p.active_force_length_curve,
                default_active_force_length_curve,
            ),
            passive: or(
                &p.passive_force_length_curve,
                default_passive_force_length_curve,
            ),
            force_velocity: or(&p.force_velocity_curve, default_force_velocity_curve),
        };
        Ok(Self { params, curves })
    }

    /// The properties.
    pub fn parameters(&self) -> &Delp1990Parameters {
        &self.params
    }

    /// The initial fibre length OpenSim computes (`computeIsometricForce`, first guess
    /// `L − l_s`) at activation `activation` (the state, as given) and path length
    /// `path_length` (m).
    pub fn isometric_force(&self, activation: f64, path_length: f64) -> IsometricForce {
        let p = &self.params;
        compute_isometric_force(
            &self.curves,
            &IsometricConstants {
                max_isometric_force: p.max_isometric_force,
                optimal_fiber_length: p.optimal_fiber_length,
                tendon_slack_length: p.tendon_slack_length,
                pennation_angle_at_optimal: p.pennation_angle_at_optimal,
                clamp_passive_without_tendon: true,
                first_guess: FirstGuess::PathMinusSlack,
            },
            activation,
            path_length,
        )
    }

    /// One evaluation (`computeActuation` and OpenSim's getters); `input.activation` and
    /// `input.fiber_length` are the states, `fiber_velocity` (m/s) the third state.
    pub fn evaluate(
        &self,
        input: &MuscleInput,
        fiber_velocity: f64,
    ) -> Result<Delp1990Evaluation, MuscleError> {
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
        let v_n = fiber_velocity * (tau / ofl);

        let activation_rate = if e >= a {
            (e - a) * (p.activation1 * e + p.activation2)
        } else {
            (e - a) * p.activation2
        };
        let phi_n = calc_pennation(lce_n, 1.0, pen);
        let (ca, ta) = (phi_n.cos(), phi_n.tan());
        let path_n = input.path_length / ofl;
        let tendon_n = path_n - lce_n * ca;
        let norm_resting_length = tsl / ofl;
        let strain = (tendon_n - norm_resting_length) / norm_resting_length;
        let fse = if strain < 0.0 {
            0.0
        } else {
            self.curves.tendon.value1(strain)
        };
        let fal = self.curves.active.value1(lce_n);
        let fpe = self.curves.passive.value1(lce_n);
        let fv = self.curves.force_velocity.value1(v_n);
        let fiber_force_n = a * fal * fv + fpe;
        let muscle_mass = p.mass * (ofl / tau) * (ofl / tau);
        let mass_term = (fse * ca - fiber_force_n * ca * ca) / muscle_mass;
        let velocity_term = v_n * v_n * ta * ta / lce_n;
        let dv_n = mass_term + velocity_term;

        let activation_derivative = activation_rate / tau;
        let fiber_length_derivative = v_n * ofl / tau;
        let fiber_velocity_derivative = dv_n * ofl / (tau * tau);
        let tendon_force = fse * fiso;
        let passive_force = fpe * fiso;

        let phi = calc_pennation(lce, ofl, pen);
        let (cos_phi, sin_phi) = (phi.cos(), phi.sin());
        let tendon_length = input.path_length - lce * cos_phi;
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
            active_force_length_multiplier: fal,
            active_force_length_slope: self.curves.active.d1(lce_n),
            passive_force_multiplier: fpe,
            passive_force_slope: self.curves.passive.d1(lce_n),
        };
        let velocity = VelocityInfo {
            fiber_velocity: fiber_length_derivative,
            norm_fiber_velocity: fiber_length_derivative / (ofl * p.max_contraction_velocity),
            fiber_velocity_along_tendon: f64::NAN,
            pennation_angular_velocity: f64::NAN,
            tendon_velocity: f64::NAN,
            norm_tendon_velocity: f64::NAN,
            force_velocity_multiplier: fv,
            fiber_state_clamped: false,
            tendon_force_multiplier: fse,
            tendon_stiffness: f64::NAN,
        };
        // OpenSim's getFiberForce of these classes: actuation / cos φ (its guard never fires)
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
        Ok(Delp1990Evaluation {
            evaluation: MuscleEvaluation {
                length,
                velocity,
                dynamics,
                activation_derivative,
                fiber_length_derivative,
            },
            fiber_velocity_derivative,
        })
    }
}

#[cfg(test)]
mod tests {
    // The design needs an immutable, shareable model: muscles must be Send + Sync.
    #[test]
    fn muscle_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<super::Delp1990Muscle>();
    }
}
