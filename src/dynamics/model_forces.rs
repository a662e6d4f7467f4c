//! [`ModelForces`]: the [`ForceModel`] that applies a [`ForceSet`] inside Simbody's force
//! callback — path geometry at the evaluated posture, muscle states and controls → tendon
//! forces along the paths, passive and coordinate forces, and the muscle-state derivatives.
//!
//! Everything it needs per evaluation lives in a [`ForceWorkspace`] allocated once per
//! simulation, so an evaluation does no allocation and no name lookup.

use handsim_muscle::{MuscleEvaluation, MuscleInput};
use handsim_path::{BodyVelocity, PathWorkspace};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::controls::ControlSource;
use crate::forces::ForceSet;
use crate::simbody::{add_point_force, BodyRef, ForceInput, ForceModel, ForceOutput, SimbodyError};
use crate::Model;

/// Per-simulation scratch of [`ModelForces`] and the last evaluation's outputs (what the
/// reporters read after an evaluation at a recorded state).
#[derive(Debug)]
pub struct ForceWorkspace {
    poses: Vec<Isometry3<f64>>,
    velocities: Vec<BodyVelocity>,
    /// Coordinate-layout q and u (typed-model order), what the paths read.
    cq: Vec<f64>,
    cu: Vec<f64>,
    paths: Vec<PathWorkspace>,
    /// Path length (m) and lengthening speed (m/s) per model path (NaN if unused).
    pub(crate) lengths: Vec<f64>,
    pub(crate) speeds: Vec<f64>,
    /// Controls at the last evaluation, per actuator slot.
    pub(crate) controls: Vec<f64>,
    /// Muscle evaluations at the last evaluation (ForceSet muscle order).
    pub(crate) muscles: Vec<Option<MuscleEvaluation>>,
    /// Tension (N) of each path actuator at the last evaluation.
    pub(crate) path_actuator_tensions: Vec<f64>,
    /// Generalized force of each CoordinateLimitForce at the last evaluation.
    pub(crate) limit_forces: Vec<f64>,
    /// Record values of each bushing at the last evaluation.
    pub(crate) bushing_records: Vec<[f64; 12]>,
    /// Tension (N) of each ligament at the last evaluation.
    pub(crate) ligament_tensions: Vec<f64>,
    /// What each Simbody contact force applies on every mobilized body at the last recorded
    /// state (`System::contact_body_forces` layout).
    pub(crate) contact_body_forces: Vec<f64>,
    /// Mobilized bodies (Ground included) per contact force in `contact_body_forces`.
    contact_bodies: usize,
    used_paths: Vec<usize>,
}

impl ForceWorkspace {
    /// Scratch for `forces` of `model`.
    pub fn new(model: &Model, forces: &ForceSet) -> ForceWorkspace {
        let nb = model.description().bodies.len();
        let np = model.paths().len();
        let mut used_paths: Vec<usize> = forces
            .muscles
            .iter()
            .map(|m| m.path)
            .chain(forces.path_actuators.iter().map(|a| a.path))
            .chain(forces.ligaments.iter().filter_map(|l| l.path))
            .collect();
        used_paths.sort_unstable();
        used_paths.dedup();
        ForceWorkspace {
            poses: vec![Isometry3::identity(); nb + 1],
            velocities: vec![BodyVelocity::default(); nb + 1],
            cq: vec![0.0; model.coordinates().len()],
            cu: vec![0.0; model.coordinates().len()],
            paths: model
                .paths()
                .iter()
                .map(|p| p.definition.workspace())
                .collect(),
            lengths: vec![f64::NAN; np],
            speeds: vec![f64::NAN; np],
            controls: vec![0.0; forces.num_controls()],
            muscles: vec![None; forces.muscles.len()],
            path_actuator_tensions: vec![0.0; forces.path_actuators.len()],
            limit_forces: vec![0.0; forces.limits.len()],
            bushing_records: vec![[0.0; 12]; forces.bushings.len()],
            ligament_tensions: vec![0.0; forces.ligaments.len()],
            contact_body_forces: vec![0.0; 6 * (nb + 1) * model.description().contact_forces.len()],
            contact_bodies: nb + 1,
            used_paths,
        }
    }

    /// Controls at the last evaluation.
    pub fn controls(&self) -> &[f64] {
        &self.controls
    }
    /// Muscle outputs at the last evaluation (ForceSet muscle order; `None` if not evaluated).
    pub fn muscle_outputs(&self) -> &[Option<MuscleEvaluation>] {
        &self.muscles
    }
    /// Path length (m) of model path `p` at the last evaluation.
    pub fn path_length(&self, p: usize) -> f64 {
        self.lengths.get(p).copied().unwrap_or(f64::NAN)
    }
    /// Lengthening speed (m/s) of model path `p` at the last evaluation.
    pub fn lengthening_speed(&self, p: usize) -> f64 {
        self.speeds.get(p).copied().unwrap_or(f64::NAN)
    }
}

/// The Rust force of a forward simulation: a [`ForceSet`] of a [`Model`] driven by a
/// [`ControlSource`], with its scratch.
pub struct ModelForces<'a> {
    /// The model (coordinate table, paths).
    pub model: &'a Model,
    /// The forces.
    pub forces: &'a ForceSet,
    /// The controls.
    pub controls: &'a dyn ControlSource,
    /// Scratch and last outputs.
    pub workspace: &'a mut ForceWorkspace,
}

fn path_error(name: &str, time: f64, e: impl std::fmt::Display) -> SimbodyError {
    SimbodyError::new(format!("path of '{name}' at t = {time} s: {e}"))
}

impl ModelForces<'_> {
    /// Evaluates every force at `input`, adding loads into `out` (see [`ForceModel`]).
    pub fn evaluate(
        &mut self,
        input: &ForceInput<'_>,
        out: &mut ForceOutput<'_>,
    ) -> Result<(), SimbodyError> {
        let ws = &mut *self.workspace;
        let model = self.model;
        let set = self.forces;
        let t = input.time;

        // ---- kinematics as the paths see it ------------------------------------------------
        let nb = ws.poses.len() - 1;
        for b in 0..nb {
            let x = &input.transforms[12 * b..12 * b + 12];
            let m = Matrix3::new(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8]);
            ws.poses[b + 1] = Isometry3::from_parts(
                Translation3::new(x[9], x[10], x[11]),
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
            );
            let v = &input.velocities[6 * b..6 * b + 6];
            ws.velocities[b + 1] = BodyVelocity {
                angular: Vector3::new(v[0], v[1], v[2]),
                linear: Vector3::new(v[3], v[4], v[5]),
            };
        }
        for (i, c) in model.coordinates().iter().enumerate() {
            ws.cq[i] = input.q[c.q_index];
            ws.cu[i] = input.u[c.u_index];
        }
        for &p in &ws.used_paths {
            let def = &model.paths()[p].definition;
            let name = &model.paths()[p].name;
            let w = &mut ws.paths[p];
            ws.lengths[p] = w
                .compute(def, &ws.poses, &ws.cq)
                .map_err(|e| path_error(name, t, e))?;
            ws.speeds[p] = w
                .lengthening_speed(def, &ws.poses, &ws.velocities, &ws.cq, &ws.cu)
                .map_err(|e| path_error(name, t, e))?;
        }

        // ---- controls -------------------------------------------------------------------
        ws.controls.fill(0.0);
        self.controls.controls(t, &mut ws.controls);

        // ---- muscles ----------------------------------------------------------------------
        for (k, m) in set.muscles.iter().enumerate() {
            if !m.applies_force {
                ws.muscles[k] = None;
                continue;
            }
            let excitation = ws.controls[m.control];
            let activation = m.activation_state.map_or(excitation, |i| input.z[i]);
            let fiber_length = m.fiber_length_state.map_or(0.0, |i| input.z[i]);
            let fiber_velocity = m.fiber_velocity_state.map_or(0.0, |i| input.z[i]);
            let (e, fiber_acceleration) = m
                .model
                .evaluate_with_fiber_velocity(
                    &MuscleInput {
                        path_length: ws.lengths[m.path],
                        lengthening_speed: ws.speeds[m.path],
                        activation,
                        fiber_length,
                        excitation,
                    },
                    fiber_velocity,
                )
                .map_err(|e| {
                    SimbodyError::new(format!(
                        "muscle '{}' at t = {t} s (activation {activation}, fibre length \
                         {fiber_length} m, path length {} m): {e}",
                        m.name, ws.lengths[m.path]
                    ))
                })?;
            if let Some(i) = m.activation_state {
                out.zdot[i] = e.activation_derivative;
            }
            if let Some(i) = m.fiber_length_state {
                out.zdot[i] = e.fiber_length_derivative;
            }
            if let Some(i) = m.fiber_velocity_state {
                out.zdot[i] = fiber_acceleration;
            }
            let tension = e.dynamics.tendon_force;
            ws.muscles[k] = Some(e);
            apply_path_tension(model, ws, m.path, tension, input.transforms, out)
                .map_err(|e| path_error(&m.name, t, e))?;
        }

        // ---- path actuators ---------------------------------------------------------------
        for (k, a) in set.path_actuators.iter().enumerate() {
            let tension = if a.applies_force {
                a.tension(ws.controls[a.control])
            } else {
                0.0
            };
            ws.path_actuator_tensions[k] = tension;
            if a.applies_force {
                apply_path_tension(model, ws, a.path, tension, input.transforms, out)
                    .map_err(|e| path_error(&a.name, t, e))?;
            }
        }
        // ---- ligaments ---------------------------------------------------------------------
        for (k, l) in set.ligaments.iter().enumerate() {
            let p = l.path.unwrap_or(usize::MAX);
            let tension = if l.applies_force {
                l.model.tension(ws.lengths[p])
            } else {
                0.0
            };
            ws.ligament_tensions[k] = tension;
            if l.applies_force {
                apply_path_tension(model, ws, p, tension, input.transforms, out)
                    .map_err(|e| path_error(l.model.name(), t, e))?;
            }
        }

        // ---- coordinate forces --------------------------------------------------------------
        for (k, l) in set.limits.iter().enumerate() {
            let (q, qdot) = (input.q[l.model.q_index()], input.u[l.model.u_index()]);
            if !l.applies_force {
                ws.limit_forces[k] = 0.0;
                if let Some(i) = l.slot {
                    out.zdot[i] = 0.0;
                }
                continue;
            }
            let f = l.model.generalized_force(q, qdot);
            ws.limit_forces[k] = f;
            out.mobility_forces[l.model.u_index()] += f;
            if let Some(i) = l.slot {
                out.zdot[i] = l.model.dissipated_power(q, qdot);
            }
        }
        for x in set.expressions.iter().filter(|x| x.applies_force) {
            let (q, qdot) = (input.q[x.model.q_index], input.u[x.model.u_index]);
            out.mobility_forces[x.model.u_index] += x.model.generalized_force(q, qdot);
        }
        for a in set.coordinate_actuators.iter().filter(|a| a.applies_force) {
            let control = a.slot.map_or(0.0, |c| ws.controls[c]);
            out.mobility_forces[a.model.u_index()] += a.model.generalized_force(control);
        }

        // ---- bushings -----------------------------------------------------------------------
        for (k, b) in set.bushings.iter().enumerate() {
            if b.applies_force {
                let loads = b.model.apply(&ws.poses, &ws.velocities, out.body_forces);
                ws.bushing_records[k] = loads.record_values();
            } else {
                ws.bushing_records[k] = [0.0; 12];
            }
        }
        Ok(())
    }
}

/// OpenSim's ForceReporter values of the last evaluation, in
/// [`ForceSet::report_labels`] order; `q`, `u` are that evaluation's system-layout state.
pub(crate) fn report_values(set: &ForceSet, ws: &ForceWorkspace, q: &[f64], u: &[f64]) -> Vec<f64> {
    use crate::forces::ForceRef;
    let mut out = Vec::new();
    for r in set.order() {
        match *r {
            ForceRef::Muscle(k) => out.push(
                ws.muscles[k]
                    .as_ref()
                    .map_or(0.0, |e| e.dynamics.tendon_force),
            ),
            ForceRef::PathActuator(k) => out.push(ws.path_actuator_tensions[k]),
            ForceRef::CoordinateLimit(k) => {
                let l = &set.limits[k];
                out.push(ws.limit_forces[k]);
                out.push(if l.applies_force {
                    l.model.potential_energy(q[l.model.q_index()])
                } else {
                    0.0
                });
            }
            ForceRef::Bushing(k) => out.extend_from_slice(&ws.bushing_records[k]),
            ForceRef::Ligament(k) => out.push(ws.ligament_tensions[k]),
            ForceRef::CoordinateActuator(k) => {
                let a = &set.coordinate_actuators[k];
                let control = a.slot.map_or(0.0, |c| ws.controls[c]);
                out.push(if a.applies_force {
                    a.model.generalized_force(control)
                } else {
                    0.0
                });
            }
            ForceRef::Contact(k) => {
                // Per geometry: the force then the torque this element puts on the geometry's
                // body (OpenSim's HuntCrossleyForce/ElasticFoundationForce::getRecordValues).
                set.contacts[k].record_values(&ws.contact_body_forces, ws.contact_bodies, &mut out)
            }
            ForceRef::Expression(k) => {
                let x = &set.expressions[k];
                out.push(if x.applies_force {
                    x.model
                        .generalized_force(q[x.model.q_index], u[x.model.u_index])
                } else {
                    0.0
                });
            }
        }
    }
    out
}

/// Adds the loads of a path carrying `tension` (N): point forces at the path points where the
/// path changes body, and MovingPathPoint generalized forces (behaviour 12).
fn apply_path_tension(
    model: &Model,
    ws: &mut ForceWorkspace,
    p: usize,
    tension: f64,
    transforms: &[f64],
    out: &mut ForceOutput<'_>,
) -> Result<(), handsim_path::PathError> {
    let def = &model.paths()[p].definition;
    let w = &mut ws.paths[p];
    w.compute_forces(def, &ws.poses, &ws.cq, tension)?;
    for f in w.point_forces() {
        if f.body == 0 {
            continue;
        }
        add_point_force(
            transforms,
            BodyRef::Body(f.body - 1),
            f.point_local.into(),
            f.force.into(),
            out.body_forces,
        );
    }
    for g in w.generalized_forces() {
        if let Some(c) = model.coordinates().get(g.coordinate) {
            out.mobility_forces[c.u_index] += g.value;
        }
    }
    Ok(())
}

impl ForceModel for ModelForces<'_> {
    fn calc_force(
        &mut self,
        input: &ForceInput<'_>,
        out: &mut ForceOutput<'_>,
    ) -> Result<(), SimbodyError> {
        self.evaluate(input, out)
    }
}
