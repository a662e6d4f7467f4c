//! Millard2012EquilibriumMuscle, Thelen2003Muscle, Schutte1993Muscle_Deprecated and
//! Delp1990Muscle_Deprecated properties, curves included.
//!
//! Every property is written explicitly (values as the typed model holds them, which are the
//! file's values or OpenSim's defaults), so no reader default decides anything. The optional
//! curve properties are written only when set, keeping OpenSim's "all unset ⇒ derived" rule.

use crate::model::Model;
use crate::muscle::{
    Delp1990Muscle, Millard2012Muscle, MuscleCommon, Schutte1993Muscle, Thelen2003Muscle,
};

use super::function::function_prop;
use super::paths::write_geometry_path;
use super::xml_out::XmlOut;

/// PathActuator + Muscle properties shared by both muscle types.
fn write_common(out: &mut XmlOut, m: &Model, c: &MuscleCommon) {
    out.num("min_control", c.min_control);
    out.num("max_control", c.max_control);
    write_geometry_path(out, m, &c.path);
    out.num("optimal_force", c.optimal_force);
    out.num("max_isometric_force", c.max_isometric_force);
    out.num("optimal_fiber_length", c.optimal_fiber_length);
    out.num("tendon_slack_length", c.tendon_slack_length);
    out.num("pennation_angle_at_optimal", c.pennation_angle_at_optimal);
    out.num("max_contraction_velocity", c.max_contraction_velocity);
    out.bool("ignore_tendon_compliance", c.ignore_tendon_compliance);
    out.bool("ignore_activation_dynamics", c.ignore_activation_dynamics);
}

fn opt(out: &mut XmlOut, tag: &str, v: Option<f64>) {
    if let Some(v) = v {
        out.num(tag, v);
    }
}

/// The body of a `Millard2012EquilibriumMuscle` element.
pub(super) fn write_millard(out: &mut XmlOut, m: &Model, mu: &Millard2012Muscle) {
    write_common(out, m, &mu.muscle);
    out.num("fiber_damping", mu.fiber_damping);
    out.num("default_activation", mu.default_activation);
    out.num("default_fiber_length", mu.default_fiber_length);
    out.num("activation_time_constant", mu.activation_time_constant);
    out.num("deactivation_time_constant", mu.deactivation_time_constant);
    out.num("minimum_activation", mu.minimum_activation);
    out.num("maximum_pennation_angle", mu.maximum_pennation_angle);
    let a = &mu.active_force_length_curve;
    out.open("ActiveForceLengthCurve", Some("ActiveForceLengthCurve"));
    out.num(
        "min_norm_active_fiber_length",
        a.min_norm_active_fiber_length,
    );
    out.num(
        "transition_norm_fiber_length",
        a.transition_norm_fiber_length,
    );
    out.num(
        "max_norm_active_fiber_length",
        a.max_norm_active_fiber_length,
    );
    out.num("shallow_ascending_slope", a.shallow_ascending_slope);
    out.num("minimum_value", a.minimum_value);
    out.close("ActiveForceLengthCurve");
    let v = &mu.force_velocity_curve;
    out.open("ForceVelocityCurve", Some("ForceVelocityCurve"));
    out.num("concentric_slope_at_vmax", v.concentric_slope_at_vmax);
    out.num("concentric_slope_near_vmax", v.concentric_slope_near_vmax);
    out.num("isometric_slope", v.isometric_slope);
    out.num("eccentric_slope_at_vmax", v.eccentric_slope_at_vmax);
    out.num("eccentric_slope_near_vmax", v.eccentric_slope_near_vmax);
    out.num(
        "max_eccentric_velocity_force_multiplier",
        v.max_eccentric_velocity_force_multiplier,
    );
    out.num("concentric_curviness", v.concentric_curviness);
    out.num("eccentric_curviness", v.eccentric_curviness);
    out.close("ForceVelocityCurve");
    let p = &mu.fiber_force_length_curve;
    out.open("FiberForceLengthCurve", Some("FiberForceLengthCurve"));
    out.num("strain_at_zero_force", p.strain_at_zero_force);
    out.num("strain_at_one_norm_force", p.strain_at_one_norm_force);
    opt(out, "stiffness_at_low_force", p.stiffness_at_low_force);
    opt(
        out,
        "stiffness_at_one_norm_force",
        p.stiffness_at_one_norm_force,
    );
    opt(out, "curviness", p.curviness);
    out.close("FiberForceLengthCurve");
    let t = &mu.tendon_force_length_curve;
    out.open("TendonForceLengthCurve", Some("TendonForceLengthCurve"));
    out.num("strain_at_one_norm_force", t.strain_at_one_norm_force);
    opt(
        out,
        "stiffness_at_one_norm_force",
        t.stiffness_at_one_norm_force,
    );
    opt(out, "norm_force_at_toe_end", t.norm_force_at_toe_end);
    opt(out, "curviness", t.curviness);
    out.close("TendonForceLengthCurve");
}

/// The body of a `Thelen2003Muscle` element.
pub(super) fn write_thelen(out: &mut XmlOut, m: &Model, mu: &Thelen2003Muscle) {
    write_common(out, m, &mu.muscle);
    out.num("default_activation", mu.default_activation);
    out.num("default_fiber_length", mu.default_fiber_length);
    out.num("activation_time_constant", mu.activation_time_constant);
    out.num("deactivation_time_constant", mu.deactivation_time_constant);
    out.num("minimum_activation", mu.minimum_activation);
    out.num("maximum_pennation_angle", mu.maximum_pennation_angle);
    out.num("FmaxTendonStrain", mu.fmax_tendon_strain);
    out.num("FmaxMuscleStrain", mu.fmax_muscle_strain);
    out.num("KshapeActive", mu.kshape_active);
    out.num("KshapePassive", mu.kshape_passive);
    out.num("Af", mu.af);
    out.num("Flen", mu.flen);
    out.num("fv_linear_extrap_threshold", mu.fv_linear_extrap_threshold);
}

/// The body of a `Schutte1993Muscle_Deprecated` element. Only the curves the file stated are
/// written: an absent passive curve means OpenSim's exponential (behaviour 63), so writing the
/// default spline would change the muscle.
pub(super) fn write_schutte(out: &mut XmlOut, m: &Model, mu: &Schutte1993Muscle) {
    write_common(out, m, &mu.muscle);
    out.num("time_scale", mu.time_scale);
    out.num("activation1", mu.activation1);
    out.num("activation2", mu.activation2);
    out.num("damping", mu.damping);
    for (prop, curve) in [
        ("tendon_force_length_curve", &mu.tendon_force_length_curve),
        ("active_force_length_curve", &mu.active_force_length_curve),
        ("passive_force_length_curve", &mu.passive_force_length_curve),
    ] {
        if let Some(f) = curve {
            function_prop(out, prop, f);
        }
    }
}

/// The body of a `Delp1990Muscle_Deprecated` element: the stated curves in the wrapper form, the
/// only one OpenSim reads for this class.
pub(super) fn write_delp(out: &mut XmlOut, m: &Model, mu: &Delp1990Muscle) {
    write_common(out, m, &mu.muscle);
    out.num("time_scale", mu.time_scale);
    out.num("activation1", mu.activation1);
    out.num("activation2", mu.activation2);
    out.num("mass", mu.mass);
    for (prop, curve) in [
        ("tendon_force_length_curve", &mu.tendon_force_length_curve),
        ("active_force_length_curve", &mu.active_force_length_curve),
        ("passive_force_length_curve", &mu.passive_force_length_curve),
        ("force_velocity_curve", &mu.force_velocity_curve),
    ] {
        if let Some(f) = curve {
            function_prop(out, prop, f);
        }
    }
}
