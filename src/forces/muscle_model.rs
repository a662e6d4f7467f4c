//! [`MuscleModel`]: the muscle models forward dynamics evaluates (Millard2012EquilibriumMuscle,
//! Thelen2003Muscle, Schutte1993Muscle_Deprecated, Delp1990Muscle_Deprecated) behind one
//! interface, and their initial fibre length.
//!
//! Both models share the evaluation types of [`handsim_muscle`] ([`MuscleInput`] →
//! [`MuscleEvaluation`]); they differ in their states at `initSystem` and in their equilibrium:
//! * Millard: the fibre-length state starts at `default_fiber_length` clamped to the minimum
//!   fibre length; its equilibrium is static (path speed ignored).
//! * Thelen: the state starts at `default_fiber_length` itself (OpenSim applies no clamp there);
//!   its equilibrium shares the path's lengthening speed between fibre and tendon.
//! * Schutte (an `ActivationFiberLengthMuscle_Deprecated`): both states start at 0 (the class has
//!   no default properties) and are used unclamped; its "equilibrium" is SIMM's
//!   `computeIsometricForce` (static, never fails; behaviour 65).
//! * Delp: as Schutte, with a third state, the fibre velocity (starts at 0; its derivative from
//!   [`MuscleModel::evaluate_with_fiber_velocity`]).

use handsim_muscle::{
    compute_initial_fiber_equilibrium, thelen2003_equilibrium, Delp1990Muscle, Equilibrium,
    EquilibriumError, EquilibriumState, Millard2012Muscle, Millard2012Variant, MuscleError,
    MuscleEvaluation, MuscleInput, Schutte1993Muscle, Thelen2003Muscle,
};

/// The properties every muscle model has that the simulator reads (a copy, in SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleDefaults {
    /// `default_activation`.
    pub default_activation: f64,
    /// `default_fiber_length` (m).
    pub default_fiber_length: f64,
    /// `ignore_activation_dynamics` (activation = excitation, no activation state).
    pub ignore_activation_dynamics: bool,
    /// `ignore_tendon_compliance` (rigid tendon, no fibre-length state).
    pub ignore_tendon_compliance: bool,
}

/// A finalized muscle model of the force set. Immutable, `Send + Sync`.
#[derive(Debug, Clone)]
pub enum MuscleModel {
    /// `Millard2012EquilibriumMuscle`.
    Millard2012(Box<Millard2012Muscle>),
    /// `Thelen2003Muscle`.
    Thelen2003(Box<Thelen2003Muscle>),
    /// `Schutte1993Muscle_Deprecated`.
    Schutte1993(Box<Schutte1993Muscle>),
    /// `Delp1990Muscle_Deprecated`.
    Delp1990(Box<Delp1990Muscle>),
}

impl MuscleModel {
    /// The OpenSim type name.
    pub fn type_name(&self) -> &'static str {
        match self {
            MuscleModel::Millard2012(_) => "Millard2012EquilibriumMuscle",
            MuscleModel::Thelen2003(_) => "Thelen2003Muscle",
            MuscleModel::Schutte1993(_) => "Schutte1993Muscle_Deprecated",
            MuscleModel::Delp1990(_) => "Delp1990Muscle_Deprecated",
        }
    }

    /// The properties the simulator reads.
    pub fn parameters(&self) -> MuscleDefaults {
        match self {
            MuscleModel::Millard2012(m) => {
                let p = m.parameters();
                MuscleDefaults {
                    default_activation: p.default_activation,
                    default_fiber_length: p.default_fiber_length,
                    ignore_activation_dynamics: p.ignore_activation_dynamics,
                    ignore_tendon_compliance: p.ignore_tendon_compliance,
                }
            }
            MuscleModel::Thelen2003(m) => {
                let p = m.parameters();
                MuscleDefaults {
                    default_activation: p.default_activation,
                    default_fiber_length: p.default_fiber_length,
                    ignore_activation_dynamics: p.ignore_activation_dynamics,
                    ignore_tendon_compliance: p.ignore_tendon_compliance,
                }
            }
            MuscleModel::Schutte1993(m) => {
                let p = m.parameters();
                MuscleDefaults {
                    default_activation: p.default_activation,
                    default_fiber_length: p.default_fiber_length,
                    ignore_activation_dynamics: p.ignore_activation_dynamics,
                    ignore_tendon_compliance: p.ignore_tendon_compliance,
                }
            }
            // not properties of the class: OpenSim starts both states at 0
            MuscleModel::Delp1990(m) => {
                let p = m.parameters();
                MuscleDefaults {
                    default_activation: 0.0,
                    default_fiber_length: 0.0,
                    ignore_activation_dynamics: p.ignore_activation_dynamics,
                    ignore_tendon_compliance: p.ignore_tendon_compliance,
                }
            }
        }
    }

    /// Whether its tendon is rigid (no fibre-length state).
    pub fn is_rigid(&self) -> bool {
        match self {
            MuscleModel::Millard2012(m) => m.variant() == Millard2012Variant::RigidTendon,
            // Thelen and Schutte refuse a rigid tendon (`new`).
            MuscleModel::Thelen2003(_) | MuscleModel::Schutte1993(_) | MuscleModel::Delp1990(_) => {
                false
            }
        }
    }

    /// The Millard model, if it is one.
    pub fn as_millard(&self) -> Option<&Millard2012Muscle> {
        match self {
            MuscleModel::Millard2012(m) => Some(m),
            _ => None,
        }
    }

    /// The Thelen model, if it is one.
    pub fn as_thelen(&self) -> Option<&Thelen2003Muscle> {
        match self {
            MuscleModel::Thelen2003(m) => Some(m),
            _ => None,
        }
    }

    /// The Schutte model, if it is one.
    pub fn as_schutte(&self) -> Option<&Schutte1993Muscle> {
        match self {
            MuscleModel::Schutte1993(m) => Some(m),
            _ => None,
        }
    }

    /// Whether it has a fibre-velocity state (Delp1990's third state).
    pub fn has_fiber_velocity_state(&self) -> bool {
        matches!(self, MuscleModel::Delp1990(_))
    }

    /// Whether the fibre equilibrium uses the path's lengthening speed (Thelen's only).
    pub fn equilibrium_uses_speed(&self) -> bool {
        matches!(self, MuscleModel::Thelen2003(_))
    }

    /// Activation used in force computations: `clamp(a, a_min, 1)` (Schutte: as given).
    pub fn clamp_activation(&self, activation: f64) -> f64 {
        match self {
            MuscleModel::Millard2012(m) => m.clamp_activation(activation),
            MuscleModel::Thelen2003(m) => m.clamp_activation(activation),
            MuscleModel::Schutte1993(_) | MuscleModel::Delp1990(_) => activation,
        }
    }

    /// Minimum fibre length (m; Schutte has none: 0).
    pub fn min_fiber_length(&self) -> f64 {
        match self {
            MuscleModel::Millard2012(m) => m.min_fiber_length(),
            MuscleModel::Thelen2003(m) => m.min_fiber_length(),
            MuscleModel::Schutte1993(_) | MuscleModel::Delp1990(_) => 0.0,
        }
    }

    /// One full evaluation (length, velocity, force levels and state derivatives); a Delp muscle
    /// is evaluated with its fibre-velocity state at 0 (use
    /// [`MuscleModel::evaluate_with_fiber_velocity`]).
    pub fn evaluate(&self, input: &MuscleInput) -> Result<MuscleEvaluation, MuscleError> {
        self.evaluate_with_fiber_velocity(input, 0.0)
            .map(|(e, _)| e)
    }

    /// [`MuscleModel::evaluate`] with the fibre-velocity state `fiber_velocity` (m/s), also
    /// giving that state's derivative (m/s²; 0 for the models without it).
    pub fn evaluate_with_fiber_velocity(
        &self,
        input: &MuscleInput,
        fiber_velocity: f64,
    ) -> Result<(MuscleEvaluation, f64), MuscleError> {
        match self {
            MuscleModel::Millard2012(m) => m.evaluate(input).map(|e| (e, 0.0)),
            MuscleModel::Thelen2003(m) => m.evaluate(input).map(|e| (e, 0.0)),
            MuscleModel::Schutte1993(m) => m.evaluate(input).map(|e| (e, 0.0)),
            MuscleModel::Delp1990(m) => m
                .evaluate(input, fiber_velocity)
                .map(|e| (e.evaluation, e.fiber_velocity_derivative)),
        }
    }

    /// The fibre-length state `initSystem` gives, before any equilibrium (m): Millard's
    /// `default_fiber_length` clamped to the minimum, Thelen's unclamped, Schutte's 0.
    pub fn initial_fiber_length(&self) -> f64 {
        match self {
            MuscleModel::Millard2012(m) => {
                m.clamp_fiber_length(m.parameters().default_fiber_length)
            }
            MuscleModel::Thelen2003(m) => m.initial_fiber_length(),
            MuscleModel::Schutte1993(m) => m.parameters().default_fiber_length,
            MuscleModel::Delp1990(_) => 0.0,
        }
    }

    /// The model's own initial fibre equilibrium at `activation`, path length `path_length`
    /// (m) and lengthening speed `lengthening_speed` (m/s; Millard's and Schutte's are static and
    /// ignore it). Schutte's `computeIsometricForce` never fails: its last iterate is reported
    /// as [`Equilibrium::Converged`] whatever its force error (OpenSim accepts it silently).
    pub fn equilibrium(
        &self,
        activation: f64,
        path_length: f64,
        lengthening_speed: f64,
    ) -> Result<Equilibrium, EquilibriumError> {
        match self {
            MuscleModel::Millard2012(m) => {
                compute_initial_fiber_equilibrium(m, activation, path_length)
            }
            MuscleModel::Thelen2003(m) => {
                thelen2003_equilibrium::compute_initial_fiber_equilibrium(
                    m,
                    activation,
                    path_length,
                    lengthening_speed,
                )
            }
            MuscleModel::Delp1990(m) => {
                let r = m.isometric_force(activation, path_length);
                Ok(Equilibrium::Converged(EquilibriumState {
                    fiber_length: r.fiber_length,
                    tendon_force: r.tendon_force,
                    residual: r.error_force,
                    iterations: r.iterations,
                }))
            }
            MuscleModel::Schutte1993(m) => {
                let r = m.isometric_force(activation, path_length);
                Ok(Equilibrium::Converged(EquilibriumState {
                    fiber_length: r.fiber_length,
                    tendon_force: r.tendon_force,
                    residual: r.error_force,
                    iterations: r.iterations,
                }))
            }
        }
    }
}
