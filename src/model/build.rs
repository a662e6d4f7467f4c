//! [`Model::build`]: typed OpenSim model → Simbody system, coordinate table, constraints, paths.

use std::sync::Arc;

use handsim_osim::{ConstraintKind as OsimConstraint, FrameRef, JointKind, Model as OsimModel};

use super::frames::{compose, in_base};
use super::function_adapter::OpenSimFunction;
use super::multibody_graph::{build_graph, graph_body, GraphJoint};
use super::native_mobilizer::{native_form, BuildOptions};
use super::{BodyInfo, BuildError, ConstraintInfo, ConstraintOrigin, CoordinateInfo, Model};
use crate::simbody::{
    BodyDescription, BodyRef, ConstantFunction, ConstraintDescription, ConstraintKind,
    CoordinateRef, CouplerResidual, Mobilizer, MultibodyDescription, SpatialAxis, System,
};

fn joint_err(name: &str, message: impl Into<String>) -> BuildError {
    BuildError::Joint {
        joint: name.to_string(),
        message: message.into(),
    }
}

/// Number of coordinates a joint type has.
fn joint_dofs(kind: &JointKind) -> Option<usize> {
    match kind {
        JointKind::Custom(_) => None,
        JointKind::Weld => Some(0),
        JointKind::Pin | JointKind::Slider => Some(1),
        JointKind::Universal => Some(2),
        JointKind::Ball => Some(3),
        JointKind::Free => Some(6),
    }
}

impl Model {
    /// Builds the simulator model from a typed OpenSim model (OpenSim 4.6 `initSystem`
    /// semantics):
    ///
    /// * the multibody tree in OpenSim's multibody-graph order (see `multibody_graph`), with
    ///   reversed joints where the graph reverses them (frames swapped, `Direction::Reverse`);
    /// * CustomJoint → `MobilizedBody::FunctionBased` with the typed model's axis functions
    ///   (or the equivalent native Pin/Universal, see [`Model::build_with`]), other joints
    ///   native (Ball/Free in Euler-angle mode);
    /// * joint frames composed through offset frames to the base body;
    /// * constraints: CoordinateCouplerConstraint (residual scale·f(q_ind) − q_dep, enabled
    ///   from `isEnforced`), WeldConstraint, PointConstraint (locations in the base bodies,
    ///   behaviour 22), loop-closing WeldJoint/BallJoint as OpenSim's `<joint>_Loop` Weld/Point
    ///   constraints, coordinate locks (PrescribedMotion q = default_value) and prescribed
    ///   functions of time;
    /// * body inertias as OpenSim 4.6's `Body::getInertia` gives them (behaviour 64): zero for a
    ///   massless body, OpenSim's fallback sphere for one Simbody's check refuses (the reader
    ///   warns), else as written;
    /// * one [`super::PathInfo`] per force with a GeometryPath (muscles, ligaments).
    ///
    /// Errors name the joint, body, constraint or force at fault: a loop closed by a joint
    /// that is neither Weld, Ball nor Free (OpenSim would split a body into a "slave"), a
    /// body not connected to ground by joints, a joint whose child is ground or whose frames
    /// share a base body, massless terminal bodies, unusable paths.
    ///
    /// Same as [`Model::build_with`] with the default [`BuildOptions`]: a CustomJoint that is
    /// exactly a Pin or Universal becomes that native mobilizer (same q and u, kinematics equal
    /// to roundoff, several times cheaper to realize than FunctionBased).
    pub fn build(osim: &OsimModel) -> Result<Model, BuildError> {
        Model::build_with(osim, &BuildOptions::default())
    }

    /// [`Model::build`] with options: `native_mobilizers: false` builds every CustomJoint as
    /// `MobilizedBody::FunctionBased`, exactly as OpenSim does; `true` (the default) builds a
    /// CustomJoint whose spatial transform is one rotation, or two perpendicular rotations,
    /// each `±q + c` of its own coordinate (other axes constant) as a native Pin or Universal
    /// between joint frames rotated so that X_FM(q) is unchanged (`native_mobilizer`).
    pub fn build_with(osim: &OsimModel, options: &BuildOptions) -> Result<Model, BuildError> {
        // ---- graph ------------------------------------------------------------------------
        let graph_index = |f: FrameRef| -> usize {
            match osim.base_frame(f) {
                FrameRef::Body(i) => i + 1,
                _ => 0,
            }
        };
        let mut gbodies = vec![graph_body(&osim.ground.name, f64::INFINITY)];
        for b in &osim.bodies {
            if b.mass.is_nan() || b.mass < 0.0 {
                return Err(BuildError::Body {
                    body: b.name.clone(),
                    message: format!("mass {} must be ≥ 0", b.mass),
                });
            }
            gbodies.push(graph_body(&b.name, b.mass));
        }
        let mut gjoints = Vec::with_capacity(osim.joints.len());
        for j in &osim.joints {
            let (p, c) = (graph_index(j.parent), graph_index(j.child));
            // A joint whose child is ground is legal: the graph reverses it, as OpenSim's
            // MultibodyGraphMaker does (tests/reversed_joints_opensim.rs, `ground_child`).
            if p == c {
                return Err(joint_err(
                    &j.name,
                    format!(
                        "parent and child frames have the same base frame '{}'",
                        osim.frame_name(osim.base_frame(j.child))
                    ),
                ));
            }
            if let Some(n) = joint_dofs(&j.kind) {
                if j.coordinates.len() != n {
                    return Err(joint_err(
                        &j.name,
                        format!(
                            "a {} has {n} coordinates, the model gives it {}",
                            j.kind.type_name(),
                            j.coordinates.len()
                        ),
                    ));
                }
            }
            gjoints.push(GraphJoint {
                parent: p,
                child: c,
                mobilities: j.coordinates.len(),
                name: j.name.clone(),
            });
        }
        let graph = build_graph(gbodies, &gjoints).map_err(|message| {
            // The graph reports bodies by name; attach it to the body.
            let body = osim
                .bodies
                .iter()
                .find(|b| message.contains(&format!("'{}'", b.name)))
                .map_or_else(String::new, |b| b.name.clone());
            BuildError::Body { body, message }
        })?;

        // Simbody index of every graph body (ground excluded).
        let mut simbody_of_graph = vec![usize::MAX; osim.bodies.len() + 1];
        for (k, m) in graph.mobilizers.iter().enumerate() {
            simbody_of_graph[m.outboard] = k;
        }
        let body_of_osim: Vec<usize> = (0..osim.bodies.len())
            .map(|i| simbody_of_graph[i + 1])
            .collect();
        let body_ref = |f: FrameRef| -> BodyRef {
            match osim.base_frame(f) {
                FrameRef::Body(i) => BodyRef::Body(body_of_osim[i]),
                _ => BodyRef::Ground,
            }
        };
        let graph_ref = |g: usize| -> BodyRef {
            if g == 0 {
                BodyRef::Ground
            } else {
                BodyRef::Body(simbody_of_graph[g])
            }
        };

        // ---- bodies and mobilizers --------------------------------------------------------
        let mut desc = MultibodyDescription {
            gravity: osim.gravity,
            ..Default::default()
        };
        let mut bodies = Vec::with_capacity(graph.mobilizers.len());
        let mut coord_refs: Vec<Option<CoordinateRef>> = vec![None; osim.coordinates.len()];
        for (k, m) in graph.mobilizers.iter().enumerate() {
            let j = &osim.joints[m.joint];
            let ob = &osim.bodies[m.outboard - 1];
            let (_, mut x_parent) = in_base(osim, j.parent);
            let (_, mut x_child) = in_base(osim, j.child);
            let mobilizer = match &j.kind {
                JointKind::Weld => Mobilizer::Weld,
                JointKind::Pin => Mobilizer::Pin,
                JointKind::Slider => Mobilizer::Slider,
                JointKind::Universal => Mobilizer::Universal,
                JointKind::Ball => Mobilizer::Ball,
                JointKind::Free => Mobilizer::Free,
                JointKind::Custom(st) => {
                    if j.coordinates.is_empty() || j.coordinates.len() > 6 {
                        return Err(joint_err(
                            &j.name,
                            format!(
                                "a CustomJoint needs 1 to 6 coordinates, it has {}",
                                j.coordinates.len()
                            ),
                        ));
                    }
                    let mut axes = Vec::with_capacity(6);
                    for (a, ax) in st.axes.iter().enumerate() {
                        let mut coords = Vec::with_capacity(ax.coordinates.len());
                        for &c in &ax.coordinates {
                            let pos =
                                j.coordinates.iter().position(|&x| x == c).ok_or_else(|| {
                                    joint_err(
                                        &j.name,
                                        format!(
                                            "transform axis {} uses coordinate '{}' of \
                                             another joint",
                                            a + 1,
                                            osim.coordinates.get(c).map_or("?", |c| &c.name)
                                        ),
                                    )
                                })?;
                            coords.push(pos);
                        }
                        axes.push(SpatialAxis {
                            axis: ax.axis,
                            coordinates: coords,
                            function: Arc::new(OpenSimFunction(ax.function.clone())),
                        });
                    }
                    let axes: [SpatialAxis; 6] = axes
                        .try_into()
                        .map_err(|_| joint_err(&j.name, "needs six transform axes"))?;
                    let native = options
                        .native_mobilizers
                        .then(|| native_form(st, &j.coordinates, m.reversed))
                        .flatten();
                    match native {
                        // X_FM(q) = A·X_native(q)·B⁻¹ on the joint's own F and M (before any
                        // reversal swaps them).
                        Some(n) => {
                            x_parent = compose(&x_parent, &n.a);
                            x_child = compose(&x_child, &n.b);
                            n.mobilizer
                        }
                        None => Mobilizer::FunctionBased {
                            nmobilities: j.coordinates.len(),
                            axes: Box::new(axes),
                        },
                    }
                }
            };
            let (x_pf, x_bm) = if m.reversed {
                (x_child, x_parent)
            } else {
                (x_parent, x_child)
            };
            for (mobility, &c) in j.coordinates.iter().enumerate() {
                if let Some(slot) = coord_refs.get_mut(c) {
                    *slot = Some(CoordinateRef { body: k, mobility });
                }
            }
            desc.bodies.push(BodyDescription {
                name: ob.name.clone(),
                mass: ob.mass,
                mass_center: ob.mass_center,
                // OpenSim's Body::getInertia (behaviour 64): a massless body's inertia is
                // reset to zero (MoBL's thorax), one Simbody refuses becomes OpenSim's
                // fallback sphere (the reader warns), any other is used as given.
                inertia: handsim_osim::body_inertia::opensim_inertia(ob.mass, &ob.inertia),
                parent: graph_ref(m.inboard),
                x_pf,
                x_bm,
                mobilizer,
                reversed: m.reversed,
            });
            bodies.push(BodyInfo {
                name: ob.name.clone(),
                osim_index: m.outboard - 1,
                parent: graph_ref(m.inboard),
                joint: m.joint,
                reversed: m.reversed,
            });
        }

        // ---- constraints ------------------------------------------------------------------
        let coord = |c: usize, what: &str| -> Result<CoordinateRef, BuildError> {
            coord_refs
                .get(c)
                .copied()
                .flatten()
                .ok_or_else(|| BuildError::Constraint {
                    constraint: what.to_string(),
                    message: format!("coordinate index {c} is not a tree coordinate"),
                })
        };
        let mut infos = Vec::new();
        let mut dependent = vec![false; osim.coordinates.len()];
        for (ci, c) in osim.constraints.iter().enumerate() {
            let kind = match &c.kind {
                OsimConstraint::CoordinateCoupler {
                    function,
                    independent,
                    dependent: dep,
                    scale_factor,
                } => {
                    let mut coordinates = Vec::with_capacity(independent.len() + 1);
                    for &i in independent {
                        coordinates.push(coord(i, &c.name)?);
                    }
                    coordinates.push(coord(*dep, &c.name)?);
                    if c.is_enforced {
                        dependent[*dep] = true;
                    }
                    ConstraintKind::CoordinateCoupler {
                        coordinates,
                        residual: Arc::new(CouplerResidual {
                            function: Arc::new(OpenSimFunction(function.clone())),
                            scale: *scale_factor,
                        }),
                    }
                }
                OsimConstraint::Weld { frame1, frame2, .. } => ConstraintKind::Weld {
                    body1: body_ref(*frame1),
                    frame1: in_base(osim, *frame1).1,
                    body2: body_ref(*frame2),
                    frame2: in_base(osim, *frame2).1,
                },
                OsimConstraint::Point {
                    body1,
                    body2,
                    location1,
                    location2,
                } => ConstraintKind::Ball {
                    body1: body_ref(*body1),
                    point1: *location1,
                    body2: body_ref(*body2),
                    point2: *location2,
                },
            };
            desc.constraints.push(ConstraintDescription {
                name: c.name.clone(),
                enabled: c.is_enforced,
                kind,
            });
            infos.push(ConstraintInfo {
                name: c.name.clone(),
                origin: ConstraintOrigin::ConstraintSet(ci),
                enabled: c.is_enforced,
            });
        }
        for &jl in &graph.loop_joints {
            let j = &osim.joints[jl];
            let (x1, x2) = (in_base(osim, j.parent).1, in_base(osim, j.child).1);
            let (b1, b2) = (body_ref(j.parent), body_ref(j.child));
            let kind = match j.kind {
                JointKind::Weld => ConstraintKind::Weld {
                    body1: b1,
                    frame1: x1,
                    body2: b2,
                    frame2: x2,
                },
                JointKind::Ball => ConstraintKind::Ball {
                    body1: b1,
                    point1: x1.translation,
                    body2: b2,
                    point2: x2.translation,
                },
                // OpenSim: a free loop joint constrains nothing.
                JointKind::Free => continue,
                _ => {
                    let other = osim
                        .joints
                        .iter()
                        .enumerate()
                        .find(|(k, o)| {
                            *k != jl && osim.base_frame(o.child) == osim.base_frame(j.child)
                        })
                        .map(|(_, o)| format!(" (its child is also the child of '{}')", o.name))
                        .unwrap_or_default();
                    return Err(joint_err(
                        &j.name,
                        format!(
                            "this {} closes a kinematic loop{other}; only WeldJoint and \
                             BallJoint loops can be closed by constraints (OpenSim would split \
                             the child into a slave body, which handsim does not do)",
                            j.kind.type_name()
                        ),
                    ));
                }
            };
            let name = format!("{}_Loop", j.name);
            desc.constraints.push(ConstraintDescription {
                name: name.clone(),
                enabled: true,
                kind,
            });
            infos.push(ConstraintInfo {
                name,
                origin: ConstraintOrigin::LoopJoint(jl),
                enabled: true,
            });
        }
        let mut locks = vec![None; osim.coordinates.len()];
        let mut prescribed = vec![None; osim.coordinates.len()];
        for (i, c) in osim.coordinates.iter().enumerate() {
            let Some(cr) = coord_refs[i] else { continue };
            if c.locked {
                locks[i] = Some(desc.constraints.len());
                let name = format!("{}_lock", c.name);
                // OpenSim locks with PrescribedMotion q = value. Where u = q̇ (every mobilizer
                // but Ball/Free) the state starts at that value, so u = 0 (ConstantSpeed) holds
                // it exactly with a cheaper constraint row (~12 % of an ARMS forward step).
                let u_is_qdot = !matches!(
                    desc.bodies[cr.body].mobilizer,
                    Mobilizer::Ball | Mobilizer::Free
                );
                desc.constraints.push(ConstraintDescription {
                    name: name.clone(),
                    enabled: true,
                    kind: if u_is_qdot {
                        ConstraintKind::ConstantSpeed { coordinate: cr }
                    } else {
                        ConstraintKind::PrescribedMotion {
                            coordinate: cr,
                            function: Arc::new(ConstantFunction(c.default_value)),
                        }
                    },
                });
                infos.push(ConstraintInfo {
                    name,
                    origin: ConstraintOrigin::Lock(i),
                    enabled: true,
                });
            }
            if let (true, Some(f)) = (c.is_prescribed(), &c.prescribed_function) {
                // Locking disables prescribed motion.
                let enabled = !c.locked;
                prescribed[i] = Some(desc.constraints.len());
                let name = format!("{}_prescribed", c.name);
                desc.constraints.push(ConstraintDescription {
                    name: name.clone(),
                    enabled,
                    kind: ConstraintKind::PrescribedMotion {
                        coordinate: cr,
                        function: Arc::new(OpenSimFunction(f.clone())),
                    },
                });
                infos.push(ConstraintInfo {
                    name,
                    origin: ConstraintOrigin::Prescribed(i),
                    enabled,
                });
            }
        }

        // ---- contact forces ---------------------------------------------------------------
        let (contact_descriptions, contact_forces) =
            super::contact_forces::build_contact_forces(osim, &body_ref)?;
        desc.contact_forces = contact_descriptions;

        // ---- system and coordinate table --------------------------------------------------
        let system = System::build(&desc)?;
        let mut coordinates = Vec::with_capacity(osim.coordinates.len());
        for (i, c) in osim.coordinates.iter().enumerate() {
            let cr = coord_refs[i].ok_or_else(|| {
                joint_err(
                    osim.joints.get(c.joint).map_or("?", |j| &j.name),
                    format!("coordinate '{}' is not part of the tree", c.name),
                )
            })?;
            let (Some(q_index), Some(u_index)) = (system.q_index(cr), system.u_index(cr)) else {
                return Err(joint_err(
                    &osim.joints[c.joint].name,
                    format!("coordinate '{}' has no q/u slot in Simbody", c.name),
                ));
            };
            coordinates.push(CoordinateInfo {
                name: c.name.clone(),
                joint: c.joint,
                coordinate: cr,
                q_index,
                u_index,
                motion_type: c.motion_type,
                range: c.range,
                default_value: c.default_value,
                default_speed: c.default_speed_value,
                clamped: c.clamped,
                locked: c.locked,
                prescribed: c.is_prescribed() && !c.locked,
                dependent: dependent[i] || c.is_free_to_satisfy_constraints,
                lock_constraint: locks[i],
                prescribed_constraint: prescribed[i],
            });
        }

        let paths = super::paths::build_paths(osim, &body_of_osim)?;
        let mut model = Model {
            name: osim.name.clone(),
            nq: system.nq(),
            nu: system.nu(),
            description: desc,
            bodies,
            coordinates,
            constraints: infos,
            paths,
            assembly_accuracy: osim.assembly_accuracy,
            has_constraint_set: !osim.constraints.is_empty(),
            body_of_osim,
            contact_forces,
            body_names: Default::default(),
            coordinate_names: Default::default(),
            path_names: Default::default(),
        };
        model.index_names();
        Ok(model)
    }
}
