//! [`Forward`]: a forward-dynamics simulation of a [`Model`] with its [`ForceSet`], as OpenSim's
//! ForwardTool/Manager runs it — initial state (assembly, default activations, static fibre
//! equilibrium), Simbody's error-controlled integrator over q, u and the muscle states z, one
//! recorded row per accepted internal step.
//!
//! A failure (integrator failure, non-finite state, muscle model error, budget exhausted) is
//! a [`ForwardError`] that names the time and the likely culprit and still carries the
//! partial trajectory up to the last good step.

use std::sync::Arc;
use std::time::{Duration, Instant};

use super::controls::ControlSource;
use super::model_forces::{ForceWorkspace, ModelForces};
use crate::forces::ForceSet;
use crate::simbody::{
    ForceInput, ForceOutput, Integrator, IntegratorSettings, SimbodyError, Stage,
    State as SimState, StepStatus, System, TerminationReason,
};
use crate::{Model, State};

/// Options of a forward run.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ForwardOptions {
    /// Integrator method and settings (default: OpenSim ForwardTool's: RK-Merson, accuracy
    /// 1e-5, steps in [1e-8 s, 1 s], every internal step reported).
    pub integrator: IntegratorSettings,
    /// Final time (s).
    pub final_time: f64,
    /// Stop with [`ForwardError`] after this much wall time.
    pub wall_time_budget: Option<Duration>,
    /// Stop with [`ForwardError`] after this many accepted steps.
    pub step_budget: Option<u64>,
    /// Also record the forces (muscle outputs, controls) at every recorded row (one extra
    /// force evaluation per row).
    pub record_forces: bool,
}

impl Default for ForwardOptions {
    fn default() -> ForwardOptions {
        ForwardOptions {
            integrator: IntegratorSettings::forward_tool(),
            final_time: 1.0,
            wall_time_budget: None,
            step_budget: None,
            record_forces: true,
        }
    }
}

/// A state to start from: time, q and u in system layout, z in [`ForceSet::state_names`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialState {
    /// Time (s).
    pub time: f64,
    /// Generalized coordinates, system layout.
    pub q: Vec<f64>,
    /// Generalized speeds, system layout.
    pub u: Vec<f64>,
    /// Auxiliary (muscle) states.
    pub z: Vec<f64>,
}

/// Muscle outputs of one recorded row (ForceSet muscle order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleRecord {
    /// Tendon force = the tension the path carries (N).
    pub tendon_force: f64,
    /// Active fibre force (N).
    pub active_fiber_force: f64,
    /// Passive fibre force (elastic + damping, N).
    pub passive_fiber_force: f64,
    /// Fibre length (m).
    pub fiber_length: f64,
    /// Fibre velocity (m/s).
    pub fiber_velocity: f64,
    /// Clamped activation used for the forces.
    pub activation: f64,
    /// Path length (m).
    pub path_length: f64,
}

/// One recorded row.
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardRow {
    /// Time (s).
    pub time: f64,
    /// Coordinate values in [`Model::coordinates`] order (rad, m).
    pub q: Vec<f64>,
    /// Coordinate speeds in [`Model::coordinates`] order.
    pub u: Vec<f64>,
    /// Auxiliary states in [`ForceSet::state_names`] order.
    pub z: Vec<f64>,
    /// Controls per actuator slot (empty unless forces are recorded).
    pub controls: Vec<f64>,
    /// Muscle outputs (empty unless forces are recorded).
    pub muscles: Vec<MuscleRecord>,
    /// OpenSim's ForceReporter values at this row, in
    /// [`crate::forces::ForceSet::report_labels`] order (empty unless forces are recorded).
    pub forces: Vec<f64>,
}

/// Counters and timing of a run.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ForwardStats {
    /// Accepted integrator steps.
    pub steps: u64,
    /// Attempted steps (accepted + rejected).
    pub attempts: u64,
    /// System realizations by the integrator (Simbody's `getNumRealizations`; each evaluates
    /// the force set once — the count OpenSim's Manager logs as "function calls"). Recording
    /// forces evaluates them once more per row, outside this count.
    pub realizations: u64,
    /// Wall time of the integration (s).
    pub wall_time: f64,
    /// Simulated time reached (s).
    pub simulated_time: f64,
}

/// The trajectory of a run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ForwardResult {
    /// The rows, in time order (the initial state first).
    pub rows: Vec<ForwardRow>,
    /// Counters.
    pub stats: ForwardStats,
}

/// A failed run: what happened, when, the likely culprit, and the trajectory up to the last
/// good step.
#[derive(Debug, thiserror::Error)]
#[error(
    "forward simulation failed at t = {time} s: {message}{}",
    culprit_text(culprit)
)]
#[non_exhaustive]
pub struct ForwardError {
    /// Time reached (s).
    pub time: f64,
    /// What failed.
    pub message: String,
    /// The state that blew up / the likely cause, if one stands out.
    pub culprit: Option<String>,
    /// The trajectory up to the last good step.
    pub partial: Box<ForwardResult>,
}

fn culprit_text(c: &Option<String>) -> String {
    c.as_ref()
        .map(|c| format!("; likely culprit: {c}"))
        .unwrap_or_default()
}

/// A forward-dynamics simulator: the model, its forces and a Simbody system with the muscle
/// states. `Send`, not `Sync` (one per thread; building one costs about a millisecond).
pub struct Forward {
    model: Arc<Model>,
    forces: Arc<ForceSet>,
    system: System,
}

impl Forward {
    /// A simulator of `model` with `forces`.
    pub fn new(model: Arc<Model>, forces: Arc<ForceSet>) -> Result<Forward, SimbodyError> {
        let system = System::build_with_auxiliary(model.description(), forces.num_states())?;
        Ok(Forward {
            model,
            forces,
            system,
        })
    }

    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }
    /// The forces.
    pub fn forces(&self) -> &Arc<ForceSet> {
        &self.forces
    }
    /// The Simbody system (with the muscle states).
    pub fn system(&self) -> &System {
        &self.system
    }

    /// OpenSim's initial state at `time`: the assembled `posture` (a [`State`] whose q/u are
    /// set and assembled by the caller, e.g. `State::new` + `State::assemble` = `initSystem`),
    /// muscle activations = `activations[k]` (ForceSet muscle order; `None` ⇒ each muscle's
    /// `default_activation`), clamped to `[minimum_activation, 1]` as OpenSim's
    /// `setActivation` does, fibre lengths = the static equilibrium at those activations and
    /// the posture's path lengths when `equilibrate` (ForwardTool's `equilibrateMuscles`),
    /// else `default_fiber_length` clamped to the minimum. A muscle that ignores activation
    /// dynamics is equilibrated at its control at `time` (its activation is its excitation).
    pub fn initial_state(
        &self,
        posture: &mut State,
        time: f64,
        activations: Option<&[f64]>,
        equilibrate: bool,
        controls: &dyn ControlSource,
    ) -> Result<InitialState, ForwardError> {
        let fail = |message: String, culprit: Option<String>| ForwardError {
            time,
            message,
            culprit,
            partial: Box::default(),
        };
        posture
            .realize()
            .map_err(|e| fail(format!("realizing the initial posture: {e}"), None))?;
        let mut z = vec![0.0; self.forces.num_states()];
        let mut u0 = vec![0.0; self.forces.num_controls()];
        controls.controls(time, &mut u0);
        for (k, m) in self.forces.muscles.iter().enumerate() {
            let p = m.model.parameters();
            let a = if p.ignore_activation_dynamics {
                u0[m.control]
            } else {
                activations
                    .and_then(|a| a.get(k).copied())
                    .unwrap_or(p.default_activation)
            };
            if let Some(i) = m.activation_state {
                // OpenSim's setActivation clamps to [minimum_activation, 1]: a default of 0
                // starts the state at the minimum.
                z[i] = m.model.clamp_activation(a);
            }
            if let Some(i) = m.fiber_length_state {
                z[i] = if equilibrate {
                    let l = posture.path_length(m.path);
                    // Thelen's equilibrium uses the path's lengthening speed (Millard's is
                    // static and ignores it).
                    let v = if m.model.equilibrium_uses_speed() {
                        posture.lengthening_speed(m.path).map_err(|e| {
                            fail(
                                format!("lengthening speed of muscle '{}': {e}", m.name),
                                None,
                            )
                        })?
                    } else {
                        0.0
                    };
                    m.model
                        .equilibrium(a, l, v)
                        .map_err(|e| {
                            fail(
                                format!("fibre equilibrium of muscle '{}': {e}", m.name),
                                Some(format!("muscle '{}' (path length {l} m)", m.name)),
                            )
                        })?
                        .fiber_length()
                        .unwrap_or(p.default_fiber_length)
                } else {
                    m.model.initial_fiber_length()
                };
            }
        }
        Ok(InitialState {
            time,
            // System layout (the getters give coordinate order).
            q: posture.q.clone(),
            u: posture.u.clone(),
            z,
        })
    }

    /// Integrates from `initial` to `options.final_time` with `controls`. `progress` is
    /// called after every accepted step with the time reached.
    pub fn run(
        &self,
        initial: &InitialState,
        controls: &dyn ControlSource,
        options: &ForwardOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<ForwardResult, ForwardError> {
        let started = Instant::now();
        let mut result = ForwardResult::default();
        let mut ws = ForceWorkspace::new(&self.model, &self.forces);
        let sys = &self.system;
        let fail_early = |message: String| ForwardError {
            time: initial.time,
            message,
            culprit: None,
            partial: Box::default(),
        };
        if options.final_time.is_nan() || options.final_time <= initial.time {
            return Err(fail_early(format!(
                "final time {} s is not after the initial time {} s",
                options.final_time, initial.time
            )));
        }
        let mut st = self
            .sim_state(initial)
            .map_err(|e| fail_early(format!("setting the initial state: {e}")))?;
        let settings = IntegratorSettings {
            final_time: Some(options.final_time),
            ..options.integrator
        };
        let mut integ = Integrator::new(sys, &settings).map_err(|e| fail_early(e.to_string()))?;
        {
            let mut force = ModelForces {
                model: &self.model,
                forces: &self.forces,
                controls,
                workspace: &mut ws,
            };
            integ
                .initialize(&st, &mut force)
                .map_err(|e| fail_early(e.to_string()))?;
        }
        let mut rec = Recorder::new(self, options.record_forces);
        let finish_err =
            |result: ForwardResult, time: f64, message: String, row: Option<&[f64]>| {
                let culprit = self.diagnose(&result, row);
                ForwardError {
                    time,
                    message,
                    culprit,
                    partial: Box::new(result),
                }
            };
        if let Err(e) = self.record(&mut rec, &integ, &mut st, controls, &mut ws, &mut result) {
            return Err(finish_err(result, initial.time, e.to_string(), None));
        }
        let mut last_time = initial.time;
        loop {
            let status = {
                let mut force = ModelForces {
                    model: &self.model,
                    forces: &self.forces,
                    controls,
                    workspace: &mut ws,
                };
                integ.step_to(options.final_time, &mut force)
            };
            let now = integ.time();
            result.stats = self.stats(&integ, started);
            let status = match status {
                Ok(s) => s,
                Err(e) => return Err(finish_err(result, now, e.to_string(), None)),
            };
            if now > last_time {
                if let Err(e) =
                    self.record(&mut rec, &integ, &mut st, controls, &mut ws, &mut result)
                {
                    let bad = rec.last_raw.clone();
                    return Err(finish_err(result, now, e.to_string(), Some(&bad)));
                }
                last_time = now;
                progress(now);
            }
            match (integ.termination_reason(), status) {
                (Some(TerminationReason::ReachedFinalTime), _) => break,
                // CPodes returns ReachedReportTime at the final time without ending the
                // simulation; OpenSim's Manager stops on that status (another stepTo spins).
                (None, StepStatus::ReachedReportTime) if now >= options.final_time => break,
                (Some(r), _) => {
                    return Err(finish_err(
                        result,
                        now,
                        format!("the integrator ended the simulation: {r:?}"),
                        None,
                    ))
                }
                (None, StepStatus::EndOfSimulation) => {
                    return Err(finish_err(
                        result,
                        now,
                        "end of simulation without a termination reason".into(),
                        None,
                    ))
                }
                _ => {}
            }
            if let Some(b) = options.step_budget {
                if result.stats.steps >= b {
                    return Err(finish_err(
                        result,
                        now,
                        format!("step budget of {b} accepted steps exhausted"),
                        None,
                    ));
                }
            }
            if let Some(b) = options.wall_time_budget {
                if started.elapsed() > b {
                    return Err(finish_err(
                        result,
                        now,
                        format!("wall-time budget of {:.3} s exhausted", b.as_secs_f64()),
                        None,
                    ));
                }
            }
        }
        result.stats = self.stats(&integ, started);
        Ok(result)
    }

    fn stats(&self, integ: &Integrator<'_>, started: Instant) -> ForwardStats {
        let s = integ.stats();
        ForwardStats {
            steps: s.steps_taken,
            attempts: s.steps_attempted,
            realizations: s.realizations,
            wall_time: started.elapsed().as_secs_f64(),
            simulated_time: integ.time(),
        }
    }

    /// Names the state that looks responsible for a failure: a non-finite value in the
    /// offending raw state (`raw` = q, u, z in system layout), else the coordinate furthest
    /// outside its range, or the muscle whose fibre is at its minimum length, in the last
    /// good row.
    fn diagnose(&self, result: &ForwardResult, raw: Option<&[f64]>) -> Option<String> {
        let coords = self.model.coordinates();
        let names = self.forces.state_names();
        if let Some(raw) = raw {
            let (nq, nu) = (self.model.nq(), self.model.nu());
            for c in coords {
                if !raw[c.q_index].is_finite() {
                    return Some(format!("coordinate '{}' became {}", c.name, raw[c.q_index]));
                }
                if !raw[nq + c.u_index].is_finite() {
                    return Some(format!(
                        "speed of coordinate '{}' became {}",
                        c.name,
                        raw[nq + c.u_index]
                    ));
                }
            }
            for (k, n) in names.iter().enumerate() {
                let v = raw[nq + nu + k];
                if !v.is_finite() {
                    return Some(format!("state {n} became {v}"));
                }
            }
        }
        let row = result.rows.last()?;
        let mut worst: Option<(f64, String)> = None;
        for (i, c) in coords.iter().enumerate() {
            let q = row.q[i];
            let [lo, hi] = c.range;
            let out = (lo - q).max(q - hi);
            if out > 0.0 && worst.as_ref().is_none_or(|w| out > w.0) {
                worst = Some((
                    out,
                    format!(
                        "coordinate '{}' = {q} is {out} outside its range [{lo}, {hi}]",
                        c.name
                    ),
                ));
            }
        }
        if let Some((_, w)) = worst {
            return Some(w);
        }
        for m in &self.forces.muscles {
            if let Some(i) = m.fiber_length_state {
                let l = row.z[i];
                if l <= m.model.min_fiber_length() * (1.0 + 1e-9) {
                    return Some(format!(
                        "muscle '{}': fibre at its minimum length ({l} m)",
                        m.name
                    ));
                }
            }
        }
        None
    }
}

/// Buffers of the row recorder.
struct Recorder {
    q: Vec<f64>,
    u: Vec<f64>,
    z: Vec<f64>,
    record_forces: bool,
    /// q, u, z (system layout) of the last state looked at, for diagnosis.
    last_raw: Vec<f64>,
}

impl Recorder {
    fn new(f: &Forward, record_forces: bool) -> Recorder {
        let (nq, nu, nz) = (f.model.nq(), f.model.nu(), f.forces.num_states());
        Recorder {
            q: vec![0.0; nq],
            u: vec![0.0; nu],
            z: vec![0.0; nz],
            record_forces,
            last_raw: vec![],
        }
    }
}

impl Forward {
    /// Appends the integrator's current state as a row (checking it is finite) and, if asked,
    /// the forces at that state.
    fn record(
        &self,
        rec: &mut Recorder,
        integ: &Integrator<'_>,
        st: &mut SimState,
        controls: &dyn ControlSource,
        ws: &mut ForceWorkspace,
        result: &mut ForwardResult,
    ) -> Result<(), SimbodyError> {
        let sys = &self.system;
        integ.state(st)?;
        st.q(&mut rec.q)?;
        st.u(&mut rec.u)?;
        sys.z(st, &mut rec.z)?;
        rec.last_raw.clear();
        rec.last_raw.extend_from_slice(&rec.q);
        rec.last_raw.extend_from_slice(&rec.u);
        rec.last_raw.extend_from_slice(&rec.z);
        if rec.last_raw.iter().any(|v| !v.is_finite()) {
            return Err(SimbodyError::new(format!(
                "non-finite state at t = {} s",
                st.time()
            )));
        }
        let coords = self.model.coordinates();
        let mut row = ForwardRow {
            time: st.time(),
            q: coords.iter().map(|c| rec.q[c.q_index]).collect(),
            u: coords.iter().map(|c| rec.u[c.u_index]).collect(),
            z: rec.z.clone(),
            controls: vec![],
            muscles: vec![],
            forces: vec![],
        };
        if rec.record_forces {
            row.muscles = self.evaluate_records(st, controls, ws)?;
            row.controls = ws.controls.clone();
            if !ws.contact_body_forces.is_empty() {
                sys.contact_body_forces(st, &mut ws.contact_body_forces)?;
            }
            row.forces = super::model_forces::report_values(&self.forces, ws, &rec.q, &rec.u);
        }
        result.rows.push(row);
        Ok(())
    }

    /// One force evaluation at `st` (realized here to Velocity) and the muscle outputs it gives;
    /// `ws` then holds the controls and path quantities of that evaluation.
    pub(crate) fn evaluate_records(
        &self,
        st: &mut SimState,
        controls: &dyn ControlSource,
        ws: &mut ForceWorkspace,
    ) -> Result<Vec<MuscleRecord>, SimbodyError> {
        let sys = &self.system;
        let (nq, nu, nz, nb) = (sys.nq(), sys.nu(), sys.num_auxiliary(), sys.num_bodies());
        let (mut q, mut u, mut z) = (vec![0.0; nq], vec![0.0; nu], vec![0.0; nz]);
        let (mut transforms, mut velocities) = (vec![0.0; 12 * nb], vec![0.0; 6 * nb]);
        let (mut body_forces, mut mobility_forces, mut zdot) =
            (vec![0.0; 6 * nb], vec![0.0; nu], vec![0.0; nz]);
        st.q(&mut q)?;
        st.u(&mut u)?;
        sys.z(st, &mut z)?;
        sys.realize(st, Stage::Velocity)?;
        sys.body_transforms(st, &mut transforms)?;
        sys.body_velocities(st, &mut velocities)?;
        let input = ForceInput {
            time: st.time(),
            q: &q,
            u: &u,
            transforms: &transforms,
            velocities: &velocities,
            z: &z,
        };
        let mut out = ForceOutput {
            body_forces: &mut body_forces,
            mobility_forces: &mut mobility_forces,
            zdot: &mut zdot,
        };
        ModelForces {
            model: &self.model,
            forces: &self.forces,
            controls,
            workspace: ws,
        }
        .evaluate(&input, &mut out)?;
        Ok(self
            .forces
            .muscles
            .iter()
            .zip(&ws.muscles)
            .map(|(m, e)| match e {
                Some(e) => MuscleRecord {
                    tendon_force: e.dynamics.tendon_force,
                    active_fiber_force: e.dynamics.active_fiber_force,
                    passive_fiber_force: e.dynamics.passive_fiber_force,
                    fiber_length: e.length.fiber_length,
                    fiber_velocity: e.velocity.fiber_velocity,
                    activation: e.dynamics.activation,
                    path_length: ws.lengths[m.path],
                },
                None => MuscleRecord {
                    tendon_force: 0.0,
                    active_fiber_force: 0.0,
                    passive_fiber_force: 0.0,
                    fiber_length: f64::NAN,
                    fiber_velocity: 0.0,
                    activation: f64::NAN,
                    path_length: ws.lengths[m.path],
                },
            })
            .collect())
    }
}
