//! Muscles of the `ForceSet`: the typed `.osim` muscle → [`handsim_muscle`] model, its path and
//! its auxiliary states.

use handsim_muscle::curves::{
    ActiveForceLengthParameters, FiberForceLengthParameters, ForceVelocityParameters,
    TendonForceLengthParameters,
};
use handsim_muscle::{
    Delp1990Parameters, Millard2012Parameters, Schutte1993Parameters, Thelen2003Parameters,
};
use handsim_osim::{
    Delp1990Muscle as OsimDelp, Millard2012Muscle as OsimMillard, Schutte1993Muscle as OsimSchutte,
    Thelen2003Muscle as OsimThelen,
};

use super::muscle_model::MuscleModel;

/// `same_named_fields!(T { a => [x, y], b => [z] } with { w: e })` is `T { x: a.x, y: a.y, z: b.z,
/// w: e }`: the typed `.osim` muscle and the muscle model name their properties alike, but live
/// in crates that do not know each other (so no `From`), hence one list of names instead of a
/// hand-copied `x: a.x` per field. The literal has no `..`: a field added to `T`, or renamed on
/// either side, is a compile error here rather than a silently defaulted value.
macro_rules! same_named_fields {
    ($ty:ident { $($src:expr => [$($field:ident),* $(,)?]),* $(,)? }
     $(with { $($other:ident: $value:expr),* $(,)? })?) => {
        $ty { $($($field: $src.$field,)*)* $($($other: $value,)*)? }
    };
}

/// The muscle-model parameters of a typed `Millard2012EquilibriumMuscle`, as written in the file
/// (the muscle model applies OpenSim's finalize-time fix-ups itself, behaviour 7).
///
/// Both crates also hold OpenSim's defaults for absent properties (the reader's in
/// `handsim_osim::Millard2012Muscle::default`, the model's in `Millard2012Parameters::default`);
/// the tests below fail if the two ever differ.
pub fn millard_parameters(m: &OsimMillard) -> Millard2012Parameters {
    let (fal, fv) = (&m.active_force_length_curve, &m.force_velocity_curve);
    let (fpe, fse) = (&m.fiber_force_length_curve, &m.tendon_force_length_curve);
    same_named_fields!(Millard2012Parameters {
        m.muscle => [
            max_isometric_force, optimal_fiber_length, tendon_slack_length,
            pennation_angle_at_optimal, max_contraction_velocity, ignore_tendon_compliance,
            ignore_activation_dynamics, min_control,
        ],
        m => [
            fiber_damping, default_activation, default_fiber_length, activation_time_constant,
            deactivation_time_constant, minimum_activation, maximum_pennation_angle,
        ],
    } with {
        active_force_length: same_named_fields!(ActiveForceLengthParameters {
            fal => [
                min_norm_active_fiber_length, transition_norm_fiber_length,
                max_norm_active_fiber_length, shallow_ascending_slope, minimum_value,
            ],
        }),
        force_velocity: same_named_fields!(ForceVelocityParameters {
            fv => [
                concentric_slope_at_vmax, concentric_slope_near_vmax, isometric_slope,
                eccentric_slope_at_vmax, eccentric_slope_near_vmax,
                max_eccentric_velocity_force_multiplier, concentric_curviness, eccentric_curviness,
            ],
        }),
        fiber_force_length: same_named_fields!(FiberForceLengthParameters {
            fpe => [
                strain_at_zero_force, strain_at_one_norm_force, stiffness_at_low_force,
                stiffness_at_one_norm_force, curviness,
            ],
        }),
        tendon_force_length: same_named_fields!(TendonForceLengthParameters {
            fse => [strain_at_one_norm_force, stiffness_at_one_norm_force, norm_force_at_toe_end, curviness],
        }),
    })
}

/// The muscle-model parameters of a typed `Thelen2003Muscle`, as written in the file (absent
/// properties hold OpenSim 4.6's class defaults, `FmaxTendonStrain` 0.04 and `Flen` 1.4; the
/// tests below fail if the reader's and the model's defaults ever differ).
pub fn thelen_parameters(m: &OsimThelen) -> Thelen2003Parameters {
    same_named_fields!(Thelen2003Parameters {
        m.muscle => [
            max_isometric_force, optimal_fiber_length, tendon_slack_length,
            pennation_angle_at_optimal, max_contraction_velocity, ignore_tendon_compliance,
            ignore_activation_dynamics, min_control,
        ],
        m => [
            default_activation, default_fiber_length, fmax_tendon_strain, fmax_muscle_strain,
            kshape_active, kshape_passive, af, flen, fv_linear_extrap_threshold,
            maximum_pennation_angle, activation_time_constant, deactivation_time_constant,
            minimum_activation,
        ],
    })
}

/// The muscle-model parameters of a typed `Schutte1993Muscle_Deprecated`, as written in the file
/// (absent curves stay `None`: the muscle model knows OpenSim's defaults and the exponential
/// passive curve, behaviour 63). Not a property: the initial fibre-length state, 0 as in OpenSim.
pub fn schutte_parameters(m: &OsimSchutte) -> Schutte1993Parameters {
    same_named_fields!(Schutte1993Parameters {
        m.muscle => [
            max_isometric_force, optimal_fiber_length, tendon_slack_length,
            pennation_angle_at_optimal, max_contraction_velocity, ignore_tendon_compliance,
            ignore_activation_dynamics,
        ],
        m => [time_scale, activation1, activation2, damping, default_activation],
    } with {
        tendon_force_length_curve: m.tendon_force_length_curve.clone(),
        active_force_length_curve: m.active_force_length_curve.clone(),
        passive_force_length_curve: m.passive_force_length_curve.clone(),
        default_fiber_length: 0.0,
    })
}

/// The muscle-model parameters of a typed `Delp1990Muscle_Deprecated`, as written in the file
/// (absent curves stay `None`: the muscle model holds OpenSim's default tables).
pub fn delp_parameters(m: &OsimDelp) -> Delp1990Parameters {
    same_named_fields!(Delp1990Parameters {
        m.muscle => [
            max_isometric_force, optimal_fiber_length, tendon_slack_length,
            pennation_angle_at_optimal, max_contraction_velocity, ignore_tendon_compliance,
            ignore_activation_dynamics,
        ],
        m => [time_scale, activation1, activation2, mass],
    } with {
        tendon_force_length_curve: m.tendon_force_length_curve.clone(),
        active_force_length_curve: m.active_force_length_curve.clone(),
        passive_force_length_curve: m.passive_force_length_curve.clone(),
        force_velocity_curve: m.force_velocity_curve.clone(),
    })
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
    pub model: MuscleModel,
    /// Auxiliary-state slot of its activation (none when `ignore_activation_dynamics`).
    pub activation_state: Option<usize>,
    /// Auxiliary-state slot of its fibre length (none with a rigid tendon).
    pub fiber_length_state: Option<usize>,
    /// Auxiliary-state slot of its fibre velocity (Delp1990Muscle_Deprecated only).
    pub fiber_velocity_state: Option<usize>,
}

impl MuscleForce {
    /// Whether its tendon is rigid (no fibre-length state).
    pub fn is_rigid(&self) -> bool {
        self.model.is_rigid()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// OpenSim's Millard defaults are written in two crates that do not depend on each other:
    /// the reader's (`handsim_osim`, applied to absent properties) and the muscle model's
    /// (`handsim_muscle`). They must be the same numbers, field by field.
    #[test]
    fn reader_and_muscle_model_hold_the_same_millard_defaults() {
        assert_eq!(
            millard_parameters(&OsimMillard::default()),
            Millard2012Parameters::default()
        );
    }

    /// The same for Thelen2003Muscle (OpenSim 4.6's class defaults, not arm26's 2.x values).
    #[test]
    fn reader_and_muscle_model_hold_the_same_thelen_defaults() {
        assert_eq!(
            thelen_parameters(&OsimThelen::default()),
            Thelen2003Parameters::default()
        );
    }

    /// The same for Schutte1993Muscle_Deprecated (curves: both `None`, i.e. OpenSim's defaults).
    #[test]
    fn reader_and_muscle_model_hold_the_same_schutte_defaults() {
        assert_eq!(
            schutte_parameters(&OsimSchutte::default()),
            Schutte1993Parameters::default()
        );
    }

    /// The same for Delp1990Muscle_Deprecated.
    #[test]
    fn reader_and_muscle_model_hold_the_same_delp_defaults() {
        assert_eq!(
            delp_parameters(&OsimDelp::default()),
            Delp1990Parameters::default()
        );
    }

    /// End to end: a Millard muscle with no properties at all reads as the muscle model's
    /// defaults (so a literal default written into the reader would be caught too).
    #[test]
    fn a_bare_millard_muscle_reads_as_the_muscle_model_defaults() {
        let text = r#"<OpenSimDocument Version="40000"><Model name="bare">
  <ForceSet><objects><Millard2012EquilibriumMuscle name="m">
    <GeometryPath><PathPointSet><objects>
      <PathPoint name="o"><socket_parent_frame>/ground</socket_parent_frame><location>0 0 0</location></PathPoint>
      <PathPoint name="i"><socket_parent_frame>/ground</socket_parent_frame><location>0 0.3 0</location></PathPoint>
    </objects></PathPointSet></GeometryPath>
  </Millard2012EquilibriumMuscle></objects></ForceSet>
</Model></OpenSimDocument>"#;
        let report =
            handsim_osim::read_str(text, "bare.osim", &handsim_osim::ReadOptions::default())
                .expect("a bare Millard muscle reads");
        let handsim_osim::ForceKind::Millard2012(m) = &report.model.forces[0].kind else {
            panic!("expected a Millard muscle");
        };
        assert_eq!(millard_parameters(m), Millard2012Parameters::default());
    }
}
