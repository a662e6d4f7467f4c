//! Muscle models: Millard2012EquilibriumMuscle, Thelen2003Muscle and Schutte1993Muscle_Deprecated,
//! with their curve objects.
//!
//! Values are kept exactly as written in the file (absent ⇒ OpenSim's constructed default). The
//! fix-ups OpenSim applies at `finalizeFromProperties` (e.g. the damped Millard variant forcing
//! the active-force-length `minimum_value` and the force-velocity slopes at vmax to 0) are *not*
//! applied here: they belong to the muscle model, which must apply them.
//!
//! The [`Default`]s here are OpenSim 4.6's constructed property defaults and are the ones the
//! reader applies to absent properties (it reads `default()` fields, it writes no numbers of its
//! own). The muscle model (`handsim-muscle`, which this crate does not depend on: the reader
//! knows nothing of muscle dynamics) holds the same Millard values as its own `Default`; the
//! simulator's unit test `forces::muscle::tests` fails if the two sets ever differ.

use handsim_functions::Function;
use serde::Serialize;

use crate::path::GeometryPath;

/// Properties every muscle has (OpenSim `PathActuator` + `Muscle`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MuscleCommon {
    /// The muscle's path.
    pub path: GeometryPath,
    /// `optimal_force` (PathActuator), default 1.
    pub optimal_force: f64,
    /// `min_control`: absent ⇒ the muscle's `minimum_activation` (OpenSim 4.6 default 0.01).
    pub min_control: f64,
    /// `max_control`, default 1.
    pub max_control: f64,
    /// `max_isometric_force`, N, default 1000.
    pub max_isometric_force: f64,
    /// `optimal_fiber_length`, m, default 0.1.
    pub optimal_fiber_length: f64,
    /// `tendon_slack_length`, m, default 0.2.
    pub tendon_slack_length: f64,
    /// `pennation_angle_at_optimal`, rad, default 0.
    pub pennation_angle_at_optimal: f64,
    /// `max_contraction_velocity`, optimal fiber lengths per second, default 10.
    pub max_contraction_velocity: f64,
    /// `ignore_tendon_compliance` (rigid tendon), default false.
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics` (activation = excitation), default false.
    pub ignore_activation_dynamics: bool,
}

impl Default for MuscleCommon {
    /// OpenSim's defaults, with an empty path (a muscle read from a file always has its own).
    fn default() -> Self {
        MuscleCommon {
            path: GeometryPath {
                points: Vec::new(),
                wraps: Vec::new(),
            },
            optimal_force: 1.0,
            min_control: 0.01,
            max_control: 1.0,
            max_isometric_force: 1000.0,
            optimal_fiber_length: 0.1,
            tendon_slack_length: 0.2,
            pennation_angle_at_optimal: 0.0,
            max_contraction_velocity: 10.0,
            ignore_tendon_compliance: false,
            ignore_activation_dynamics: false,
        }
    }
}

/// `Millard2012EquilibriumMuscle`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Millard2012Muscle {
    /// Path and the generic muscle properties.
    pub muscle: MuscleCommon,
    /// `fiber_damping` β, default 0.1.
    pub fiber_damping: f64,
    /// `default_activation`, default 0.05.
    pub default_activation: f64,
    /// `default_fiber_length`, m: default **0.1** whatever `optimal_fiber_length` is (behaviour 8).
    pub default_fiber_length: f64,
    /// `activation_time_constant`, s, default 0.010.
    pub activation_time_constant: f64,
    /// `deactivation_time_constant`, s, default 0.040.
    pub deactivation_time_constant: f64,
    /// `minimum_activation`, default 0.01.
    pub minimum_activation: f64,
    /// `maximum_pennation_angle`, rad, default acos(0.1).
    pub maximum_pennation_angle: f64,
    /// `ActiveForceLengthCurve`.
    pub active_force_length_curve: ActiveForceLengthCurve,
    /// `ForceVelocityCurve`.
    pub force_velocity_curve: ForceVelocityCurve,
    /// `FiberForceLengthCurve`.
    pub fiber_force_length_curve: FiberForceLengthCurve,
    /// `TendonForceLengthCurve`.
    pub tendon_force_length_curve: TendonForceLengthCurve,
}

impl Default for Millard2012Muscle {
    /// OpenSim's defaults (curves included), with an empty path.
    fn default() -> Self {
        Millard2012Muscle {
            muscle: MuscleCommon::default(),
            fiber_damping: 0.1,
            default_activation: 0.05,
            // Behaviour 8: the class default is 0.1 m whatever optimal_fiber_length is.
            default_fiber_length: 0.1,
            activation_time_constant: 0.010,
            deactivation_time_constant: 0.040,
            minimum_activation: 0.01,
            maximum_pennation_angle: 0.1f64.acos(),
            active_force_length_curve: ActiveForceLengthCurve::default(),
            force_velocity_curve: ForceVelocityCurve::default(),
            fiber_force_length_curve: FiberForceLengthCurve::default(),
            tendon_force_length_curve: TendonForceLengthCurve::default(),
        }
    }
}

/// `ActiveForceLengthCurve` (normalized fiber length → active force multiplier).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ActiveForceLengthCurve {
    /// `min_norm_active_fiber_length`, default 0.4441.
    pub min_norm_active_fiber_length: f64,
    /// `transition_norm_fiber_length`, default 0.73.
    pub transition_norm_fiber_length: f64,
    /// `max_norm_active_fiber_length`, default 1.8123.
    pub max_norm_active_fiber_length: f64,
    /// `shallow_ascending_slope`, default 0.8616.
    pub shallow_ascending_slope: f64,
    /// `minimum_value`, default 0.1 (forced to 0 by the damped and rigid Millard variants).
    pub minimum_value: f64,
}

impl Default for ActiveForceLengthCurve {
    fn default() -> Self {
        ActiveForceLengthCurve {
            min_norm_active_fiber_length: 0.4441,
            transition_norm_fiber_length: 0.73,
            max_norm_active_fiber_length: 1.8123,
            shallow_ascending_slope: 0.8616,
            minimum_value: 0.1,
        }
    }
}

/// `ForceVelocityCurve` (normalized fiber velocity in [−1, 1] → force multiplier).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForceVelocityCurve {
    /// `concentric_slope_at_vmax`, default 0.
    pub concentric_slope_at_vmax: f64,
    /// `concentric_slope_near_vmax`, default 0.25.
    pub concentric_slope_near_vmax: f64,
    /// `isometric_slope`, default 5.
    pub isometric_slope: f64,
    /// `eccentric_slope_at_vmax`, default 0.
    pub eccentric_slope_at_vmax: f64,
    /// `eccentric_slope_near_vmax`, default 0.15.
    pub eccentric_slope_near_vmax: f64,
    /// `max_eccentric_velocity_force_multiplier`, default 1.4.
    pub max_eccentric_velocity_force_multiplier: f64,
    /// `concentric_curviness`, default 0.6.
    pub concentric_curviness: f64,
    /// `eccentric_curviness`, default 0.9.
    pub eccentric_curviness: f64,
}

impl Default for ForceVelocityCurve {
    fn default() -> Self {
        ForceVelocityCurve {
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

/// `FiberForceLengthCurve` (passive fiber force). The three optional properties are set all
/// together or not at all (OpenSim rejects a partial set); all `None` ⇒ `k_low = 0.2`,
/// `k_iso = 2/(e1 − e0)`, curviness 0.75.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FiberForceLengthCurve {
    /// `strain_at_zero_force` e0, default 0.
    pub strain_at_zero_force: f64,
    /// `strain_at_one_norm_force` e1, default 0.7.
    pub strain_at_one_norm_force: f64,
    /// `stiffness_at_low_force` (optional).
    pub stiffness_at_low_force: Option<f64>,
    /// `stiffness_at_one_norm_force` (optional).
    pub stiffness_at_one_norm_force: Option<f64>,
    /// `curviness` (optional).
    pub curviness: Option<f64>,
}

impl Default for FiberForceLengthCurve {
    fn default() -> Self {
        FiberForceLengthCurve {
            strain_at_zero_force: 0.0,
            strain_at_one_norm_force: 0.7,
            stiffness_at_low_force: None,
            stiffness_at_one_norm_force: None,
            curviness: None,
        }
    }
}

/// `TendonForceLengthCurve`. The optional properties unset ⇒ `k_iso = 1.375/e`, toe force 2/3,
/// curviness 0.5.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TendonForceLengthCurve {
    /// `strain_at_one_norm_force` e, default 0.049.
    pub strain_at_one_norm_force: f64,
    /// `stiffness_at_one_norm_force` (optional).
    pub stiffness_at_one_norm_force: Option<f64>,
    /// `norm_force_at_toe_end` (optional).
    pub norm_force_at_toe_end: Option<f64>,
    /// `curviness` (optional).
    pub curviness: Option<f64>,
}

impl Default for TendonForceLengthCurve {
    fn default() -> Self {
        TendonForceLengthCurve {
            strain_at_one_norm_force: 0.049,
            stiffness_at_one_norm_force: None,
            norm_force_at_toe_end: None,
            curviness: None,
        }
    }
}

/// `Thelen2003Muscle`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Thelen2003Muscle {
    /// Path and the generic muscle properties.
    pub muscle: MuscleCommon,
    /// `default_activation`, default 0.05.
    pub default_activation: f64,
    /// `default_fiber_length`, m, default 0.1.
    pub default_fiber_length: f64,
    /// `activation_time_constant`, s, default 0.015.
    pub activation_time_constant: f64,
    /// `deactivation_time_constant`, s, default 0.050.
    pub deactivation_time_constant: f64,
    /// `minimum_activation`, default 0.01.
    pub minimum_activation: f64,
    /// `maximum_pennation_angle`, rad, default acos(0.1).
    pub maximum_pennation_angle: f64,
    /// `FmaxTendonStrain`, default 0.04.
    pub fmax_tendon_strain: f64,
    /// `FmaxMuscleStrain`, default 0.6.
    pub fmax_muscle_strain: f64,
    /// `KshapeActive`, default 0.45.
    pub kshape_active: f64,
    /// `KshapePassive`, default 5.
    pub kshape_passive: f64,
    /// `Af`, default 0.25.
    pub af: f64,
    /// `Flen`, default 1.4.
    pub flen: f64,
    /// `fv_linear_extrap_threshold`, default 0.95.
    pub fv_linear_extrap_threshold: f64,
}

impl Default for Thelen2003Muscle {
    /// OpenSim's defaults, with an empty path.
    fn default() -> Self {
        Thelen2003Muscle {
            muscle: MuscleCommon::default(),
            default_activation: 0.05,
            default_fiber_length: 0.1,
            activation_time_constant: 0.015,
            deactivation_time_constant: 0.050,
            minimum_activation: 0.01,
            maximum_pennation_angle: 0.1f64.acos(),
            fmax_tendon_strain: 0.04,
            fmax_muscle_strain: 0.6,
            kshape_active: 0.45,
            kshape_passive: 5.0,
            af: 0.25,
            flen: 1.4,
            fv_linear_extrap_threshold: 0.95,
        }
    }
}

/// `Schutte1993Muscle_Deprecated` (SIMM's muscle: curves as functions in the file, its own
/// activation dynamics and damping).
///
/// Its generic properties have the `Muscle` class defaults (`min_control` 0 when absent). A curve
/// property absent from the file is `None`: the muscle model then uses OpenSim's constructed
/// default — and for `passive_force_length_curve` OpenSim's exponential instead of any curve
/// (behaviour 63), which is why absence is kept rather than filled in here.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Schutte1993Muscle {
    /// Path and the generic muscle properties.
    pub muscle: MuscleCommon,
    /// `time_scale`, s, default 0.1.
    pub time_scale: f64,
    /// `activation1`, default 7.667.
    pub activation1: f64,
    /// `activation2`, default 1.459854.
    pub activation2: f64,
    /// `damping`, default 0.1.
    pub damping: f64,
    /// `tendon_force_length_curve` (normalized force of tendon strain), `None` if absent.
    pub tendon_force_length_curve: Option<Function>,
    /// `active_force_length_curve` (of normalized fibre length), `None` if absent.
    pub active_force_length_curve: Option<Function>,
    /// `passive_force_length_curve` (of normalized fibre length), `None` if absent.
    pub passive_force_length_curve: Option<Function>,
    /// Initial activation state. Not a property of this class: OpenSim's `initSystem` starts the
    /// state at 0; kept here so that setups and tasks can override it (never written).
    pub default_activation: f64,
}

impl Default for Schutte1993Muscle {
    /// OpenSim's defaults, with an empty path.
    fn default() -> Self {
        Schutte1993Muscle {
            muscle: MuscleCommon {
                min_control: 0.0,
                ..MuscleCommon::default()
            },
            time_scale: 0.1,
            activation1: 7.667,
            activation2: 1.459854,
            damping: 0.1,
            tendon_force_length_curve: None,
            active_force_length_curve: None,
            passive_force_length_curve: None,
            default_activation: 0.0,
        }
    }
}

/// `Delp1990Muscle_Deprecated` (SIMM's muscle with a fibre mass: three states, the third the fibre
/// velocity). Its properties are of OpenSim's old kind: curves are read only in the wrapper form
/// `<force_velocity_curve><SimmSpline>…</SimmSpline></force_velocity_curve>` (a `<SimmSpline
/// name="force_velocity_curve">` child is ignored by OpenSim 4.6, and here). Absent curves are
/// `None` (OpenSim's class defaults, which the muscle model holds).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Delp1990Muscle {
    /// Path and the generic muscle properties (`min_control` 0 when absent).
    pub muscle: MuscleCommon,
    /// `time_scale`, s, default 0.1.
    pub time_scale: f64,
    /// `activation1`, default 7.667.
    pub activation1: f64,
    /// `activation2`, default 1.459854.
    pub activation2: f64,
    /// `mass` (normalized), default 0.00287.
    pub mass: f64,
    /// `tendon_force_length_curve`, `None` if absent.
    pub tendon_force_length_curve: Option<Function>,
    /// `active_force_length_curve`, `None` if absent.
    pub active_force_length_curve: Option<Function>,
    /// `passive_force_length_curve`, `None` if absent.
    pub passive_force_length_curve: Option<Function>,
    /// `force_velocity_curve`, `None` if absent.
    pub force_velocity_curve: Option<Function>,
    /// Initial activation state. Not a property: OpenSim starts it at 0 (never written).
    pub default_activation: f64,
}

impl Default for Delp1990Muscle {
    /// OpenSim's defaults, with an empty path.
    fn default() -> Self {
        Delp1990Muscle {
            muscle: MuscleCommon {
                min_control: 0.0,
                ..MuscleCommon::default()
            },
            time_scale: 0.1,
            activation1: 7.667,
            activation2: 1.459854,
            mass: 0.00287,
            tendon_force_length_curve: None,
            active_force_length_curve: None,
            passive_force_length_curve: None,
            force_velocity_curve: None,
            default_activation: 0.0,
        }
    }
}
