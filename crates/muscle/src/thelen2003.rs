//! Thelen2003Muscle (OpenSim 4.6, `OpenSim/Actuators/Thelen2003Muscle.cpp`): parameters with
//! OpenSim's class defaults, the finalize-time checks, and the per-evaluation quantities.
//!
//! An `ActivationFiberLengthMuscle` with two states, activation and fibre length, a compliant
//! tendon, the closed-form curves of [`crate::thelen2003_curves`], Thelen's force–velocity
//! relation ([`crate::thelen2003_force_velocity`]), fixed-width pennation and first-order
//! activation dynamics (the same `MuscleFirstOrderActivationDynamicModel` as Millard's, with
//! Thelen's default time constants 0.015 s / 0.050 s). Notation as in [`crate::millard2012`].
//!
//! Per evaluation (`calcMuscleLengthInfo`, `calcFiberVelocityInfo`, `calcMuscleDynamicsInfo`):
//! 1. `lᶜᴱ = max(l_min, state)` with `l_min` the pennation model's minimum (`h/sin φ_max`, which
//!    is **0** for an unpennated muscle), `φ(lᶜᴱ)`, `lᵀ = L − lᶜᴱ cos φ`, `fal`, `fpe`.
//! 2. `a = clamp(a_min, state, 1)`; equilibrium gives the active force
//!    `F = fse(lᵀ/l_s)/cos φ − fpe`, `fv = F/(a·fal)`, and the fibre velocity
//!    `l̇ᶜᴱ = l_opt v_max ṽ(F)` from Thelen's velocity-from-force relation (no inversion, no
//!    iteration). A fibre-length *state* at or below `l_min` with `ṽ ≤ 0` is clamped: zero fibre
//!    velocity, `fv = 1`, tendon velocity = `L̇`, and zero fibre force (the passive force
//!    `F_iso·fpe` is still reported).
//! 3. `F_m = F_iso(a·fal·fv + fpe)`, tendon force `F_iso·fse` — the force the path carries.
//! 4. `ȧ` from [`FirstOrderActivation`], `d(lᶜᴱ)/dt = l̇ᶜᴱ`.
//!
//! `ignore_tendon_compliance` and `ignore_activation_dynamics` are not implemented for any
//! `ActivationFiberLengthMuscle` in OpenSim 4.6 (`initSystem` throws "flag is not currently
//! implemented"); [`Thelen2003Muscle::new`] rejects them likewise.

use crate::activation::FirstOrderActivation;
use crate::millard2012::{DynamicsInfo, LengthInfo, MuscleEvaluation, MuscleInput, VelocityInfo};
use crate::pennation::FixedWidthPennation;
use crate::thelen2003_curves::{
    ThelenActiveForceLength, ThelenPassiveForceLength, ThelenTendonForceLength,
};
use crate::thelen2003_force_velocity::ThelenForceVelocity;
use crate::MuscleError;

/// Properties of a `Thelen2003Muscle` as they appear in an .osim file. [`Default`] gives
/// OpenSim 4.6's class defaults (older files such as arm26.osim state the 2.x values
/// `FmaxTendonStrain` 0.033 and `Flen` 1.8 explicitly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thelen2003Parameters {
    /// `max_isometric_force` F_iso (N), default 1000.
    pub max_isometric_force: f64,
    /// `optimal_fiber_length` l_opt (m), default 0.1.
    pub optimal_fiber_length: f64,
    /// `tendon_slack_length` l_s (m), default 0.2.
    pub tendon_slack_length: f64,
    /// `pennation_angle_at_optimal` φ_opt (rad), default 0.
    pub pennation_angle_at_optimal: f64,
    /// `max_contraction_velocity` v_max (l_opt/s), default 10.
    pub max_contraction_velocity: f64,
    /// `ignore_tendon_compliance`, default false; true is rejected (not implemented in OpenSim).
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics`, default false; true is rejected (not implemented in OpenSim).
    pub ignore_activation_dynamics: bool,
    /// `default_activation`, default 0.05.
    pub default_activation: f64,
    /// `default_fiber_length` (m), default 0.1 — the class default, whatever l_opt is (behaviour 8).
    pub default_fiber_length: f64,
    /// `FmaxTendonStrain` ε₀ᵀ, tendon strain at F_iso, default 0.04 (0.033 before OpenSim 3).
    pub fmax_tendon_strain: f64,
    /// `FmaxMuscleStrain` ε₀ᴹ, passive fibre strain at F_iso, default 0.6.
    pub fmax_muscle_strain: f64,
    /// `KshapeActive`, Gaussian width of the active force–length curve, default 0.45.
    pub kshape_active: f64,
    /// `KshapePassive`, exponential shape of the passive force–length curve, default 5.
    pub kshape_passive: f64,
    /// `Af`, force–velocity shape factor, default 0.25.
    pub af: f64,
    /// `Flen`, maximum normalized lengthening force, default 1.4 (1.8 before OpenSim 3).
    pub flen: f64,
    /// `fv_linear_extrap_threshold`, default 0.95.
    pub fv_linear_extrap_threshold: f64,
    /// `maximum_pennation_angle` (rad), default acos(0.1).
    pub maximum_pennation_angle: f64,
    /// `activation_time_constant` (s), default 0.015.
    pub activation_time_constant: f64,
    /// `deactivation_time_constant` (s), default 0.050.
    pub deactivation_time_constant: f64,
    /// `minimum_activation`, default 0.01 (at least 0.01).
    pub minimum_activation: f64,
    /// `min_control`, default = minimum_activation (0.01); must not be below it.
    pub min_control: f64,
}

impl Default for Thelen2003Parameters {
    fn default() -> Self {
        Self {
            max_isometric_force: 1000.0,
            optimal_fiber_length: 0.1,
            tendon_slack_length: 0.2,
            pennation_angle_at_optimal: 0.0,
            max_contraction_velocity: 10.0,
            ignore_tendon_compliance: false,
            ignore_activation_dynamics: false,
            default_activation: 0.05,
            default_fiber_length: 0.1,
            fmax_tendon_strain: 0.04,
            fmax_muscle_strain: 0.6,
            kshape_active: 0.45,
            kshape_passive: 5.0,
            af: 0.25,
            flen: 1.4,
            fv_linear_extrap_threshold: 0.95,
            maximum_pennation_angle: 0.1f64.acos(),
            activation_time_constant: 0.015,
            deactivation_time_constant: 0.050,
            minimum_activation: 0.01,
            min_control: 0.01,
        }
    }
}

/// A finalized Thelen2003Muscle. Immutable, `Send + Sync`.
#[derive(Debug, Clone, PartialEq)]
pub struct Thelen2003Muscle {
    params: Thelen2003Parameters,
    fal: ThelenActiveForceLength,
    fpe: ThelenPassiveForceLength,
    fse: ThelenTendonForceLength,
    fv: ThelenForceVelocity,
    pennation: FixedWidthPennation,
    activation: FirstOrderActivation,
}

impl Thelen2003Muscle {
    /// Checks the properties in the order of OpenSim's `extendFinalizeFromProperties` (then
    /// the pennation and activation sub-models', then `initSystem`'s refusal of the two
    /// `ignore_*` flags) and builds the curves.
    ///
    /// OpenSim requires `FmaxTendonStrain`, `FmaxMuscleStrain`, `KshapeActive`,
    /// `KshapePassive`, `Af` > 0, `Flen` > 1, `fv_linear_extrap_threshold` > 1/`Flen`,
    /// `minimum_activation` ≥ 0.01, `min_control` ≥ `minimum_activation`, and what
    /// [`FixedWidthPennation::new`] and [`FirstOrderActivation::new`] check. OpenSim does not
    /// check `tendon_slack_length`, `max_contraction_velocity` or `max_isometric_force`; we
    /// additionally reject l_s ≤ 0, v_max ≤ 0 and F_iso < 0, which only give NaN there.
    pub fn new(params: Thelen2003Parameters) -> Result<Self, MuscleError> {
        let p = params;
        let positive = [
            ("FmaxTendonStrain", p.fmax_tendon_strain),
            ("FmaxMuscleStrain", p.fmax_muscle_strain),
            ("KshapeActive", p.kshape_active),
            ("KshapePassive", p.kshape_passive),
            ("Af", p.af),
        ];
        for (name, value) in positive {
            if !(value > 0.0) {
                return Err(MuscleError::invalid_property(
                    name,
                    value,
                    "must be greater than zero",
                ));
            }
        }
        if !(p.flen > 1.0) {
            return Err(MuscleError::invalid_property(
                "Flen",
                p.flen,
                "must be greater than 1.0",
            ));
        }
        if !(p.fv_linear_extrap_threshold > 1.0 / p.flen) {
            return Err(MuscleError::invalid_property(
                "fv_linear_extrap_threshold",
                p.fv_linear_extrap_threshold,
                "F-v extrapolation threshold must be greater than 1.0/Flen",
            ));
        }
        if p.minimum_activation < 0.01 {
            return Err(MuscleError::invalid_property(
                "minimum_activation",
                p.minimum_activation,
                "minimum activation cannot be less than 0.01",
            ));
        }
        if p.min_control < p.minimum_activation {
            return Err(MuscleError::invalid_property(
                "min_control",
                p.min_control,
                "minimum control cannot be less than minimum activation",
            ));
        }
        let pennation = FixedWidthPennation::new(
            p.optimal_fiber_length,
            p.pennation_angle_at_optimal,
            p.maximum_pennation_angle,
        )?;
        let activation = FirstOrderActivation::new(
            p.activation_time_constant,
            p.deactivation_time_constant,
            p.minimum_activation,
        )?;
        if p.ignore_activation_dynamics {
            return Err(MuscleError::invalid_property(
                "ignore_activation_dynamics",
                1.0,
                "Thelen2003Muscle::ignore_activation_dynamics flag is not currently implemented",
            ));
        }
        if p.ignore_tendon_compliance {
            return Err(MuscleError::invalid_property(
                "ignore_tendon_compliance",
                1.0,
                "Thelen2003Muscle::ignore_tendon_compliance flag is not currently implemented",
            ));
        }
        if !(p.tendon_slack_length > 0.0) {
            return Err(MuscleError::invalid_property(
                "tendon_slack_length",
                p.tendon_slack_length,
                "must be > 0",
            ));
        }
        if !(p.max_contraction_velocity > 0.0) {
            return Err(MuscleError::invalid_property(
                "max_contraction_velocity",
                p.max_contraction_velocity,
                "must be > 0",
            ));
        }
        if !(p.max_isometric_force >= 0.0) {
            return Err(MuscleError::invalid_property(
                "max_isometric_force",
                p.max_isometric_force,
                "must be >= 0",
            ));
        }
        Ok(Self {
            params,
            fal: ThelenActiveForceLength {
                shape: p.kshape_active,
            },
            fpe: ThelenPassiveForceLength {
                strain_at_one_norm_force: p.fmax_muscle_strain,
                shape: p.kshape_passive,
            },
            fse: ThelenTendonForceLength::new(p.fmax_tendon_strain),
            fv: ThelenForceVelocity {
                shape: p.af,
                max_lengthening_force: p.flen,
                extrapolation_threshold: p.fv_linear_extrap_threshold,
            },
            pennation,
            activation,
        })
    }

    /// The properties.
    pub fn parameters(&self) -> &Thelen2003Parameters {
        &self.params
    }

    /// Active force–length curve.
    pub fn active_force_length_curve(&self) -> &ThelenActiveForceLength {
        &self.fal
    }

    /// Passive force–length curve.
    pub fn passive_force_length_curve(&self) -> &ThelenPassiveForceLength {
        &self.fpe
    }

    /// Tendon force–length curve.
    pub fn tendon_force_length_curve(&self) -> &ThelenTendonForceLength {
        &self.fse
    }

    /// Force–velocity relation.
    pub fn force_velocity(&self) -> &ThelenForceVelocity {
        &self.fv
    }

    /// Pennation model.
    pub fn pennation(&self) -> &FixedWidthPennation {
        &self.pennation
    }

    /// Activation dynamics.
    pub fn activation_model(&self) -> &FirstOrderActivation {
        &self.activation
    }

    /// Minimum fibre length (m): the pennation model's, `h/sin φ_max` — 0 when φ_opt = 0
    /// (OpenSim's `getMinimumFiberLength`; unlike Millard's, no active-curve bound).
    pub fn min_fiber_length(&self) -> f64 {
        self.pennation.min_fiber_length()
    }

    /// The initial fibre-length state OpenSim's `initSystem` gives: `default_fiber_length`
    /// itself (m; not an equilibrium, see [`crate::thelen2003_equilibrium`]).
    pub fn initial_fiber_length(&self) -> f64 {
        self.params.default_fiber_length
    }

    /// `max(l_min, lᶜᴱ)` as OpenSim's `clampFiberLength` (`std::max`: a NaN gives l_min).
    #[inline]
    pub fn clamp_fiber_length(&self, fiber_length: f64) -> f64 {
        let lmin = self.min_fiber_length();
        if lmin < fiber_length {
            fiber_length
        } else {
            lmin
        }
    }

    /// OpenSim's `calcActiveFiberForceAlongTendon(a, lᶜᴱ, l̇ᶜᴱ)` (N): 0 unless
    /// `lᶜᴱ > l_min`; else `F_iso·a·fal(l̃)·fv·cos φ` with the clamped activation, `fal` at the
    /// clamped length, `fv` from [`ThelenForceVelocity::force_velocity_multiplier`] (tolerance
    /// 1e-6, 100 iterations) and φ at the unclamped length. `None` if that inversion does not
    /// converge (OpenSim throws).
    pub fn active_fiber_force_along_tendon(
        &self,
        activation: f64,
        fiber_length: f64,
        fiber_velocity: f64,
    ) -> Option<f64> {
        if fiber_length <= self.min_fiber_length() {
            return Some(0.0);
        }
        let p = &self.params;
        let clamped_length = self.clamp_fiber_length(fiber_length);
        let ca = self.clamp_activation(activation);
        let lce_n = clamped_length / p.optimal_fiber_length;
        let dlce_n = fiber_velocity / (p.optimal_fiber_length * p.max_contraction_velocity);
        let fal = self.fal.value(lce_n);
        let fv = self
            .fv
            .force_velocity_multiplier(ca, fal, dlce_n, 1e-6, 100)?;
        let phi = self.pennation.pennation_angle(fiber_length);
        Some(p.max_isometric_force * ca * fal * fv * phi.cos())
    }

    /// OpenSim's `calcInextensibleTendonActiveFiberForce(s, a)`, the active force capacity
    /// static optimization uses (behaviour 19): the tendon held at its slack length,
    /// `lᶜᴱ = lᶜᴱ(L, l_s)`, `l̇ᶜᴱ = L̇ cos φ`, then [`Self::active_fiber_force_along_tendon`]
    /// (N; 0 when `lᶜᴱ ≤ l_min`). The fibre-length state plays no part. `None` if the
    /// force–velocity inversion does not converge.
    pub fn inextensible_tendon_active_fiber_force(
        &self,
        activation: f64,
        path_length: f64,
        lengthening_speed: f64,
    ) -> Option<f64> {
        let lce = self
            .pennation
            .fiber_length(path_length, self.params.tendon_slack_length);
        if lce <= self.min_fiber_length() {
            return Some(0.0);
        }
        let phi = self.pennation.pennation_angle(lce);
        let dlce = self
            .pennation
            .fiber_velocity(phi.cos(), lengthening_speed, 0.0);
        self.active_fiber_force_along_tendon(activation, lce, dlce)
    }

    /// Activation used in force computations: `clamp(a, a_min, 1)`.
    #[inline]
    pub fn clamp_activation(&self, activation: f64) -> f64 {
        self.activation.clamp(activation)
    }

    /// `F_iso·dfse/dl̃ᵀ/l_s` (N/m), OpenSim's `calcDFseDtl`.
    #[inline]
    pub(crate) fn tendon_stiffness(&self, tendon_length: f64) -> f64 {
        let p = &self.params;
        self.fse.derivative(tendon_length / p.tendon_slack_length)
            * (p.max_isometric_force / p.tendon_slack_length)
    }

    /// `dF_m/dlᶜᴱ = F_iso((a·fv)·dfal/dl̃ + dfpe/dl̃)/l_opt` (N/m), OpenSim's `calcDFmDlce`.
    #[inline]
    pub(crate) fn fiber_stiffness(&self, fiber_length: f64, activation: f64, fv: f64) -> f64 {
        let p = &self.params;
        let lce_n = fiber_length / p.optimal_fiber_length;
        ((activation * fv) * self.fal.derivative(lce_n) + self.fpe.derivative(lce_n))
            * p.max_isometric_force
            * (1.0 / p.optimal_fiber_length)
    }

    /// `d(F_m cos φ)/dlᶜᴱ = (dF_m/dlᶜᴱ) cos φ + F_m h²/(lᶜᴱ³ √(1 − h²/lᶜᴱ²))` (N/m), OpenSim's
    /// `calcDFmATDlce` (the closed form of `d cos φ/dlᶜᴱ` for constant height h).
    #[inline]
    pub(crate) fn d_fiber_force_along_tendon(
        &self,
        fiber_length: f64,
        cos_phi: f64,
        fiber_force: f64,
        fiber_stiffness: f64,
    ) -> f64 {
        let h2 = self.pennation.height() * self.pennation.height();
        let l2 = fiber_length * fiber_length;
        let l3 = l2 * fiber_length;
        let dcos = h2 / (l3 * (1.0 - h2 / l2).powf(0.5));
        fiber_stiffness * cos_phi + fiber_force * dcos
    }

    /// Length-level quantities for path length `path_length` (m) and fibre-length state
    /// `fiber_length_state` (m).
    pub fn length_info(&self, path_length: f64, fiber_length_state: f64) -> LengthInfo {
        let p = &self.params;
        let fiber_length = self.clamp_fiber_length(fiber_length_state);
        let norm_fiber_length = fiber_length / p.optimal_fiber_length;
        let phi = self.pennation.pennation_angle(fiber_length);
        let (cos_phi, sin_phi) = (phi.cos(), phi.sin());
        let tendon_length = self
            .pennation
            .tendon_length(cos_phi, fiber_length, path_length);
        let norm_tendon_length = tendon_length / p.tendon_slack_length;
        LengthInfo {
            fiber_length,
            norm_fiber_length,
            pennation_angle: phi,
            cos_pennation_angle: cos_phi,
            sin_pennation_angle: sin_phi,
            fiber_length_along_tendon: fiber_length * cos_phi,
            tendon_length,
            norm_tendon_length,
            tendon_strain: norm_tendon_length - 1.0,
            active_force_length_multiplier: self.fal.value(norm_fiber_length),
            active_force_length_slope: self.fal.derivative(norm_fiber_length),
            passive_force_multiplier: self.fpe.value(norm_fiber_length),
            passive_force_slope: self.fpe.derivative(norm_fiber_length),
        }
    }

    /// Velocity-level quantities for the lengthening speed `lengthening_speed` (m/s), the
    /// activation state `activation` (clamped here) and the raw fibre-length state (for the
    /// clamp test).
    ///
    /// Errors with [`MuscleError::Singular`] when `a·fal` is not positive (fal underflows to 0
    /// only for `|l̃ᶜᴱ − 1| ≳ 27√K_act`; OpenSim then computes with infinities/NaN).
    pub fn velocity_info(
        &self,
        li: &LengthInfo,
        lengthening_speed: f64,
        activation: f64,
        fiber_length_state: f64,
    ) -> Result<VelocityInfo, MuscleError> {
        let p = &self.params;
        let a = self.clamp_activation(activation);
        let fal = li.active_force_length_multiplier;
        if !(a * fal > 0.0) {
            return Err(MuscleError::Singular(
                "the active force-length multiplier is 0 (fiber far from optimal length)",
            ));
        }
        let (lce, cos_phi, sin_phi) = (
            li.fiber_length,
            li.cos_pennation_angle,
            li.sin_pennation_angle,
        );
        let fse = self.fse.value(li.tendon_length / p.tendon_slack_length);
        // the fibre length is clamped, so cos φ ≥ cos φ_max > 0 unless φ_max = π/2
        let active_force = fse / cos_phi - li.passive_force_multiplier;
        let mut fv = active_force / (a * fal);
        let mut dlce_n = self.fv.norm_fiber_velocity(a, fal, active_force);
        let mut dlce = dlce_n * p.max_contraction_velocity * p.optimal_fiber_length;
        let mut dphi =
            self.pennation
                .pennation_angular_velocity(li.pennation_angle.tan(), lce, dlce);
        let mut dlce_at = self
            .pennation
            .fiber_velocity_along_tendon(lce, dlce, sin_phi, cos_phi, dphi);
        let mut dtl =
            self.pennation
                .tendon_velocity(cos_phi, sin_phi, dphi, lce, dlce, lengthening_speed);
        // the raw state, not the clamped length, decides (OpenSim's isFiberStateClamped)
        let clamped = fiber_length_state <= self.min_fiber_length() && dlce_n <= 0.0;
        if clamped {
            dlce = 0.0;
            dlce_at = 0.0;
            dlce_n = 0.0;
            dphi = 0.0;
            dtl = lengthening_speed;
            fv = 1.0;
        }
        Ok(VelocityInfo {
            fiber_velocity: dlce,
            norm_fiber_velocity: dlce_n,
            fiber_velocity_along_tendon: dlce_at,
            pennation_angular_velocity: dphi,
            tendon_velocity: dtl,
            norm_tendon_velocity: dtl / p.tendon_slack_length,
            force_velocity_multiplier: fv,
            fiber_state_clamped: clamped,
            tendon_force_multiplier: fse,
            tendon_stiffness: self.tendon_stiffness(li.tendon_length),
        })
    }

    /// Force-level quantities (all fibre forces and stiffnesses 0 when the fibre is clamped;
    /// the passive force `F_iso·fpe` is reported regardless, as OpenSim does).
    pub fn dynamics_info(
        &self,
        li: &LengthInfo,
        vi: &VelocityInfo,
        activation: f64,
    ) -> DynamicsInfo {
        let p = &self.params;
        let fiso = p.max_isometric_force;
        let a = self.clamp_activation(activation);
        let (fal, fpe, cos_phi) = (
            li.active_force_length_multiplier,
            li.passive_force_multiplier,
            li.cos_pennation_angle,
        );
        let fv = vi.force_velocity_multiplier;
        let (mut active, mut fm) = (0.0, 0.0);
        let (mut dfm_dlce, mut dfm_at_dlce_at, mut dft_dtl) = (0.0, 0.0, 0.0);
        if !vi.fiber_state_clamped {
            active = (a * fal * fv) * fiso;
            fm = (a * fal * fv + fpe) * fiso;
            dfm_dlce = self.fiber_stiffness(li.fiber_length, a, fv);
            // valid because the pennation parallelogram has constant height
            dfm_at_dlce_at =
                self.d_fiber_force_along_tendon(li.fiber_length, cos_phi, fm, dfm_dlce) * cos_phi;
            dft_dtl = vi.tendon_stiffness;
        }
        let fse = vi.tendon_force_multiplier;
        DynamicsInfo {
            activation: a,
            fiber_force: fm,
            fiber_force_along_tendon: fm * cos_phi,
            norm_fiber_force: fm / fiso,
            active_fiber_force: active,
            passive_fiber_force: fpe * fiso,
            passive_fiber_elastic_force: fpe * fiso,
            passive_fiber_damping_force: 0.0,
            tendon_force: fse * fiso,
            norm_tendon_force: fse,
            fiber_stiffness: dfm_dlce,
            fiber_stiffness_along_tendon: dfm_at_dlce_at,
            tendon_stiffness: dft_dtl,
        }
    }

    /// One full evaluation: length, velocity and force levels plus the state derivatives
    /// (`input.activation` is the activation state). A caller whose muscle is disabled or
    /// whose actuation is overridden sets the derivatives to 0, as OpenSim does.
    pub fn evaluate(&self, input: &MuscleInput) -> Result<MuscleEvaluation, MuscleError> {
        let length = self.length_info(input.path_length, input.fiber_length);
        let velocity = self.velocity_info(
            &length,
            input.lengthening_speed,
            input.activation,
            input.fiber_length,
        )?;
        let dynamics = self.dynamics_info(&length, &velocity, input.activation);
        Ok(MuscleEvaluation {
            length,
            velocity,
            dynamics,
            activation_derivative: self
                .activation
                .derivative(dynamics.activation, input.excitation),
            fiber_length_derivative: velocity.fiber_velocity,
        })
    }
}

#[cfg(test)]
mod tests {
    // The design needs an immutable, shareable model: muscles must be Send + Sync.
    #[test]
    fn muscle_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<super::Thelen2003Muscle>();
    }
}
