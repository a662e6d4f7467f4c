//! Pass 2c: the `ForceSet` (muscles and their paths, passive forces, actuators, contact forces).

use handsim_functions::Function;

use super::component_path::{join_path, Comp};
use super::function::{function_prop, named_function_prop};
use super::reader::{list_names, set_objects, Reader};
use crate::error::ErrorKind;
use crate::model::*;
use crate::node::{Node, Res};

const FORCE_TYPES: &str = "Millard2012EquilibriumMuscle, Thelen2003Muscle, Schutte1993Muscle_Deprecated, Delp1990Muscle_Deprecated, CoordinateLimitForce, \
FunctionBasedBushingForce, ExpressionBasedCoordinateForce, CoordinateActuator, PointActuator, TorqueActuator, \
Ligament, PathActuator, HuntCrossleyForce, ElasticFoundationForce";

const MILLARD_KNOWN: &[&str] = &[
    "GeometryPath",
    "ActiveForceLengthCurve",
    "ForceVelocityCurve",
    "FiberForceLengthCurve",
    "TendonForceLengthCurve",
];
const SCHUTTE_KNOWN: &[&str] = &["GeometryPath"];
const THELEN_KNOWN: &[&str] = &[
    "GeometryPath",
    "FmaxTendonStrain",
    "FmaxMuscleStrain",
    "KshapeActive",
    "KshapePassive",
    "Af",
    "Flen",
];

impl<'a> Reader<'a> {
    pub(super) fn read_forces(&mut self, model: &Node<'a>) -> Res<()> {
        for f in set_objects(model, "ForceSet") {
            let known = matches!(
                f.tag(),
                "Millard2012EquilibriumMuscle"
                    | "Thelen2003Muscle"
                    | "Schutte1993Muscle_Deprecated"
                    | "Delp1990Muscle_Deprecated"
                    | "CoordinateLimitForce"
                    | "FunctionBasedBushingForce"
                    | "ExpressionBasedCoordinateForce"
                    | "CoordinateActuator"
                    | "PointActuator"
                    | "TorqueActuator"
                    | "Ligament"
                    | "PathActuator"
                    | "HuntCrossleyForce"
                    | "ElasticFoundationForce"
            );
            if !known {
                self.unsupported(&f, FORCE_TYPES);
                continue;
            }
            let name = self.comp_name(&f)?;
            let path = format!("/forceset/{name}");
            let index = self.m.forces.len();
            self.register(&f, &path, Comp::Force(index))?;
            let kind = self.read_force_kind(&f, &name, &path)?;
            let force = Force {
                name,
                applies_force: f.bool_or("appliesForce", true)?,
                kind,
            };
            self.m.forces.push(force);
        }
        Ok(())
    }

    fn read_force_kind(&mut self, f: &Node<'a>, name: &str, path: &str) -> Res<ForceKind> {
        Ok(match f.tag() {
            "Millard2012EquilibriumMuscle" => {
                let d = Millard2012Muscle::default();
                let muscle = self.read_muscle_common(f, path)?;
                let minimum_activation = f.f64_or("minimum_activation", d.minimum_activation)?;
                if muscle.min_control < minimum_activation {
                    return Err(f.err(
                        ErrorKind::InvalidValue,
                        format!(
                            "min_control {} is below minimum_activation {minimum_activation}; OpenSim 4.6 \
                             rejects this Millard2012EquilibriumMuscle (set min_control ≥ minimum_activation)",
                            muscle.min_control
                        ),
                    ));
                }
                let m = Millard2012Muscle {
                    muscle,
                    fiber_damping: f.f64_or("fiber_damping", d.fiber_damping)?,
                    default_activation: f.f64_or("default_activation", d.default_activation)?,
                    // Behaviour 8: the class default is 0.1 m whatever optimal_fiber_length is.
                    default_fiber_length: f
                        .f64_or("default_fiber_length", d.default_fiber_length)?,
                    activation_time_constant: f
                        .f64_or("activation_time_constant", d.activation_time_constant)?,
                    deactivation_time_constant: f
                        .f64_or("deactivation_time_constant", d.deactivation_time_constant)?,
                    minimum_activation,
                    maximum_pennation_angle: f
                        .f64_or("maximum_pennation_angle", d.maximum_pennation_angle)?,
                    active_force_length_curve: self.read_afl(f)?,
                    force_velocity_curve: self.read_fv(f)?,
                    fiber_force_length_curve: self.read_fpe(f)?,
                    tendon_force_length_curve: self.read_fse(f)?,
                };
                self.check_children(f, MILLARD_KNOWN, "Millard2012EquilibriumMuscle");
                ForceKind::Millard2012(Box::new(m))
            }
            "Thelen2003Muscle" => {
                let d = Thelen2003Muscle::default();
                let muscle = self.read_muscle_common(f, path)?;
                let m = Thelen2003Muscle {
                    muscle,
                    default_activation: f.f64_or("default_activation", d.default_activation)?,
                    default_fiber_length: f
                        .f64_or("default_fiber_length", d.default_fiber_length)?,
                    activation_time_constant: f
                        .f64_or("activation_time_constant", d.activation_time_constant)?,
                    deactivation_time_constant: f
                        .f64_or("deactivation_time_constant", d.deactivation_time_constant)?,
                    minimum_activation: f.f64_or("minimum_activation", d.minimum_activation)?,
                    maximum_pennation_angle: f
                        .f64_or("maximum_pennation_angle", d.maximum_pennation_angle)?,
                    fmax_tendon_strain: f.f64_or("FmaxTendonStrain", d.fmax_tendon_strain)?,
                    fmax_muscle_strain: f.f64_or("FmaxMuscleStrain", d.fmax_muscle_strain)?,
                    kshape_active: f.f64_or("KshapeActive", d.kshape_active)?,
                    kshape_passive: f.f64_or("KshapePassive", d.kshape_passive)?,
                    af: f.f64_or("Af", d.af)?,
                    flen: f.f64_or("Flen", d.flen)?,
                    fv_linear_extrap_threshold: f
                        .f64_or("fv_linear_extrap_threshold", d.fv_linear_extrap_threshold)?,
                };
                self.check_children(f, THELEN_KNOWN, "Thelen2003Muscle");
                ForceKind::Thelen2003(Box::new(m))
            }
            "Schutte1993Muscle_Deprecated" => {
                let d = Schutte1993Muscle::default();
                let mut muscle = self.read_muscle_common(f, path)?;
                // Muscle's own default (0), not the minimum activation of the newer muscles
                muscle.min_control = f.f64_or("min_control", d.muscle.min_control)?;
                let m = Schutte1993Muscle {
                    muscle,
                    time_scale: f.f64_or("time_scale", d.time_scale)?,
                    activation1: f.f64_or("activation1", d.activation1)?,
                    activation2: f.f64_or("activation2", d.activation2)?,
                    damping: f.f64_or("damping", d.damping)?,
                    tendon_force_length_curve: named_function_prop(f, "tendon_force_length_curve")?,
                    active_force_length_curve: named_function_prop(f, "active_force_length_curve")?,
                    passive_force_length_curve: named_function_prop(
                        f,
                        "passive_force_length_curve",
                    )?,
                    default_activation: d.default_activation,
                };
                self.check_children(f, SCHUTTE_KNOWN, "Schutte1993Muscle_Deprecated");
                ForceKind::Schutte1993(Box::new(m))
            }
            "Delp1990Muscle_Deprecated" => {
                let d = Delp1990Muscle::default();
                let mut muscle = self.read_muscle_common(f, path)?;
                muscle.min_control = f.f64_or("min_control", d.muscle.min_control)?;
                // old-style properties: OpenSim reads a curve only in its wrapper element
                let curve = |prop: &str| -> Res<Option<Function>> {
                    if f.child(prop).is_some() {
                        function_prop(f, prop)
                    } else {
                        Ok(None)
                    }
                };
                let m = Delp1990Muscle {
                    muscle,
                    time_scale: f.f64_or("time_scale", d.time_scale)?,
                    activation1: f.f64_or("activation1", d.activation1)?,
                    activation2: f.f64_or("activation2", d.activation2)?,
                    mass: f.f64_or("mass", d.mass)?,
                    tendon_force_length_curve: curve("tendon_force_length_curve")?,
                    active_force_length_curve: curve("active_force_length_curve")?,
                    passive_force_length_curve: curve("passive_force_length_curve")?,
                    force_velocity_curve: curve("force_velocity_curve")?,
                    default_activation: d.default_activation,
                };
                self.check_children(f, SCHUTTE_KNOWN, "Delp1990Muscle_Deprecated");
                ForceKind::Delp1990(Box::new(m))
            }
            "CoordinateLimitForce" => {
                let c = CoordinateLimitForce {
                    coordinate: self.coordinate_prop(f, "coordinate")?,
                    upper_stiffness: f.f64_or("upper_stiffness", 1.0)?,
                    upper_limit: f.f64_or("upper_limit", 0.0)?,
                    lower_stiffness: f.f64_or("lower_stiffness", 1.0)?,
                    lower_limit: f.f64_or("lower_limit", 0.0)?,
                    damping: f.f64_or("damping", 0.001)?,
                    transition: f.f64_or("transition", 0.1)?,
                    compute_dissipation_energy: f.bool_or("compute_dissipation_energy", false)?,
                };
                self.check_children(f, &[], "CoordinateLimitForce");
                ForceKind::CoordinateLimit(c)
            }
            "FunctionBasedBushingForce" => {
                let mut functions: Vec<Function> = Vec::with_capacity(6);
                for prop in [
                    "m_x_theta_x_function",
                    "m_y_theta_y_function",
                    "m_z_theta_z_function",
                    "f_x_delta_x_function",
                    "f_y_delta_y_function",
                    "f_z_delta_z_function",
                ] {
                    functions.push(function_prop(f, prop)?.unwrap_or(Function::Constant(0.0)));
                }
                let functions: [Function; 6] = functions.try_into().map_err(|_| {
                    f.err(
                        ErrorKind::InvalidValue,
                        "internal: expected 6 bushing functions",
                    )
                })?;
                let b = FunctionBasedBushingForce {
                    frame1: self.frame_socket(f, path, "socket_frame1")?,
                    frame2: self.frame_socket(f, path, "socket_frame2")?,
                    frames: self.owned_frames(f, path),
                    functions,
                    rotational_damping: f.vec_or("rotational_damping", [0.0; 3])?,
                    translational_damping: f.vec_or("translational_damping", [0.0; 3])?,
                };
                self.check_children(f, &[], "FunctionBasedBushingForce");
                ForceKind::FunctionBasedBushing(Box::new(b))
            }
            "ExpressionBasedCoordinateForce" => {
                let e = ExpressionBasedCoordinateForce {
                    coordinate: self.coordinate_prop(f, "coordinate")?,
                    // OpenSim removes all whitespace from the expression when it reads it.
                    expression: f
                        .str_prop("expression")
                        .map_or("0.0".to_string(), |e| e.split_whitespace().collect()),
                };
                self.check_children(f, &[], "ExpressionBasedCoordinateForce");
                ForceKind::ExpressionBasedCoordinate(e)
            }
            "CoordinateActuator" => {
                let a = CoordinateActuator {
                    actuator: self.actuator_common(f)?,
                    coordinate: self.coordinate_prop(f, "coordinate")?,
                };
                self.check_children(f, &[], "CoordinateActuator");
                ForceKind::CoordinateActuator(a)
            }
            "PointActuator" => {
                let body = match f.child("body").filter(|b| !b.text().is_empty()) {
                    None => {
                        return Err(f.err(ErrorKind::MissingProperty, "<body> is missing; it must name a body"))
                    }
                    Some(b) => match self.m.body_index(b.text()) {
                        Some(i) => i,
                        None => {
                            return Err(b.err(
                                ErrorKind::DanglingReference,
                                format!(
                                    "no body named {:?} in the BodySet (a PointActuator cannot act on ground)",
                                    b.text()
                                ),
                            ))
                        }
                    },
                };
                let a = PointActuator {
                    actuator: self.actuator_common(f)?,
                    body,
                    point: f.vec_or("point", [0.0; 3])?,
                    point_is_global: f.bool_or("point_is_global", false)?,
                    direction: f.vec_or("direction", [1.0, 0.0, 0.0])?,
                    force_is_global: f.bool_or("force_is_global", false)?,
                };
                self.check_children(f, &[], "PointActuator");
                ForceKind::PointActuator(a)
            }
            "TorqueActuator" => {
                let a = TorqueActuator {
                    actuator: self.actuator_common(f)?,
                    body_a: self.frame_by_name_or_path(f, "bodyA")?,
                    body_b: self.frame_by_name_or_path(f, "bodyB")?,
                    axis: f.vec_or("axis", [0.0, 0.0, 1.0])?,
                    torque_is_global: f.bool_or("torque_is_global", true)?,
                };
                self.check_children(f, &[], "TorqueActuator");
                ForceKind::TorqueActuator(a)
            }
            "Ligament" => {
                let path_node = self.path_node(f, name)?;
                let l = Ligament {
                    path: self.read_geometry_path(&path_node, path)?,
                    resting_length: f.f64_or("resting_length", 0.0)?,
                    pcsa_force: f.f64_or("pcsa_force", 0.0)?,
                    force_length_curve: function_prop(f, "force_length_curve")?.ok_or_else(|| {
                        f.err(
                            ErrorKind::MissingProperty,
                            "Ligament has no force_length_curve (e.g. <SimmSpline name=\"force_length_curve\">)",
                        )
                    })?,
                };
                self.check_children(f, &["GeometryPath"], "Ligament");
                ForceKind::Ligament(Box::new(l))
            }
            "PathActuator" => {
                let path_node = self.path_node(f, name)?;
                let a = PathActuator {
                    actuator: self.actuator_common(f)?,
                    path: self.read_geometry_path(&path_node, path)?,
                };
                self.check_children(f, &["GeometryPath"], "PathActuator");
                ForceKind::PathActuator(Box::new(a))
            }
            "HuntCrossleyForce" | "ElasticFoundationForce" => {
                let c = self.read_contact_force(f)?;
                if f.tag() == "HuntCrossleyForce" {
                    ForceKind::HuntCrossley(c)
                } else {
                    ForceKind::ElasticFoundation(c)
                }
            }
            other => {
                return Err(f.err(
                    ErrorKind::Unsupported,
                    format!("force type {other} is not supported"),
                ));
            }
        })
    }

    fn actuator_common(&self, f: &Node<'a>) -> Res<ActuatorCommon> {
        Ok(ActuatorCommon {
            optimal_force: f.f64_or("optimal_force", 1.0)?,
            min_control: f.f64_or("min_control", f64::NEG_INFINITY)?,
            max_control: f.f64_or("max_control", f64::INFINITY)?,
        })
    }

    /// TorqueActuator bodies: a component path, `ground`, or a body name.
    fn frame_by_name_or_path(&self, f: &Node<'a>, tag: &str) -> Res<FrameRef> {
        let Some(b) = f.child(tag).filter(|b| !b.text().is_empty()) else {
            return Err(f.err(
                ErrorKind::MissingProperty,
                format!("<{tag}> is missing; it must name a body or ground"),
            ));
        };
        let v = b.text();
        if let Some(i) = self.m.body_index(v) {
            return Ok(FrameRef::Body(i));
        }
        if v == self.m.ground.name || v == "ground" {
            return Ok(FrameRef::Ground);
        }
        match self.resolve_path(&b, "/", v)? {
            Comp::Frame(fr) => Ok(fr),
            other => Err(b.err(
                ErrorKind::DanglingReference,
                format!("{v:?} names {}, but a body is required", other.describe()),
            )),
        }
    }

    /// The `GeometryPath` child of a path force (any name; 4.0 `geometrypath`, 4.5+ `path`).
    fn path_node(&self, f: &Node<'a>, name: &str) -> Res<Node<'a>> {
        f.child("GeometryPath").ok_or_else(|| {
            f.err(
                ErrorKind::MissingProperty,
                format!("{} {name:?} has no <GeometryPath>", f.tag()),
            )
        })
    }

    fn read_muscle_common(&mut self, f: &Node<'a>, path: &str) -> Res<MuscleCommon> {
        let d = MuscleCommon::default();
        let path_node = self.path_node(f, f.name())?;
        Ok(MuscleCommon {
            path: self.read_geometry_path(&path_node, path)?,
            optimal_force: f.f64_or("optimal_force", d.optimal_force)?,
            min_control: f.f64_or("min_control", d.min_control)?,
            max_control: f.f64_or("max_control", d.max_control)?,
            max_isometric_force: f.f64_or("max_isometric_force", d.max_isometric_force)?,
            optimal_fiber_length: f.f64_or("optimal_fiber_length", d.optimal_fiber_length)?,
            tendon_slack_length: f.f64_or("tendon_slack_length", d.tendon_slack_length)?,
            pennation_angle_at_optimal: f
                .f64_or("pennation_angle_at_optimal", d.pennation_angle_at_optimal)?,
            max_contraction_velocity: f
                .f64_or("max_contraction_velocity", d.max_contraction_velocity)?,
            ignore_tendon_compliance: f
                .bool_or("ignore_tendon_compliance", d.ignore_tendon_compliance)?,
            ignore_activation_dynamics: f
                .bool_or("ignore_activation_dynamics", d.ignore_activation_dynamics)?,
        })
    }

    fn read_afl(&mut self, f: &Node<'a>) -> Res<ActiveForceLengthCurve> {
        let d = ActiveForceLengthCurve::default();
        let Some(c) = f.child("ActiveForceLengthCurve") else {
            return Ok(d);
        };
        self.check_children(&c, &[], "ActiveForceLengthCurve");
        Ok(ActiveForceLengthCurve {
            min_norm_active_fiber_length: c.f64_or(
                "min_norm_active_fiber_length",
                d.min_norm_active_fiber_length,
            )?,
            transition_norm_fiber_length: c.f64_or(
                "transition_norm_fiber_length",
                d.transition_norm_fiber_length,
            )?,
            max_norm_active_fiber_length: c.f64_or(
                "max_norm_active_fiber_length",
                d.max_norm_active_fiber_length,
            )?,
            shallow_ascending_slope: c
                .f64_or("shallow_ascending_slope", d.shallow_ascending_slope)?,
            minimum_value: c.f64_or("minimum_value", d.minimum_value)?,
        })
    }

    fn read_fv(&mut self, f: &Node<'a>) -> Res<ForceVelocityCurve> {
        let d = ForceVelocityCurve::default();
        let Some(c) = f.child("ForceVelocityCurve") else {
            return Ok(d);
        };
        self.check_children(&c, &[], "ForceVelocityCurve");
        Ok(ForceVelocityCurve {
            concentric_slope_at_vmax: c
                .f64_or("concentric_slope_at_vmax", d.concentric_slope_at_vmax)?,
            concentric_slope_near_vmax: c
                .f64_or("concentric_slope_near_vmax", d.concentric_slope_near_vmax)?,
            isometric_slope: c.f64_or("isometric_slope", d.isometric_slope)?,
            eccentric_slope_at_vmax: c
                .f64_or("eccentric_slope_at_vmax", d.eccentric_slope_at_vmax)?,
            eccentric_slope_near_vmax: c
                .f64_or("eccentric_slope_near_vmax", d.eccentric_slope_near_vmax)?,
            max_eccentric_velocity_force_multiplier: c.f64_or(
                "max_eccentric_velocity_force_multiplier",
                d.max_eccentric_velocity_force_multiplier,
            )?,
            concentric_curviness: c.f64_or("concentric_curviness", d.concentric_curviness)?,
            eccentric_curviness: c.f64_or("eccentric_curviness", d.eccentric_curviness)?,
        })
    }

    fn read_fpe(&mut self, f: &Node<'a>) -> Res<FiberForceLengthCurve> {
        let d = FiberForceLengthCurve::default();
        let Some(c) = f.child("FiberForceLengthCurve") else {
            return Ok(d);
        };
        self.check_children(&c, &[], "FiberForceLengthCurve");
        let curve = FiberForceLengthCurve {
            strain_at_zero_force: c.f64_or("strain_at_zero_force", d.strain_at_zero_force)?,
            strain_at_one_norm_force: c
                .f64_or("strain_at_one_norm_force", d.strain_at_one_norm_force)?,
            stiffness_at_low_force: c.opt_f64("stiffness_at_low_force")?,
            stiffness_at_one_norm_force: c.opt_f64("stiffness_at_one_norm_force")?,
            curviness: c.opt_f64("curviness")?,
        };
        let set = [
            curve.stiffness_at_low_force.is_some(),
            curve.stiffness_at_one_norm_force.is_some(),
            curve.curviness.is_some(),
        ];
        if set.iter().any(|s| *s) && !set.iter().all(|s| *s) {
            return Err(c.err(
                ErrorKind::InvalidValue,
                "stiffness_at_low_force, stiffness_at_one_norm_force and curviness must be given all together \
                 or not at all (OpenSim rejects a partial set)",
            ));
        }
        Ok(curve)
    }

    fn read_fse(&mut self, f: &Node<'a>) -> Res<TendonForceLengthCurve> {
        let d = TendonForceLengthCurve::default();
        let Some(c) = f.child("TendonForceLengthCurve") else {
            return Ok(d);
        };
        self.check_children(&c, &[], "TendonForceLengthCurve");
        Ok(TendonForceLengthCurve {
            strain_at_one_norm_force: c
                .f64_or("strain_at_one_norm_force", d.strain_at_one_norm_force)?,
            stiffness_at_one_norm_force: c.opt_f64("stiffness_at_one_norm_force")?,
            norm_force_at_toe_end: c.opt_f64("norm_force_at_toe_end")?,
            curviness: c.opt_f64("curviness")?,
        })
    }

    /// A `GeometryPath` owned by the force at `force_path`.
    fn read_geometry_path(&mut self, gp: &Node<'a>, force_path: &str) -> Res<GeometryPath> {
        let gp_name = if gp.name().is_empty() {
            "geometrypath"
        } else {
            gp.name()
        };
        let gp_path = format!("{force_path}/{gp_name}");
        let mut points = Vec::new();
        let point_nodes: Vec<Node> = gp
            .child("PathPointSet")
            .and_then(|s| s.child("objects"))
            .map(|o| o.children().collect())
            .unwrap_or_default();
        for p in point_nodes {
            let tag = p.tag();
            if !matches!(
                tag,
                "PathPoint" | "ConditionalPathPoint" | "MovingPathPoint"
            ) {
                self.unsupported(&p, "PathPoint, ConditionalPathPoint, MovingPathPoint");
                continue;
            }
            let pname = p.name().to_string();
            let own = format!("{gp_path}/{pname}");
            let frame = self.frame_socket(&p, &own, "socket_parent_frame")?;
            let kind = match tag {
                "PathPoint" => PathPointKind::Fixed {
                    location: p.vec_or("location", [0.0; 3])?,
                },
                "ConditionalPathPoint" => PathPointKind::Conditional {
                    location: p.vec_or("location", [0.0; 3])?,
                    coordinate: self.coordinate_socket(&p, &own, "socket_coordinate")?,
                    range: p.vec_or("range", [0.0, 0.0])?,
                },
                _ => {
                    // 3.x MovingPathPoints carried a `location` that 4.x no longer has.
                    let _ = p.child("location");
                    let mut fs = Vec::with_capacity(3);
                    for prop in ["x_location", "y_location", "z_location"] {
                        fs.push(function_prop(&p, prop)?.unwrap_or(Function::Constant(0.0)));
                    }
                    let functions: [Function; 3] = fs.try_into().map_err(|_| {
                        p.err(ErrorKind::InvalidValue, "internal: expected 3 functions")
                    })?;
                    PathPointKind::Moving {
                        functions: Box::new(functions),
                        coordinates: [
                            self.coordinate_socket(&p, &own, "socket_x_coordinate")?,
                            self.coordinate_socket(&p, &own, "socket_y_coordinate")?,
                            self.coordinate_socket(&p, &own, "socket_z_coordinate")?,
                        ],
                    }
                }
            };
            self.check_children(&p, &[], tag);
            points.push(PathPoint {
                name: pname,
                frame,
                kind,
            });
        }
        let mut wraps = Vec::new();
        let wrap_nodes: Vec<Node> = gp
            .child("PathWrapSet")
            .and_then(|s| s.child("objects"))
            .map(|o| o.children().collect())
            .unwrap_or_default();
        for w in wrap_nodes {
            if w.tag() != "PathWrap" {
                self.unsupported(&w, "PathWrap");
                continue;
            }
            let Some(target) = w.child("wrap_object").filter(|t| !t.text().is_empty()) else {
                return Err(w.err(
                    ErrorKind::MissingProperty,
                    "<wrap_object> is missing; it must name a wrap object",
                ));
            };
            let tname = target.text();
            let wrap_object = match self.m.wrap_object_index(tname) {
                Some(i) => i,
                None if self.skipped_wraps.iter().any(|s| s == tname) => {
                    self.warn(
                        &w,
                        format!(
                            "PathWrap dropped: its wrap object {tname:?} is of an unsupported type"
                        ),
                    );
                    continue;
                }
                None => {
                    return Err(target.err(
                        ErrorKind::DanglingReference,
                        format!(
                            "no wrap object named {tname:?} on any frame (wrap objects: {})",
                            list_names(self.m.wrap_objects.iter().map(|w| w.name.as_str()))
                        ),
                    ))
                }
            };
            let method = match w.str_prop("method").unwrap_or("hybrid") {
                "hybrid" => WrapMethod::Hybrid,
                "midpoint" => WrapMethod::Midpoint,
                "axial" => WrapMethod::Axial,
                other => {
                    return Err(w.child("method").unwrap_or(w.clone()).err(
                        ErrorKind::InvalidValue,
                        format!("method must be hybrid, midpoint or axial; found {other:?}"),
                    ))
                }
            };
            let range = match w.child("range").filter(|r| !r.text().is_empty()) {
                None => [-1, -1],
                Some(r) => {
                    let v = r.as_vec::<2>()?;
                    if v.iter().any(|x| x.fract() != 0.0 || x.abs() > 1e9) {
                        return Err(r.err(
                            ErrorKind::Number,
                            "range must be two integers (1-based point indices)",
                        ));
                    }
                    [v[0] as i32, v[1] as i32]
                }
            };
            self.check_children(&w, &[], "PathWrap");
            wraps.push(PathWrap {
                name: w.name().to_string(),
                wrap_object,
                method,
                range,
            });
        }
        self.check_children(gp, &["PathPointSet", "PathWrapSet"], "GeometryPath");
        Ok(GeometryPath { points, wraps })
    }

    fn read_contact_force(&mut self, f: &Node<'a>) -> Res<ContactForce> {
        let mut parameters = Vec::new();
        let set = f
            .children()
            .find(|c| c.tag().ends_with("ContactParametersSet") || c.tag() == "contact_parameters");
        if let Some(s) = &set {
            s.mark();
        }
        if let Some(set) = set {
            let items: Vec<Node> = set
                .child("objects")
                .map(|o| o.children().collect())
                .unwrap_or_default();
            for p in items {
                if !p.tag().ends_with("ContactParameters") {
                    self.unsupported(&p, "ContactParameters");
                    continue;
                }
                let mut geometry = Vec::new();
                if let Some(g) = p.child("geometry") {
                    for gname in g.text().split_whitespace() {
                        geometry.push(self.contact_geometry_ref(&g, gname)?);
                    }
                }
                parameters.push(ContactParameters {
                    geometry,
                    stiffness: p.f64_or("stiffness", 0.0)?,
                    dissipation: p.f64_or("dissipation", 0.0)?,
                    static_friction: p.f64_or("static_friction", 0.0)?,
                    dynamic_friction: p.f64_or("dynamic_friction", 0.0)?,
                    viscous_friction: p.f64_or("viscous_friction", 0.0)?,
                });
            }
        }
        let known_set: Vec<&str> = f
            .children()
            .map(|c| c.tag())
            .filter(|t| t.ends_with("ContactParametersSet"))
            .collect();
        self.check_children(f, &known_set, f.tag());
        Ok(ContactForce {
            transition_velocity: f.f64_or("transition_velocity", 0.01)?,
            parameters,
        })
    }

    /// A contact-geometry name: first as a path from the model, else `/contactgeometryset/<name>`.
    fn contact_geometry_ref(&self, at: &Node<'a>, name: &str) -> Res<usize> {
        for candidate in [name.to_string(), format!("/contactgeometryset/{name}")] {
            if let Some(p) = join_path("/", &candidate) {
                if let Some(Comp::Contact(i)) = self.reg.get(&p) {
                    return Ok(*i);
                }
            }
        }
        Err(at.err(
            ErrorKind::DanglingReference,
            format!(
                "no contact geometry named {name:?} (contact geometry: {})",
                list_names(self.m.contact_geometry.iter().map(|g| g.name.as_str()))
            ),
        ))
    }
}
