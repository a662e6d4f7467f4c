//! Forces of the `ForceSet`: muscles, passive elements, actuators and contact forces.

use handsim_functions::Function;
use serde::Serialize;

use crate::frame_ref::{FrameRef, Vec3};
use crate::muscle::{Delp1990Muscle, Millard2012Muscle, Schutte1993Muscle, Thelen2003Muscle};
use crate::path::GeometryPath;

/// A force element, with the properties common to all types.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Force {
    /// Unique name within the `ForceSet`.
    pub name: String,
    /// `appliesForce` (default true; 3.x `isDisabled` inverted).
    pub applies_force: bool,
    /// The type-specific data.
    pub kind: ForceKind,
}

/// The force types the reader knows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ForceKind {
    /// `Millard2012EquilibriumMuscle`.
    Millard2012(Box<Millard2012Muscle>),
    /// `Thelen2003Muscle`.
    Thelen2003(Box<Thelen2003Muscle>),
    /// `Schutte1993Muscle_Deprecated` (also `Schutte1993Muscle` of files before 4.0).
    Schutte1993(Box<Schutte1993Muscle>),
    /// `Delp1990Muscle_Deprecated` (also `Delp1990Muscle` of files before 4.0).
    Delp1990(Box<Delp1990Muscle>),
    /// `CoordinateLimitForce`.
    CoordinateLimit(CoordinateLimitForce),
    /// `FunctionBasedBushingForce`.
    FunctionBasedBushing(Box<FunctionBasedBushingForce>),
    /// `ExpressionBasedCoordinateForce`.
    ExpressionBasedCoordinate(ExpressionBasedCoordinateForce),
    /// `CoordinateActuator`.
    CoordinateActuator(CoordinateActuator),
    /// `PointActuator`.
    PointActuator(PointActuator),
    /// `TorqueActuator`.
    TorqueActuator(TorqueActuator),
    /// `Ligament`.
    Ligament(Box<Ligament>),
    /// `PathActuator`.
    PathActuator(Box<PathActuator>),
    /// `HuntCrossleyForce`.
    HuntCrossley(ContactForce),
    /// `ElasticFoundationForce`.
    ElasticFoundation(ContactForce),
}

impl ForceKind {
    /// The OpenSim type name.
    pub fn type_name(&self) -> &'static str {
        match self {
            ForceKind::Millard2012(_) => "Millard2012EquilibriumMuscle",
            ForceKind::Thelen2003(_) => "Thelen2003Muscle",
            ForceKind::Schutte1993(_) => "Schutte1993Muscle_Deprecated",
            ForceKind::Delp1990(_) => "Delp1990Muscle_Deprecated",
            ForceKind::CoordinateLimit(_) => "CoordinateLimitForce",
            ForceKind::FunctionBasedBushing(_) => "FunctionBasedBushingForce",
            ForceKind::ExpressionBasedCoordinate(_) => "ExpressionBasedCoordinateForce",
            ForceKind::CoordinateActuator(_) => "CoordinateActuator",
            ForceKind::PointActuator(_) => "PointActuator",
            ForceKind::TorqueActuator(_) => "TorqueActuator",
            ForceKind::Ligament(_) => "Ligament",
            ForceKind::PathActuator(_) => "PathActuator",
            ForceKind::HuntCrossley(_) => "HuntCrossleyForce",
            ForceKind::ElasticFoundation(_) => "ElasticFoundationForce",
        }
    }
}

impl Force {
    /// The force's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The OpenSim type name.
    pub fn type_name(&self) -> &'static str {
        self.kind.type_name()
    }

    /// Whether this is a muscle (Millard2012, Thelen2003, Schutte1993 or Delp1990).
    pub fn is_muscle(&self) -> bool {
        matches!(
            self.kind,
            ForceKind::Millard2012(_)
                | ForceKind::Thelen2003(_)
                | ForceKind::Schutte1993(_)
                | ForceKind::Delp1990(_)
        )
    }

    /// Whether this is an actuator (has a control): muscles and the actuator types.
    pub fn is_actuator(&self) -> bool {
        matches!(
            self.kind,
            ForceKind::Millard2012(_)
                | ForceKind::Thelen2003(_)
                | ForceKind::Schutte1993(_)
                | ForceKind::Delp1990(_)
                | ForceKind::CoordinateActuator(_)
                | ForceKind::PointActuator(_)
                | ForceKind::TorqueActuator(_)
                | ForceKind::PathActuator(_)
        )
    }

    /// The muscle's generic properties, if this is a muscle.
    pub fn muscle(&self) -> Option<&crate::muscle::MuscleCommon> {
        match &self.kind {
            ForceKind::Millard2012(m) => Some(&m.muscle),
            ForceKind::Thelen2003(m) => Some(&m.muscle),
            ForceKind::Schutte1993(m) => Some(&m.muscle),
            ForceKind::Delp1990(m) => Some(&m.muscle),
            _ => None,
        }
    }

    /// The geometry path, for muscles, ligaments and path actuators.
    pub fn path(&self) -> Option<&GeometryPath> {
        match &self.kind {
            ForceKind::Ligament(l) => Some(&l.path),
            ForceKind::PathActuator(a) => Some(&a.path),
            _ => self.muscle().map(|m| &m.path),
        }
    }
}

/// `CoordinateLimitForce`: a smooth one-sided spring-damper beyond each coordinate limit.
/// Limits/stiffnesses are in degrees (per degree) only for *Rotational* coordinates.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoordinateLimitForce {
    /// Index into [`crate::Model::coordinates`] (`coordinate`, by name).
    pub coordinate: usize,
    /// `upper_stiffness`, default 1.
    pub upper_stiffness: f64,
    /// `upper_limit`, default 0.
    pub upper_limit: f64,
    /// `lower_stiffness`, default 1.
    pub lower_stiffness: f64,
    /// `lower_limit`, default 0.
    pub lower_limit: f64,
    /// `damping`, default 0.001.
    pub damping: f64,
    /// `transition`, default 0.1.
    pub transition: f64,
    /// `compute_dissipation_energy`, default false.
    pub compute_dissipation_energy: bool,
}

/// `FunctionBasedBushingForce` between `frame1` (F) and `frame2` (M).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FunctionBasedBushingForce {
    /// `socket_frame1`.
    pub frame1: FrameRef,
    /// `socket_frame2`.
    pub frame2: FrameRef,
    /// Indices into [`crate::Model::offset_frames`] of the force's own `frames`.
    pub frames: Vec<usize>,
    /// Moment/force functions of the deflection, in this order: `m_x_theta_x_function`,
    /// `m_y_theta_y_function`, `m_z_theta_z_function` (N·m of rad), `f_x_delta_x_function`,
    /// `f_y_delta_y_function`, `f_z_delta_z_function` (N of m). Default Constant(0).
    pub functions: [Function; 6],
    /// `rotational_damping`, N·m·s/rad per axis (default 0).
    pub rotational_damping: Vec3,
    /// `translational_damping`, N·s/m per axis (default 0).
    pub translational_damping: Vec3,
}

/// `ExpressionBasedCoordinateForce`: generalized force = expression(q, qdot).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExpressionBasedCoordinateForce {
    /// Index into [`crate::Model::coordinates`].
    pub coordinate: usize,
    /// `expression` with all whitespace removed, as OpenSim keeps it (default `0.0`); Lepton
    /// syntax with variables `q` (rad or m) and `qdot`.
    pub expression: String,
}

/// Control bounds and gain shared by the actuators.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ActuatorCommon {
    /// `optimal_force`, default 1: force = control × optimal_force.
    pub optimal_force: f64,
    /// `min_control`, default −∞ (not applied in forward dynamics).
    pub min_control: f64,
    /// `max_control`, default +∞.
    pub max_control: f64,
}

/// `CoordinateActuator`: generalized force `control·optimal_force` on a coordinate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoordinateActuator {
    /// Control gain and bounds.
    pub actuator: ActuatorCommon,
    /// Index into [`crate::Model::coordinates`].
    pub coordinate: usize,
}

/// `PointActuator`: force `control·optimal_force` along a unit direction at a point of a body.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointActuator {
    /// Control gain and bounds.
    pub actuator: ActuatorCommon,
    /// Index into [`crate::Model::bodies`] (`body`, by name; cannot be ground).
    pub body: usize,
    /// `point`, m (default 0): in the body frame unless `point_is_global`.
    pub point: Vec3,
    /// `point_is_global`, default false.
    pub point_is_global: bool,
    /// `direction` (normalized when applied), default (1, 0, 0).
    pub direction: Vec3,
    /// `force_is_global`, default false.
    pub force_is_global: bool,
}

/// `TorqueActuator`: torque `control·optimal_force` about `axis` on body B, opposite on A.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TorqueActuator {
    /// Control gain and bounds.
    pub actuator: ActuatorCommon,
    /// `bodyA` (name or path; may be ground).
    pub body_a: FrameRef,
    /// `bodyB`.
    pub body_b: FrameRef,
    /// `axis`, default (0, 0, 1).
    pub axis: Vec3,
    /// `torque_is_global`, default true.
    pub torque_is_global: bool,
}

/// `Ligament`: tension = `pcsa_force · force_length_curve(L / resting_length)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ligament {
    /// The path.
    pub path: GeometryPath,
    /// `resting_length`, m (default 0).
    pub resting_length: f64,
    /// `pcsa_force`, N (default 0).
    pub pcsa_force: f64,
    /// `force_length_curve` (normalized length → normalized force).
    pub force_length_curve: Function,
}

/// `PathActuator`: a tension `T = control·optimal_force` (N) along its path, which pulls the
/// path's points toward each other; its generalized force on coordinate `q` is `T·r(q)` with the
/// moment arm `r = −∂L/∂q` (m per rad, or dimensionless for a translational `q`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathActuator {
    /// Control gain and bounds (`optimal_force` default 1, controls default −∞/+∞).
    pub actuator: ActuatorCommon,
    /// The path (`<GeometryPath name="path">` in 4.5+, unnamed or `geometrypath` before).
    pub path: GeometryPath,
}

/// `HuntCrossleyForce` or `ElasticFoundationForce`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactForce {
    /// `transition_velocity`, m/s, default 0.01.
    pub transition_velocity: f64,
    /// `contact_parameters` blocks, in order.
    pub parameters: Vec<ContactParameters>,
}

/// One `ContactParameters` block of a contact force.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactParameters {
    /// Indices into [`crate::Model::contact_geometry`] (`geometry` names).
    pub geometry: Vec<usize>,
    /// `stiffness` (Young's modulus for Hunt–Crossley, Pa; stiffness per area for elastic
    /// foundation), default 0.
    pub stiffness: f64,
    /// `dissipation`, s/m, default 0.
    pub dissipation: f64,
    /// `static_friction`, default 0.
    pub static_friction: f64,
    /// `dynamic_friction`, default 0.
    pub dynamic_friction: f64,
    /// `viscous_friction`, default 0.
    pub viscous_friction: f64,
}
