//! Millard2012EquilibriumMuscle (OpenSim 4.6): parameters with OpenSim's defaults, the
//! finalize-time fix-ups of the damped / classic-Hill / rigid-tendon variants, and the
//! per-evaluation quantities (fibre length and velocity, forces, state derivatives).
//!
//! The muscle takes numbers — path length `L` (m), lengthening speed `L̇` (m/s), the activation
//! and fibre-length states and the excitation — and gives numbers; it knows nothing of bodies or
//! paths. Notation: `F_iso` max isometric force (N), `l_opt` optimal fibre length (m),
//! `l_s` tendon slack length (m), `v_max` max contraction velocity (l_opt/s), `β` fibre
//! damping, `a` activation clamped to `[a_min, 1]`.
//!
//! Per evaluation (OpenSim's `calcMuscleLengthInfo`, `calcFiberVelocityInfo`,
//! `calcMuscleDynamicsInfo`):
//! 1. `lᶜᴱ = max(l_min, state)` (compliant) or `max(l_min, lᶜᴱ(L, l_s))` (rigid), `φ(lᶜᴱ)`,
//!    `lᵀ = L − lᶜᴱ cos φ`, `fal(lᶜᴱ/l_opt)`, `fpe(lᶜᴱ/l_opt)`, `fse(lᵀ/l_s)`.
//! 2. Velocity `ṽ = l̇ᶜᴱ/(l_opt v_max)`: rigid: `l̇ᶜᴱ = L̇ cos φ` (0 with a slack tendon);
//!    classic: `ṽ = fv⁻¹((fse/cos φ − fpe)/(a·fal))`; damped: Newton on
//!    `F_iso(a·fal·fv(ṽ) + fpe + β ṽ) cos φ − F_iso·fse = 0`. A fibre at its minimum length and
//!    shortening is clamped (zero velocity and fibre force).
//! 3. `F_m = F_iso(a·fal·fv + fpe + β ṽ)` (rigid: `max(F_m, 0)`), tendon force `F_iso·fse`
//!    (rigid: `F_m cos φ`) — the force the path carries (`getActuation`).
//! 4. `ȧ` from [`FirstOrderActivation`], `d(lᶜᴱ)/dt = l̇ᶜᴱ`.

use crate::activation::{clamp, FirstOrderActivation};
use crate::curves::{
    ActiveForceLengthCurve, ActiveForceLengthParameters, FiberForceLengthCurve,
    FiberForceLengthParameters, ForceVelocityCurve, ForceVelocityInverseCurve,
    ForceVelocityParameters, TendonForceLengthCurve, TendonForceLengthParameters,
};
use crate::pennation::FixedWidthPennation;
use crate::MuscleError;
use handsim_functions::SIGNIFICANT_REAL;

/// Damping coefficients below this are set to 0 and the classic (undamped) model is used.
pub const MIN_NONZERO_DAMPING_COEFFICIENT: f64 = 0.001;

/// Properties of a `Millard2012EquilibriumMuscle` as they appear in an .osim file (before the
/// finalize-time fix-ups). [`Default`] gives OpenSim's class defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Millard2012Parameters {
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
    /// `ignore_tendon_compliance` (rigid tendon), default false.
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics` (activation = control), default false.
    pub ignore_activation_dynamics: bool,
    /// `fiber_damping` β, default 0.1; below 0.001 it is set to 0 (classic model).
    pub fiber_damping: f64,
    /// `default_activation`, default 0.05.
    pub default_activation: f64,
    /// `default_fiber_length` (m), default 0.1 — the class default, whatever l_opt is (behaviour 8).
    pub default_fiber_length: f64,
    /// `activation_time_constant` (s), default 0.010.
    pub activation_time_constant: f64,
    /// `deactivation_time_constant` (s), default 0.040.
    pub deactivation_time_constant: f64,
    /// `minimum_activation`, default 0.01.
    pub minimum_activation: f64,
    /// `maximum_pennation_angle` (rad), default acos(0.1).
    pub maximum_pennation_angle: f64,
    /// `min_control`, default = minimum_activation (0.01).
    pub min_control: f64,
    /// `ActiveForceLengthCurve` properties.
    pub active_force_length: ActiveForceLengthParameters,
    /// `ForceVelocityCurve` properties.
    pub force_velocity: ForceVelocityParameters,
    /// `FiberForceLengthCurve` properties.
    pub fiber_force_length: FiberForceLengthParameters,
    /// `TendonForceLengthCurve` properties.
    pub tendon_force_length: TendonForceLengthParameters,
}

impl Default for Millard2012Parameters {
    fn default() -> Self {
        Self {
            max_isometric_force: 1000.0,
            optimal_fiber_length: 0.1,
            tendon_slack_length: 0.2,
            pennation_angle_at_optimal: 0.0,
            max_contraction_velocity: 10.0,
            ignore_tendon_compliance: false,
            ignore_activation_dynamics: false,
            fiber_damping: 0.1,
            default_activation: 0.05,
            default_fiber_length: 0.1,
            activation_time_constant: 0.010,
            deactivation_time_constant: 0.040,
            minimum_activation: 0.01,
            maximum_pennation_angle: 0.1f64.acos(),
            min_control: 0.01,
            active_force_length: ActiveForceLengthParameters::default(),
            force_velocity: ForceVelocityParameters::default(),
            fiber_force_length: FiberForceLengthParameters::default(),
            tendon_force_length: TendonForceLengthParameters::default(),
        }
    }
}

/// Which form of the model the properties select.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Millard2012Variant {
    /// Compliant tendon with fibre damping β ≥ 0.001 (the default).
    Damped,
    /// Compliant tendon, β < 0.001: the classic Hill model (velocity from the inverse FV curve).
    ClassicHill,
    /// `ignore_tendon_compliance`: rigid tendon, no fibre-length state.
    RigidTendon,
}

/// The inputs of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleInput {
    /// Path length L (m).
    pub path_length: f64,
    /// Path lengthening speed L̇ (m/s).
    pub lengthening_speed: f64,
    /// The activation state (the control when `ignore_activation_dynamics`); it may lie below
    /// `minimum_activation`, only the clamped value is used.
    pub activation: f64,
    /// The fibre-length state (m); ignored with a rigid tendon.
    pub fiber_length: f64,
    /// The excitation (the muscle's control), used by the activation dynamics.
    pub excitation: f64,
}

/// Length-level quantities (OpenSim's `MuscleLengthInfo`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthInfo {
    /// Fibre length lᶜᴱ (m), at least the minimum fibre length.
    pub fiber_length: f64,
    /// lᶜᴱ/l_opt.
    pub norm_fiber_length: f64,
    /// Pennation angle φ (rad).
    pub pennation_angle: f64,
    /// cos φ.
    pub cos_pennation_angle: f64,
    /// sin φ.
    pub sin_pennation_angle: f64,
    /// lᶜᴱ cos φ (m).
    pub fiber_length_along_tendon: f64,
    /// Tendon length lᵀ (m).
    pub tendon_length: f64,
    /// lᵀ/l_s.
    pub norm_tendon_length: f64,
    /// lᵀ/l_s − 1.
    pub tendon_strain: f64,
    /// fal(l̃ᶜᴱ).
    pub active_force_length_multiplier: f64,
    /// dfal/dl̃ᶜᴱ.
    pub active_force_length_slope: f64,
    /// fpe(l̃ᶜᴱ).
    pub passive_force_multiplier: f64,
    /// dfpe/dl̃ᶜᴱ.
    pub passive_force_slope: f64,
}

/// Velocity-level quantities (OpenSim's `FiberVelocityInfo`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityInfo {
    /// l̇ᶜᴱ (m/s).
    pub fiber_velocity: f64,
    /// l̇ᶜᴱ/(l_opt v_max).
    pub norm_fiber_velocity: f64,
    /// Fibre velocity along the tendon (m/s).
    pub fiber_velocity_along_tendon: f64,
    /// φ̇ (rad/s).
    pub pennation_angular_velocity: f64,
    /// Tendon velocity (m/s; 0 for a rigid tendon unless the fibre is clamped).
    pub tendon_velocity: f64,
    /// Tendon velocity / l_s (1/s).
    pub norm_tendon_velocity: f64,
    /// fv.
    pub force_velocity_multiplier: f64,
    /// Fibre at its minimum length and not lengthening: velocity and fibre force are zero.
    pub fiber_state_clamped: bool,
    /// fse(l̃ᵀ) (NaN for a rigid tendon).
    pub tendon_force_multiplier: f64,
    /// Tendon stiffness F_iso·fse′/l_s (N/m; +∞ for a rigid tendon).
    pub tendon_stiffness: f64,
}

/// Force-level quantities (OpenSim's `MuscleDynamicsInfo`), forces in N, stiffness in N/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsInfo {
    /// Activation used (clamped).
    pub activation: f64,
    /// Fibre force F_m.
    pub fiber_force: f64,
    /// F_m cos φ.
    pub fiber_force_along_tendon: f64,
    /// F_m / F_iso.
    pub norm_fiber_force: f64,
    /// F_iso·a·fal·fv.
    pub active_fiber_force: f64,
    /// Elastic plus damping fibre force.
    pub passive_fiber_force: f64,
    /// F_iso·fpe.
    pub passive_fiber_elastic_force: f64,
    /// F_iso·β·ṽ (rigid with F_m < 0: whatever makes F_m = 0).
    pub passive_fiber_damping_force: f64,
    /// Tendon force = the force along the path (OpenSim's actuation).
    pub tendon_force: f64,
    /// Tendon force / F_iso.
    pub norm_tendon_force: f64,
    /// dF_m/dlᶜᴱ.
    pub fiber_stiffness: f64,
    /// d(F_m cos φ)/d(lᶜᴱ cos φ).
    pub fiber_stiffness_along_tendon: f64,
    /// dF_T/dlᵀ (0 when the fibre is clamped).
    pub tendon_stiffness: f64,
}

/// Everything one evaluation gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleEvaluation {
    /// Length level.
    pub length: LengthInfo,
    /// Velocity level.
    pub velocity: VelocityInfo,
    /// Force level.
    pub dynamics: DynamicsInfo,
    /// dA/dt (1/s); 0 when `ignore_activation_dynamics`.
    pub activation_derivative: f64,
    /// d(lᶜᴱ)/dt (m/s); 0 for a rigid tendon (no state).
    pub fiber_length_derivative: f64,
}

/// A finalized Millard2012EquilibriumMuscle: fixed-up parameters and prebuilt curves.
/// Immutable, `Send + Sync`.
#[derive(Debug, Clone, PartialEq)]
pub struct Millard2012Muscle {
    params: Millard2012Parameters,
    variant: Millard2012Variant,
    fal: ActiveForceLengthCurve,
    fv: ForceVelocityCurve,
    fv_inverse: ForceVelocityInverseCurve,
    fpe: FiberForceLengthCurve,
    fse: TendonForceLengthCurve,
    pennation: FixedWidthPennation,
    activation: FirstOrderActivation,
    min_fiber_length: f64,
    min_fiber_length_along_tendon: f64,
}

impl Millard2012Muscle {
    /// Finalizes the properties as OpenSim's `extendFinalizeFromProperties` does, then builds
    /// the curves.
    ///
    /// Fix-ups (behaviour 7): `β < 0.001 ⇒ β = 0`. Damped or rigid: `minimum_activation` clamped to
    /// `[0, 1]`, fal `minimum_value → 0`, FV slopes at vmax → 0. Classic Hill: requires
    /// `minimum_activation ≥ 0.01` and `min_control ≥ minimum_activation`; fal `minimum_value`
    /// raised to ≥ 0.1, FV slopes at vmax raised to ≥ ½ the near-vmax slopes. Always: the
    /// private inverse FV curve has slopes at vmax = ½ near-vmax slopes, and
    /// `l_min = max(SignificantReal, min_norm_active_fiber_length·l_opt, pennation minimum)`.
    pub fn new(raw: Millard2012Parameters) -> Result<Self, MuscleError> {
        let mut p = raw;
        if !(p.max_isometric_force >= 0.0) {
            return Err(MuscleError::invalid_property(
                "max_isometric_force",
                p.max_isometric_force,
                "must be >= 0",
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
        let use_damping = !(p.fiber_damping < MIN_NONZERO_DAMPING_COEFFICIENT);
        if !use_damping {
            p.fiber_damping = 0.0;
        }
        let sqrt_eps = f64::EPSILON.sqrt();
        let fvp = &mut p.force_velocity;
        if fvp.concentric_slope_near_vmax < sqrt_eps {
            return Err(MuscleError::invalid_property(
                "ForceVelocityCurve:concentric_slope_near_vmax",
                fvp.concentric_slope_near_vmax,
                "slope near concentric vmax cannot be less than SimTK::SqrtEps (1.49e-8)",
            ));
        }
        if fvp.eccentric_slope_near_vmax < sqrt_eps {
            return Err(MuscleError::invalid_property(
                "ForceVelocityCurve:eccentric_slope_near_vmax",
                fvp.eccentric_slope_near_vmax,
                "slope near eccentric vmax cannot be less than SimTK::SqrtEps (1.49e-8)",
            ));
        }
        let variant = if p.ignore_tendon_compliance {
            Millard2012Variant::RigidTendon
        } else if use_damping {
            Millard2012Variant::Damped
        } else {
            Millard2012Variant::ClassicHill
        };
        if variant == Millard2012Variant::ClassicHill {
            if p.minimum_activation < 0.01 {
                return Err(MuscleError::invalid_property(
                    "minimum_activation",
                    p.minimum_activation,
                    "cannot be less than 0.01 with the classic Hill model and an elastic tendon",
                ));
            }
            if p.min_control < p.minimum_activation {
                return Err(MuscleError::invalid_property(
                    "min_control",
                    p.min_control,
                    "cannot be less than minimum_activation",
                ));
            }
            if p.active_force_length.minimum_value < 0.1 {
                p.active_force_length.minimum_value = 0.1;
            }
            let fvp = &mut p.force_velocity;
            if fvp.concentric_slope_at_vmax < fvp.concentric_slope_near_vmax * 0.5 {
                fvp.concentric_slope_at_vmax = fvp.concentric_slope_near_vmax * 0.5;
            }
            if fvp.eccentric_slope_at_vmax < fvp.eccentric_slope_near_vmax * 0.5 {
                fvp.eccentric_slope_at_vmax = fvp.eccentric_slope_near_vmax * 0.5;
            }
        } else {
            let clamped = clamp(0.0, p.minimum_activation, 1.0);
            if p.minimum_activation > 0.0 && (clamped - p.minimum_activation).abs() > f64::EPSILON {
                p.minimum_activation = clamped;
            }
            if p.active_force_length.minimum_value > 0.0 {
                p.active_force_length.minimum_value = 0.0;
            }
            let fvp = &mut p.force_velocity;
            if fvp.concentric_slope_at_vmax > 0.0 {
                fvp.concentric_slope_at_vmax = 0.0;
            }
            if fvp.eccentric_slope_at_vmax > 0.0 {
                fvp.eccentric_slope_at_vmax = 0.0;
            }
            if p.minimum_activation < 0.0 {
                return Err(MuscleError::invalid_property(
                    "minimum_activation",
                    p.minimum_activation,
                    "cannot be less than zero",
                ));
            }
            if p.min_control < p.minimum_activation {
                return Err(MuscleError::invalid_property(
                    "min_control",
                    p.min_control,
                    "cannot be less than minimum_activation",
                ));
            }
        }
        let inverse_params = ForceVelocityParameters {
            concentric_slope_at_vmax: p.force_velocity.concentric_slope_near_vmax * 0.5,
            eccentric_slope_at_vmax: p.force_velocity.eccentric_slope_near_vmax * 0.5,
            ..p.force_velocity
        };
        let fal = ActiveForceLengthCurve::new(p.active_force_length)?;
        let fv = ForceVelocityCurve::new(p.force_velocity)?;
        let fv_inverse = ForceVelocityInverseCurve::new(inverse_params)?;
        let fpe = FiberForceLengthCurve::new(p.fiber_force_length)?;
        let fse = TendonForceLengthCurve::new(p.tendon_force_length)?;
        let pennation = FixedWidthPennation::new(
            p.optimal_fiber_length,
            p.pennation_angle_at_optimal,
            p.maximum_pennation_angle,
        )?;
        // with ignore_activation_dynamics OpenSim leaves the activation model at its class
        // defaults (0.010 s, 0.040 s, 0.01) and only uses it to clamp the control
        let activation = if p.ignore_activation_dynamics {
            FirstOrderActivation::new(0.010, 0.040, 0.01)?
        } else {
            FirstOrderActivation::new(
                p.activation_time_constant,
                p.deactivation_time_constant,
                p.minimum_activation,
            )?
        };
        let min_active =
            p.active_force_length.min_norm_active_fiber_length * p.optimal_fiber_length;
        let min_fiber_length = SIGNIFICANT_REAL.max(min_active.max(pennation.min_fiber_length()));
        let phi = pennation.pennation_angle(min_fiber_length);
        let min_fiber_length_along_tendon = min_fiber_length * phi.cos();
        Ok(Self {
            params: p,
            variant,
            fal,
            fv,
            fv_inverse,
            fpe,
            fse,
            pennation,
            activation,
            min_fiber_length,
            min_fiber_length_along_tendon,
        })
    }

    /// The parameters after the fix-ups.
    pub fn parameters(&self) -> &Millard2012Parameters {
        &self.params
    }

    /// The model variant.
    pub fn variant(&self) -> Millard2012Variant {
        self.variant
    }

    /// The active force–length curve (after fix-ups).
    pub fn active_force_length_curve(&self) -> &ActiveForceLengthCurve {
        &self.fal
    }

    /// The force–velocity curve (after fix-ups).
    pub fn force_velocity_curve(&self) -> &ForceVelocityCurve {
        &self.fv
    }

    /// The muscle's private inverse force–velocity curve.
    pub fn force_velocity_inverse_curve(&self) -> &ForceVelocityInverseCurve {
        &self.fv_inverse
    }

    /// The passive fibre force–length curve.
    pub fn fiber_force_length_curve(&self) -> &FiberForceLengthCurve {
        &self.fpe
    }

    /// The tendon force–length curve.
    pub fn tendon_force_length_curve(&self) -> &TendonForceLengthCurve {
        &self.fse
    }

    /// The pennation model.
    pub fn pennation(&self) -> &FixedWidthPennation {
        &self.pennation
    }

    /// The activation model.
    pub fn activation_model(&self) -> &FirstOrderActivation {
        &self.activation
    }

    /// Minimum fibre length l_min (m).
    pub fn min_fiber_length(&self) -> f64 {
        self.min_fiber_length
    }

    /// l_min cos φ(l_min) (m).
    pub fn min_fiber_length_along_tendon(&self) -> f64 {
        self.min_fiber_length_along_tendon
    }

    /// Whether fibre damping is used (β ≥ 0.001 after fix-ups).
    pub fn uses_fiber_damping(&self) -> bool {
        self.params.fiber_damping >= MIN_NONZERO_DAMPING_COEFFICIENT
    }

    /// The initial fibre-length state OpenSim's `initSystem` gives: `max(default_fiber_length,
    /// l_min)` (m). Not an equilibrium (see [`crate::equilibrium`]).
    pub fn initial_fiber_length(&self) -> f64 {
        self.clamp_fiber_length(self.params.default_fiber_length)
    }

    /// `max(lᶜᴱ, l_min)`; a NaN length stays NaN (as `std::max` in OpenSim), so a corrupt state
    /// shows up instead of being replaced by l_min.
    #[inline]
    pub fn clamp_fiber_length(&self, fiber_length: f64) -> f64 {
        if fiber_length < self.min_fiber_length {
            self.min_fiber_length
        } else {
            fiber_length
        }
    }

    /// Activation used in force computations: `clamp(a, a_min, 1)`.
    #[inline]
    pub fn clamp_activation(&self, activation: f64) -> f64 {
        self.activation.clamp(activation)
    }

    /// True for a fibre at or below its minimum length that is not lengthening.
    #[inline]
    pub fn is_fiber_state_clamped(&self, fiber_length: f64, fiber_velocity: f64) -> bool {
        (fiber_length <= self.min_fiber_length && fiber_velocity <= 0.0)
            || fiber_length < self.min_fiber_length
    }

    /// Length-level quantities for path length `path_length` (m) and fibre-length state
    /// `fiber_length_state` (m; ignored with a rigid tendon).
    pub fn length_info(&self, path_length: f64, fiber_length_state: f64) -> LengthInfo {
        let p = &self.params;
        let fiber_length = if p.ignore_tendon_compliance {
            self.clamp_fiber_length(
                self.pennation
                    .fiber_length(path_length, p.tendon_slack_length),
            )
        } else {
            self.clamp_fiber_length(fiber_length_state)
        };
        let norm_fiber_length = fiber_length / p.optimal_fiber_length;
        let phi = self.pennation.pennation_angle(fiber_length);
        let (cos_phi, sin_phi) = (phi.cos(), phi.sin());
        let tendon_length = self
            .pennation
            .tendon_length(cos_phi, fiber_length, path_length);
        let norm_tendon_length = tendon_length / p.tendon_slack_length;
        let (fpe, dfpe) = self.fpe.value_and_derivative(norm_fiber_length);
        let (fal, dfal) = self.fal.value_and_derivative(norm_fiber_length);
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
            active_force_length_multiplier: fal,
            active_force_length_slope: dfal,
            passive_force_multiplier: fpe,
            passive_force_slope: dfpe,
        }
    }

    /// Velocity-level quantities for lengthening speed `lengthening_speed` (m/s) and the
    /// activation state `activation` (clamped here).
    pub fn velocity_info(
        &self,
        li: &LengthInfo,
        lengthening_speed: f64,
        activation: f64,
    ) -> Result<VelocityInfo, MuscleError> {
        let p = &self.params;
        let (ofl, fiso, vmax) = (
            p.optimal_fiber_length,
            p.max_isometric_force,
            p.max_contraction_velocity,
        );
        let (fse, tendon_stiffness) = if p.ignore_tendon_compliance {
            (f64::NAN, f64::INFINITY)
        } else {
            let (v, d) = self.fse.value_and_derivative(li.norm_tendon_length);
            (v, d * (fiso / p.tendon_slack_length))
        };
        let a = self.clamp_activation(activation);
        let (mut dlce, mut dlce_n, mut fv);
        match self.variant {
            Millard2012Variant::RigidTendon => {
                if li.tendon_length < p.tendon_slack_length - SIGNIFICANT_REAL {
                    (dlce, dlce_n, fv) = (0.0, 0.0, 1.0);
                } else {
                    dlce = self.pennation.fiber_velocity(
                        li.cos_pennation_angle,
                        lengthening_speed,
                        0.0,
                    );
                    dlce_n = dlce / (ofl * vmax);
                    fv = self.fv.value(dlce_n);
                }
            }
            Millard2012Variant::ClassicHill => {
                if !(li.cos_pennation_angle > SIGNIFICANT_REAL) {
                    return Err(MuscleError::Singular("pennation angle is 90 degrees"));
                }
                if !(a > SIGNIFICANT_REAL) {
                    return Err(MuscleError::Singular(
                        "activation is 0 (classic Hill model)",
                    ));
                }
                if !(li.active_force_length_multiplier > SIGNIFICANT_REAL) {
                    return Err(MuscleError::Singular(
                        "active-force-length factor is 0 (classic Hill model)",
                    ));
                }
                fv = undamped_fv(
                    a,
                    li.active_force_length_multiplier,
                    li.passive_force_multiplier,
                    fse,
                    li.cos_pennation_angle,
                );
                dlce_n = self.fv_inverse.value(fv);
                dlce = dlce_n * vmax * ofl;
            }
            Millard2012Variant::Damped => {
                let beta = p.fiber_damping;
                let r = self.damped_norm_fiber_velocity(
                    a,
                    li.active_force_length_multiplier,
                    li.passive_force_multiplier,
                    fse,
                    beta,
                    li.cos_pennation_angle,
                )?;
                dlce_n = r.0;
                fv = r.1;
                dlce = dlce_n * ofl * vmax;
            }
        }
        let mut dphi = self.pennation.pennation_angular_velocity(
            li.pennation_angle.tan(),
            li.fiber_length,
            dlce,
        );
        let mut dlce_at = self.pennation.fiber_velocity_along_tendon(
            li.fiber_length,
            dlce,
            li.sin_pennation_angle,
            li.cos_pennation_angle,
            dphi,
        );
        let mut dtl = if p.ignore_tendon_compliance {
            0.0
        } else {
            self.pennation.tendon_velocity(
                li.cos_pennation_angle,
                li.sin_pennation_angle,
                dphi,
                li.fiber_length,
                dlce,
                lengthening_speed,
            )
        };
        let clamped = self.is_fiber_state_clamped(li.fiber_length, dlce);
        if clamped {
            dlce = 0.0;
            dlce_n = 0.0;
            dlce_at = 0.0;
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
            tendon_stiffness,
        })
    }

    /// The damped-model fibre velocity: Newton on
    /// `g(ṽ) = F_iso(a·fal·fv(ṽ) + fpe + βṽ)cos φ − F_iso·fse`, started from the inverse-FV
    /// estimate clipped to `[−1, 1]`, tolerance `max(1e-10·F_iso, 100·SignificantReal)` N,
    /// at most 20 iterations. Returns `(ṽ, fv)`.
    fn damped_norm_fiber_velocity(
        &self,
        a: f64,
        fal: f64,
        fpe: f64,
        fse: f64,
        beta: f64,
        cos_phi: f64,
    ) -> Result<(f64, f64), MuscleError> {
        let fiso = self.params.max_isometric_force;
        let max_iter = 20;
        let tol = (1.0e-10 * fiso).max(SIGNIFICANT_REAL * 100.0);
        // starting guess from the undamped equation, guarded against singularities
        let fv0 = undamped_fv(a.max(0.01), fal.max(0.01), fpe, fse, cos_phi.max(0.01));
        let mut v = self.fv_inverse.value(fv0).clamp(-1.0, 1.0);
        let mut fv = fv0;
        let mut err: f64 = 1.0e10;
        let mut iter = 0;
        while err.abs() > tol && iter < max_iter {
            let (fv_i, dfv) = self.fv.value_and_derivative(v);
            fv = fv_i;
            let fiber_force = fiber_force(fiso, a, fal, fv, fpe, v, beta);
            err = fiber_force * cos_phi - fse * fiso;
            let derr = fiso * (a * fal * dfv + beta) * cos_phi;
            if err.abs() > tol && derr.abs() > SIGNIFICANT_REAL {
                v -= err / derr;
            } else if derr.abs() < SIGNIFICANT_REAL {
                // OpenSim perturbs by a random 5 % here; a fixed nudge keeps us deterministic
                v += if err > 0.0 { -0.05 } else { 0.05 };
            }
            iter += 1;
        }
        if err.abs() <= tol {
            Ok((v, fv))
        } else {
            Err(MuscleError::FiberVelocityNotConverged {
                residual: err,
                tolerance: tol,
            })
        }
    }

    /// Force-level quantities.
    pub fn dynamics_info(
        &self,
        li: &LengthInfo,
        vi: &VelocityInfo,
        activation: f64,
    ) -> Result<DynamicsInfo, MuscleError> {
        let p = &self.params;
        let (fiso, beta, ofl) = (
            p.max_isometric_force,
            p.fiber_damping,
            p.optimal_fiber_length,
        );
        let a = self.clamp_activation(activation);
        if !(li.fiber_length > SIGNIFICANT_REAL) {
            return Err(MuscleError::Singular("the muscle fiber has a length of 0"));
        }
        if !(li.cos_pennation_angle > SIGNIFICANT_REAL) {
            return Err(MuscleError::Singular("pennation angle is 90 degrees"));
        }
        let (mut fm, mut a_fm, mut p1_fm, mut p2_fm, mut p_fm, mut fm_at) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut dfm_dlce, mut dfm_at_dlce_at, mut dft_dtl) = (0.0, 0.0, 0.0);
        if !vi.fiber_state_clamped {
            a_fm = fiso * (a * li.active_force_length_multiplier * vi.force_velocity_multiplier);
            p1_fm = fiso * li.passive_force_multiplier;
            p2_fm = fiso * beta * vi.norm_fiber_velocity;
            p_fm = p1_fm + p2_fm;
            fm = a_fm + p_fm;
            if p.ignore_tendon_compliance && fm < 0.0 {
                fm = 0.0;
                p2_fm = -a_fm - p1_fm;
                p_fm = p1_fm + p2_fm;
            }
            fm_at = fm * li.cos_pennation_angle;
            dfm_dlce = fiber_stiffness(
                fiso,
                a,
                vi.force_velocity_multiplier,
                li.passive_force_slope,
                li.active_force_length_slope,
                ofl,
            );
            let dfm_at_dlce = self.d_fiber_force_along_tendon_d_fiber_length(
                fm,
                dfm_dlce,
                li.fiber_length,
                li.sin_pennation_angle,
                li.cos_pennation_angle,
            );
            let dphi = self
                .pennation
                .d_pennation_angle_d_fiber_length(li.fiber_length);
            let dlce_at_dlce =
                li.cos_pennation_angle - li.fiber_length * li.sin_pennation_angle * dphi;
            dfm_at_dlce_at = dfm_at_dlce * (1.0 / dlce_at_dlce);
            dft_dtl = vi.tendon_stiffness;
        }
        let fse = if p.ignore_tendon_compliance {
            fm_at / fiso
        } else {
            vi.tendon_force_multiplier
        };
        Ok(DynamicsInfo {
            activation: a,
            fiber_force: fm,
            fiber_force_along_tendon: fm_at,
            norm_fiber_force: fm / fiso,
            active_fiber_force: a_fm,
            passive_fiber_force: p_fm,
            passive_fiber_elastic_force: p1_fm,
            passive_fiber_damping_force: p2_fm,
            tendon_force: fse * fiso,
            norm_tendon_force: fse,
            fiber_stiffness: dfm_dlce,
            fiber_stiffness_along_tendon: dfm_at_dlce_at,
            tendon_stiffness: dft_dtl,
        })
    }

    /// `d(F_m cos φ)/dlᶜᴱ = (dF_m/dlᶜᴱ) cos φ − F_m sin φ dφ/dlᶜᴱ` (N/m).
    pub(crate) fn d_fiber_force_along_tendon_d_fiber_length(
        &self,
        fiber_force: f64,
        fiber_stiffness: f64,
        lce: f64,
        sin_phi: f64,
        cos_phi: f64,
    ) -> f64 {
        let dphi = self.pennation.d_pennation_angle_d_fiber_length(lce);
        let dcos = -sin_phi * dphi;
        fiber_stiffness * cos_phi + fiber_force * dcos
    }

    /// OpenSim's `calcActiveFiberForceAlongTendon(a, lᶜᴱ, l̇ᶜᴱ)`:
    /// `F_iso·clamp(a)·fal(lᶜᴱ/l_opt)·fv(l̇ᶜᴱ/(l_opt v_max))·cos φ` (N), 0 at or below l_min.
    ///
    /// Faithful to a quirk of OpenSim 4.6: φ is computed from the *normalized* fibre length
    /// (`calcPennationAngle(lceN)`), so it is nearly 0 for pennated muscles
    /// (sin φ = l_opt sin φ_opt / l̃ᶜᴱ instead of / lᶜᴱ).
    pub fn active_fiber_force_along_tendon(
        &self,
        activation: f64,
        fiber_length: f64,
        fiber_velocity: f64,
    ) -> f64 {
        if fiber_length <= self.min_fiber_length {
            return 0.0;
        }
        let p = &self.params;
        let ca = self.clamp_activation(activation);
        let lce_n = fiber_length / p.optimal_fiber_length;
        let dlce_n = fiber_velocity / (p.optimal_fiber_length * p.max_contraction_velocity);
        let fal = self.fal.value(lce_n);
        let fv = self.fv.value(dlce_n);
        // sic: OpenSim passes the normalized length here
        let phi = self.pennation.pennation_angle(lce_n);
        p.max_isometric_force * (ca * fal * fv) * phi.cos()
    }

    /// OpenSim's `calcInextensibleTendonActiveFiberForce(s, a)`, the active force capacity that
    /// static optimization uses (behaviour 19): the tendon held at its slack length,
    /// `lᶜᴱ = lᶜᴱ(L, l_s)`, `l̇ᶜᴱ = L̇ cos φ`, then
    /// [`Self::active_fiber_force_along_tendon`] (N).
    pub fn inextensible_tendon_active_fiber_force(
        &self,
        activation: f64,
        path_length: f64,
        lengthening_speed: f64,
    ) -> f64 {
        let lce = self
            .pennation
            .fiber_length(path_length, self.params.tendon_slack_length);
        let phi = self.pennation.pennation_angle(lce);
        let dlce = self
            .pennation
            .fiber_velocity(phi.cos(), lengthening_speed, 0.0);
        if dlce.is_nan() {
            return 0.0;
        }
        self.active_fiber_force_along_tendon(activation, lce, dlce)
    }

    /// One full evaluation: length, velocity and force levels plus the state derivatives.
    /// (A caller whose muscle is disabled or whose actuation is overridden sets the derivatives
    /// to 0, as OpenSim does.)
    pub fn evaluate(&self, input: &MuscleInput) -> Result<MuscleEvaluation, MuscleError> {
        let length = self.length_info(input.path_length, input.fiber_length);
        let velocity = self.velocity_info(&length, input.lengthening_speed, input.activation)?;
        let dynamics = self.dynamics_info(&length, &velocity, input.activation)?;
        let activation_derivative = if self.params.ignore_activation_dynamics {
            0.0
        } else {
            self.activation
                .derivative(dynamics.activation, input.excitation)
        };
        let fiber_length_derivative = if self.params.ignore_tendon_compliance {
            0.0
        } else {
            velocity.fiber_velocity
        };
        Ok(MuscleEvaluation {
            length,
            velocity,
            dynamics,
            activation_derivative,
            fiber_length_derivative,
        })
    }
}

/// `F_iso(a·fal·fv) + (F_iso·fpe + F_iso·β·ṽ)` (N), grouped as OpenSim.
#[inline]
pub(crate) fn fiber_force(
    fiso: f64,
    a: f64,
    fal: f64,
    fv: f64,
    fpe: f64,
    dlce_n: f64,
    beta: f64,
) -> f64 {
    fiso * (a * fal * fv) + (fiso * fpe + fiso * beta * dlce_n)
}

/// `(fse/cos φ − fpe)/(a·fal)`: the fv the undamped equilibrium needs.
#[inline]
fn undamped_fv(a: f64, fal: f64, fpe: f64, fse: f64, cos_phi: f64) -> f64 {
    (fse / cos_phi - fpe) / (a * fal)
}

/// `dF_m/dlᶜᴱ = F_iso(a·(dfal/dl̃)/l_opt·fv + (dfpe/dl̃)/l_opt)` (N/m).
#[inline]
pub(crate) fn fiber_stiffness(fiso: f64, a: f64, fv: f64, dfpe: f64, dfal: f64, ofl: f64) -> f64 {
    let k = 1.0 / ofl;
    fiso * (a * (dfal * k) * fv + dfpe * k)
}
