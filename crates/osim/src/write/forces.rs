//! The `ForceSet`: muscles, passive forces, actuators and contact forces.

use crate::force::{ActuatorCommon, ForceKind};
use crate::frame_ref::FrameRef;
use crate::model::Model;

use super::contact::write_contact_force;
use super::frames::{frame_path, write_owned_frames};
use super::function::function_prop;
use super::muscles::{write_delp, write_millard, write_schutte, write_thelen};
use super::paths::write_geometry_path;
use super::xml_out::XmlOut;

const BUSHING_FUNCTIONS: [&str; 6] = [
    "m_x_theta_x_function",
    "m_y_theta_y_function",
    "m_z_theta_z_function",
    "f_x_delta_x_function",
    "f_y_delta_y_function",
    "f_z_delta_z_function",
];

/// The `ForceSet`.
pub(super) fn write_forces(out: &mut XmlOut, m: &Model) {
    out.open_set("ForceSet", Some("forceset"));
    for f in &m.forces {
        let tag = f.type_name();
        let path = format!("/forceset/{}", f.name);
        out.open(tag, Some(&f.name));
        out.bool("appliesForce", f.applies_force);
        let coordinate = |i: usize| m.coordinates.get(i).map_or("", |c| c.name.as_str());
        match &f.kind {
            ForceKind::Millard2012(mu) => write_millard(out, m, mu),
            ForceKind::Thelen2003(mu) => write_thelen(out, m, mu),
            ForceKind::Schutte1993(mu) => write_schutte(out, m, mu),
            ForceKind::Delp1990(mu) => write_delp(out, m, mu),
            ForceKind::CoordinateLimit(c) => {
                out.text("coordinate", coordinate(c.coordinate));
                out.num("upper_stiffness", c.upper_stiffness);
                out.num("upper_limit", c.upper_limit);
                out.num("lower_stiffness", c.lower_stiffness);
                out.num("lower_limit", c.lower_limit);
                out.num("damping", c.damping);
                out.num("transition", c.transition);
                out.bool("compute_dissipation_energy", c.compute_dissipation_energy);
            }
            ForceKind::FunctionBasedBushing(b) => {
                out.text("socket_frame1", &frame_path(m, b.frame1));
                out.text("socket_frame2", &frame_path(m, b.frame2));
                write_owned_frames(out, m, &path, &b.frames);
                for (prop, func) in BUSHING_FUNCTIONS.iter().zip(&b.functions) {
                    function_prop(out, prop, func);
                }
                out.vec3("rotational_damping", &b.rotational_damping);
                out.vec3("translational_damping", &b.translational_damping);
            }
            ForceKind::ExpressionBasedCoordinate(e) => {
                out.text("coordinate", coordinate(e.coordinate));
                out.text("expression", &e.expression);
            }
            ForceKind::CoordinateActuator(a) => {
                write_actuator(out, &a.actuator);
                out.text("coordinate", coordinate(a.coordinate));
            }
            ForceKind::PointActuator(a) => {
                write_actuator(out, &a.actuator);
                out.text("body", m.frame_name(FrameRef::Body(a.body)));
                out.vec3("point", &a.point);
                out.bool("point_is_global", a.point_is_global);
                out.vec3("direction", &a.direction);
                out.bool("force_is_global", a.force_is_global);
            }
            ForceKind::TorqueActuator(a) => {
                write_actuator(out, &a.actuator);
                out.text("bodyA", &body_reference(m, a.body_a));
                out.text("bodyB", &body_reference(m, a.body_b));
                out.vec3("axis", &a.axis);
                out.bool("torque_is_global", a.torque_is_global);
            }
            ForceKind::Ligament(l) => {
                write_geometry_path(out, m, &l.path);
                out.num("resting_length", l.resting_length);
                out.num("pcsa_force", l.pcsa_force);
                function_prop(out, "force_length_curve", &l.force_length_curve);
            }
            ForceKind::PathActuator(a) => {
                write_actuator(out, &a.actuator);
                write_geometry_path(out, m, &a.path);
            }
            ForceKind::HuntCrossley(c) => write_contact_force(out, m, "HuntCrossleyForce", c),
            ForceKind::ElasticFoundation(c) => {
                write_contact_force(out, m, "ElasticFoundationForce", c)
            }
        }
        if !matches!(f.kind, ForceKind::FunctionBasedBushing(_)) {
            // Frames another force type owns (none in OpenSim's own files).
            write_owned_frames(out, m, &path, &[]);
        }
        out.close(tag);
    }
    out.close_set("ForceSet");
}

/// `optimal_force`, `min_control`, `max_control` (infinite bounds as `Inf`/`-Inf`).
fn write_actuator(out: &mut XmlOut, a: &ActuatorCommon) {
    out.num("optimal_force", a.optimal_force);
    out.num("min_control", a.min_control);
    out.num("max_control", a.max_control);
}

/// A TorqueActuator body: a body's name, ground's name, or an offset frame's path.
fn body_reference(m: &Model, frame: FrameRef) -> String {
    match frame {
        FrameRef::Offset(_) => m.frame_path(frame),
        other => m.frame_name(other).to_string(),
    }
}
