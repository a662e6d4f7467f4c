//! Muscles of the `ForceSet`: the typed `.osim` muscle → [`handsim_muscle`] model, its path and
//! its auxiliary states.

use handsim_muscle::curves::{
    ActiveForceLengthParameters, FiberForceLengthParameters, ForceVelocityParameters,
    TendonForceLengthParameters,
};
use handsim_muscle::{Millard2012Muscle, Millard2012Parameters, Millard2012Variant};
use handsim_osim::Millard2012Muscle as OsimMillard;

/// The muscle-model parameters of a typed `Millard2012EquilibriumMuscle`, as written in the file
/// (the muscle model applies OpenSim's finalize-time fix-ups itself, trap 7).
pub fn millard_parameters(m: &OsimMillard) -> Millard2012Parameters {
    let c = &m.muscle;
    let fal = &m.active_force_length_curve;
    let fv = &m.force_velocity_curve;
    let fpe = &m.fiber_force_length_curve;
    let fse = &m.tendon_force_length_curve;
    Millard2012Parameters {
        max_isometric_force: c.max_isometric_force,
        optimal_fiber_length: c.optimal_fiber_length,
        tendon_slack_length: c.tendon_slack_length,
        pennation_angle_at_optimal: c.pennation_angle_at_optimal,
        max_contraction_velocity: c.max_contraction_velocity,
        ignore_tendon_compliance: c.ignore_tendon_compliance,
        ignore_activation_dynamics: c.ignore_activation_dynamics,
        fiber_damping: m.fiber_damping,
        default_activation: m.default_activation,
        default_fiber_length: m.default_fiber_length,
        activation_time_constant: m.activation_time_constant,
        deactivation_time_constant: m.deactivation_time_constant,
        minimum_activation: m.minimum_activation,
        maximum_pennation_angle: m.maximum_pennation_angle,
        min_control: c.min_control,
        active_force_length: ActiveForceLengthParameters {
            min_norm_active_fiber_length: fal.min_norm_active_fiber_length,
            transition_norm_fiber_length: fal.transition_norm_fiber_length,
            max_norm_active_fiber_length: fal.max_norm_active_fiber_length,
            shallow_ascending_slope: fal.shallow_ascending_slope,
            minimum_value: fal.minimum_value,
        },
        force_velocity: ForceVelocityParameters {
            concentric_slope_at_vmax: fv.concentric_slope_at_vmax,
            concentric_slope_near_vmax: fv.concentric_slope_near_vmax,
            isometric_slope: fv.isometric_slope,
            eccentric_slope_at_vmax: fv.eccentric_slope_at_vmax,
            eccentric_slope_near_vmax: fv.eccentric_slope_near_vmax,
            max_eccentric_velocity_force_multiplier: fv.max_eccentric_velocity_force_multiplier,
            concentric_curviness: fv.concentric_curviness,
            eccentric_curviness: fv.eccentric_curviness,
        },
        fiber_force_length: FiberForceLengthParameters {
            strain_at_zero_force: fpe.strain_at_zero_force,
            strain_at_one_norm_force: fpe.strain_at_one_norm_force,
            stiffness_at_low_force: fpe.stiffness_at_low_force,
            stiffness_at_one_norm_force: fpe.stiffness_at_one_norm_force,
            curviness: fpe.curviness,
        },
        tendon_force_length: TendonForceLengthParameters {
            strain_at_one_norm_force: fse.strain_at_one_norm_force,
            stiffness_at_one_norm_force: fse.stiffness_at_one_norm_force,
            norm_force_at_toe_end: fse.norm_force_at_toe_end,
            curviness: fse.curviness,
        },
    }
}

/// One muscle of the force set: its model, path, control slot and auxiliary-state slots.
#[derive(Debug)]
pub struct MuscleForce {
    /// The muscle's name.
    pub name: String,
    /// Index into `handsim_osim::Model::forces`.
    pub force: usize,
    /// `appliesForce`: a disabled muscle applies nothing and its state derivatives are 0.
    pub applies_force: bool,
    /// Index of its path in [`crate::Model::paths`].
    pub path: usize,
    /// Its control slot (index into the control vector).
    pub control: usize,
    /// The muscle model (fix-ups applied, curves built).
    pub model: Millard2012Muscle,
    /// Auxiliary-state slot of its activation (none when `ignore_activation_dynamics`).
    pub activation_state: Option<usize>,
    /// Auxiliary-state slot of its fibre length (none with a rigid tendon).
    pub fiber_length_state: Option<usize>,
}

impl MuscleForce {
    /// Whether its tendon is rigid (no fibre-length state).
    pub fn is_rigid(&self) -> bool {
        self.model.variant() == Millard2012Variant::RigidTendon
    }
}
