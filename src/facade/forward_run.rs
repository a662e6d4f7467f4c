//! [`ForwardRun`]: one forward-dynamics run of a [`Simulator`], set up by name — excitations
//! and controls (constants, sample tables, closures, OpenSim controls files), initial values,
//! locked and prescribed coordinates, integrator and accuracy, budgets, a progress callback —
//! then run to its final time into a [`Trajectory`].
//!
//! The run is described by a `handsim-forward-setup-1` [`ForwardSetup`] (the same data a setup
//! file holds, validated by the same rules and recorded in `summary.json`), so a run built in
//! code and one read from a file do exactly the same thing as OpenSim's ForwardTool.
//!
//! Controls: each actuator has at most one source — a `PrescribedController` of the model file,
//! a constant excitation, a named table or closure, or a column of a controls file; muscles
//! with none get the default excitation, other actuators 0. A slot-order source given with [`ForwardRun::controls`] is added on top
//! (OpenSim's controllers add).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use handsim_functions::{Function, Knots};

use super::error::{Error, Result, SimulationFailure};
use super::model_controllers::ModelControls;
use super::setup_json::{kink_hint, setup_json};
use super::simulator::{OpenOptions, Simulator};
use super::trajectory::Trajectory;
use crate::dynamics::setup::{DefaultActivation, SetupFunction};
use crate::dynamics::{
    ControlSetControls, ControlSource, Forward, ForwardOptions, ForwardResult, ForwardRow,
    ForwardSetup, InitialState, Reactions, TabulatedControls, SETUP_SCHEMA,
};
use crate::forces::ForceSet;
use crate::State;

/// The initial activation of the muscles (before [`ForwardRun::activation`] overrides).
#[derive(Clone, Debug, PartialEq, Default)]
#[non_exhaustive]
pub enum InitialActivation {
    /// Each muscle's `default_activation` from the file (ForwardTool's behaviour).
    #[default]
    Model,
    /// Each muscle starts at its own constant excitation.
    Excitation,
    /// The same value for every muscle.
    Value(f64),
}

/// A control as a function of time (s).
type TimeFunction<'a> = Box<dyn Fn(f64) -> f64 + Send + 'a>;

/// A time-varying control of one actuator, by name.
enum NamedControl<'a> {
    /// (time s, value) samples, linear in between, constant outside.
    Samples(Vec<(f64, f64)>),
    /// A function of time.
    Function(TimeFunction<'a>),
}

/// A coordinate to prescribe from a column of a motion file.
struct PrescribedFile {
    coordinate: String,
    file: PathBuf,
}

/// A forward run being set up; [`ForwardRun::run`] runs it. Setters take names; a name the
/// model does not have is reported (with the names it does have) when the run is prepared,
/// never a panic.
///
/// ```
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/models/finger/finger.osim");
/// let sim = handsim::Simulator::from_file(file)?;
/// let result = sim
///     .forward()
///     .excitation("FDP", 0.6)
///     .excitation_fn("FDS", |t| 0.4 * (t / 0.01).min(1.0)) // ramp over 10 ms
///     .lock("mcp_abduction")
///     .accuracy(1e-4)
///     .final_time(0.005)
///     .run()?;
/// let pip = result.coordinate("pip_flexion")?;
/// assert_eq!(pip.len(), result.times().len());
/// # Ok::<(), handsim::Error>(())
/// ```
pub struct ForwardRun<'a> {
    sim: Simulator,
    setup: ForwardSetup,
    named: Vec<(String, NamedControl<'a>)>,
    controls_file: Option<PathBuf>,
    custom: Option<Box<dyn ControlSource + 'a>>,
    prescribed_files: Vec<PrescribedFile>,
    step_budget: Option<u64>,
    wall_time_budget: Option<Duration>,
    record_forces: bool,
    record_reactions: bool,
    progress: Option<Box<dyn FnMut(f64) + 'a>>,
}

impl Simulator {
    /// A forward run of this model with ForwardTool's defaults: RK-Merson, accuracy 1e-5,
    /// from t = 0, muscles at their default activation and equilibrated, no excitation. Set at
    /// least [`ForwardRun::final_time`].
    pub fn forward<'a>(&self) -> ForwardRun<'a> {
        self.forward_setup(ForwardSetup {
            schema: SETUP_SCHEMA.into(),
            description: "handsim facade run".into(),
            model: self.label().to_string(),
            integrator: "RungeKuttaMerson".into(),
            accuracy: 1e-5,
            min_step: None,
            max_step: None,
            step_limit: None,
            initial_time: 0.0,
            final_time: f64::NAN,
            initial_values: BTreeMap::new(),
            initial_speeds: BTreeMap::new(),
            locked: vec![],
            prescribed: BTreeMap::new(),
            excitations: BTreeMap::new(),
            default_excitation: 0.0,
            default_activation: DefaultActivation::Rule("model".into()),
            activation_overrides: BTreeMap::new(),
            equilibrate_muscles: true,
            report: "every_internal_step".into(),
        })
    }

    /// A forward run of this model as `setup` describes it (its `model` field is only
    /// recorded; the run uses this simulator's model).
    pub fn forward_setup<'a>(&self, setup: ForwardSetup) -> ForwardRun<'a> {
        ForwardRun {
            sim: self.clone(),
            setup,
            named: vec![],
            controls_file: None,
            custom: None,
            prescribed_files: vec![],
            step_budget: None,
            wall_time_budget: None,
            record_forces: true,
            record_reactions: false,
            progress: None,
        }
    }
}

impl<'a> ForwardRun<'a> {
    /// The run of a `handsim-forward-setup-1` file, its model read from `models_dir` (unless
    /// the setup's path is absolute) with `options`.
    pub fn from_setup_file(
        setup: impl AsRef<Path>,
        models_dir: impl AsRef<Path>,
        options: &OpenOptions,
    ) -> Result<ForwardRun<'a>> {
        let setup = ForwardSetup::from_file(setup)?;
        let sim = Simulator::open(setup.model_path(models_dir.as_ref()), options)?;
        Ok(sim.forward_setup(setup))
    }

    /// The setup as described so far (recorded in `summary.json`).
    pub fn setup(&self) -> &ForwardSetup {
        &self.setup
    }
    /// The simulator this run uses.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The setup's description, recorded in `summary.json` (default "handsim facade run").
    pub fn description(mut self, text: &str) -> Self {
        self.setup.description = text.to_string();
        self
    }

    /// Constant excitation (control) of muscle `muscle`.
    pub fn excitation(mut self, muscle: &str, value: f64) -> Self {
        self.setup.excitations.insert(muscle.to_string(), value);
        self
    }
    /// Excitation of muscles given no control (default 0).
    pub fn default_excitation(mut self, value: f64) -> Self {
        self.setup.default_excitation = value;
        self
    }
    /// Control of actuator `name` from (time s, value) samples: linear in between, held
    /// constant outside (OpenSim's PrescribedController with a controls file).
    pub fn excitation_samples(mut self, name: &str, times: &[f64], values: &[f64]) -> Self {
        let samples = times.iter().copied().zip(values.iter().copied()).collect();
        if times.len() != values.len() {
            // Reported when prepared: an empty table is refused with its name.
            self.named
                .push((name.to_string(), NamedControl::Samples(vec![])));
        } else {
            self.named
                .push((name.to_string(), NamedControl::Samples(samples)));
        }
        self
    }
    /// Control of actuator `name` as a function of time (s). It must depend on time only:
    /// the integrator evaluates trial times out of order.
    pub fn excitation_fn(mut self, name: &str, f: impl Fn(f64) -> f64 + Send + 'a) -> Self {
        self.named
            .push((name.to_string(), NamedControl::Function(Box::new(f))));
        self
    }
    /// Controls from a file: a table (`.sto`/`.mot`, one column per actuator by name or
    /// `/forceset/<name>` path, linear in time, constant outside) or an OpenSim ControlSet
    /// (`.xml`, ControlLinear `<actuator>.excitation`).
    pub fn controls_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.controls_file = Some(file.into());
        self
    }
    /// A control source in actuator-slot order ([`ForceSet::actuators`]), added to the
    /// named controls: e.g. a closure `|t, out: &mut [f64]| out[k] += ...`.
    pub fn controls(mut self, source: impl ControlSource + 'a) -> Self {
        self.custom = Some(Box::new(source));
        self
    }

    /// Initial activation rule of the muscles.
    pub fn initial_activation(mut self, rule: InitialActivation) -> Self {
        self.setup.default_activation = match rule {
            InitialActivation::Model => DefaultActivation::Rule("model".into()),
            InitialActivation::Excitation => DefaultActivation::Rule("excitation".into()),
            InitialActivation::Value(v) => DefaultActivation::Value(v),
        };
        self
    }
    /// Initial activation of muscle `muscle` (overrides the rule).
    pub fn activation(mut self, muscle: &str, value: f64) -> Self {
        self.setup
            .activation_overrides
            .insert(muscle.to_string(), value);
        self
    }
    /// Equilibrate the muscle fibres at the initial state (default true, as ForwardTool).
    pub fn equilibrate_muscles(mut self, yes: bool) -> Self {
        self.setup.equilibrate_muscles = yes;
        self
    }

    /// Initial value of coordinate `coordinate` (rad or m).
    pub fn initial_value(mut self, coordinate: &str, value: f64) -> Self {
        self.setup
            .initial_values
            .insert(coordinate.to_string(), value);
        self
    }
    /// Initial speed of coordinate `coordinate` (rad/s or m/s).
    pub fn initial_speed(mut self, coordinate: &str, value: f64) -> Self {
        self.setup
            .initial_speeds
            .insert(coordinate.to_string(), value);
        self
    }
    /// Locks coordinate `coordinate` at its initial value.
    pub fn lock(mut self, coordinate: &str) -> Self {
        if !self.setup.locked.iter().any(|c| c == coordinate) {
            self.setup.locked.push(coordinate.to_string());
        }
        self
    }
    /// Prescribes coordinate `coordinate` as a function of time (use a smooth one, e.g. a
    /// `StepFunction`: the integrator cannot step past a jump in the prescribed speed).
    pub fn prescribe(mut self, coordinate: &str, function: SetupFunction) -> Self {
        self.setup
            .prescribed
            .insert(coordinate.to_string(), function);
        self
    }
    /// Prescribes coordinate `coordinate` from the column of that name of a motion file
    /// (degrees converted for rotational coordinates when the file says `inDegrees=yes`),
    /// interpolated as OpenSim's tools interpolate motion data: an interpolating quintic
    /// `GCVSpline` through the samples ([`SetupFunction::from_samples`]), recorded in the setup
    /// as that function so the OpenSim oracle builds the same one.
    pub fn prescribe_from_file(mut self, coordinate: &str, file: impl Into<PathBuf>) -> Self {
        self.prescribed_files.push(PrescribedFile {
            coordinate: coordinate.to_string(),
            file: file.into(),
        });
        self
    }

    /// Initial time (s, default 0).
    pub fn initial_time(mut self, t: f64) -> Self {
        self.setup.initial_time = t;
        self
    }
    /// Final time (s); required.
    pub fn final_time(mut self, t: f64) -> Self {
        self.setup.final_time = t;
        self
    }
    /// Integrator, by OpenSim's `Manager::IntegratorMethod` name (`RungeKuttaMerson`,
    /// `RungeKuttaFeldberg`, `RungeKutta2`, `RungeKutta3`, `ExplicitEuler`,
    /// `SemiExplicitEuler2`, `Verlet`, `CPodes`).
    pub fn integrator(mut self, name: &str) -> Self {
        self.setup.integrator = name.to_string();
        self
    }
    /// Integrator accuracy (default 1e-5).
    pub fn accuracy(mut self, accuracy: f64) -> Self {
        self.setup.accuracy = accuracy;
        self
    }
    /// Smallest step (s).
    pub fn min_step(mut self, dt: f64) -> Self {
        self.setup.min_step = Some(dt);
        self
    }
    /// Largest step (s).
    pub fn max_step(mut self, dt: f64) -> Self {
        self.setup.max_step = Some(dt);
        self
    }
    /// Stop (as a failure, with the partial trajectory) after `steps` accepted steps.
    pub fn max_steps(mut self, steps: u64) -> Self {
        self.step_budget = Some(steps);
        self
    }
    /// Stop (as a failure, with the partial trajectory) after `limit` of wall time.
    pub fn max_wall_time(mut self, limit: Duration) -> Self {
        self.wall_time_budget = Some(limit);
        self
    }
    /// Record forces (muscle outputs, controls, ForceReporter values) at every row (default
    /// true; one extra force evaluation per row).
    pub fn record_forces(mut self, yes: bool) -> Self {
        self.record_forces = yes;
        self
    }
    /// Record the reaction loads of every joint and constraint at every row (default false;
    /// one realization to accelerations per row after the run), read with
    /// [`Trajectory::reactions`], [`Trajectory::joint_reaction`] and
    /// [`Trajectory::constraint_reaction`].
    pub fn record_reactions(mut self, yes: bool) -> Self {
        self.record_reactions = yes;
        self
    }
    /// Called after every accepted step with the time reached (s).
    pub fn progress(mut self, f: impl FnMut(f64) + 'a) -> Self {
        self.progress = Some(Box::new(f));
        self
    }

    /// Runs to the final time.
    pub fn run(self) -> Result<Trajectory> {
        self.prepare()?.run()
    }

    /// Checks the setup, builds what the run needs (a variant of the model if coordinates are
    /// locked, prescribed or given initial values), assembles and equilibrates: ready to
    /// [`ReadyRun::run`] (whose timing then excludes all of this).
    pub fn prepare(mut self) -> Result<ReadyRun<'a>> {
        self.resolve_prescribed_files()?;
        let setup = validated(&self.setup)?;
        self.check_names(&setup)?;
        let changes_model = !(setup.initial_values.is_empty()
            && setup.initial_speeds.is_empty()
            && setup.locked.is_empty()
            && setup.prescribed.is_empty());
        let sim = if changes_model {
            let mut osim = self.sim.osim().clone();
            setup.apply(&mut osim).map_err(|message| {
                Error::Setup(crate::dynamics::SetupError {
                    file: self.sim.label().to_string(),
                    message,
                })
            })?;
            Simulator::from_osim(osim, self.sim.label(), self.sim.options())?
        } else {
            self.sim.clone()
        };
        let forces = Arc::clone(sim.forces()?);
        let model = Arc::clone(sim.model());
        let state_err = |source: crate::model::StateError| Error::State {
            model: sim.label().to_string(),
            source,
        };
        let controls = self.run_controls(&sim, &forces, &setup)?;
        let forward = Forward::new(Arc::clone(&model), Arc::clone(&forces))
            .map_err(|e| state_err(e.into()))?;
        let mut st = State::new(Arc::clone(&model)).map_err(state_err)?;
        st.set_time(setup.initial_time);
        st.assemble().map_err(state_err)?;
        let activations = initial_activations(&setup, &forces);
        let initial = forward
            .initial_state(
                &mut st,
                setup.initial_time,
                Some(&activations),
                setup.equilibrate_muscles,
                &controls,
            )
            .map_err(|e| {
                let message = e.to_string();
                failure(&sim, &setup, e, message)
            })?;
        let mut options = setup.options();
        options.step_budget = self.step_budget;
        options.wall_time_budget = self.wall_time_budget;
        options.record_forces = self.record_forces;
        Ok(ReadyRun {
            sim,
            setup,
            forward,
            initial,
            controls,
            options,
            record_reactions: self.record_reactions,
            progress: self.progress,
        })
    }

    /// Turns every `prescribe_from_file` into a prescribed function of the setup.
    fn resolve_prescribed_files(&mut self) -> Result<()> {
        for p in std::mem::take(&mut self.prescribed_files) {
            let i = self.sim.coordinate_index(&p.coordinate)?;
            let rotational = self.sim.model().coordinates()[i].motion_type
                == handsim_osim::MotionType::Rotational;
            let table = handsim_storage::read_file(&p.file)
                .map_err(|e| Error::Input(format!("prescribing {}: {e}", p.coordinate)))?;
            let values = table.column_by_name(&p.coordinate).map_err(|e| {
                Error::Input(format!(
                    "prescribing {} from {}: {e}",
                    p.coordinate,
                    p.file.display()
                ))
            })?;
            let scale = if table.in_degrees() && rotational {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            let y: Vec<f64> = values.iter().map(|v| v * scale).collect();
            let f = SetupFunction::from_samples(table.times().to_vec(), y);
            self.setup.prescribed.insert(p.coordinate, f);
        }
        Ok(())
    }

    /// Every coordinate and muscle name of the setup is in the model.
    fn check_names(&self, setup: &ForwardSetup) -> Result<()> {
        let coordinates = setup
            .initial_values
            .keys()
            .chain(setup.initial_speeds.keys())
            .chain(setup.prescribed.keys())
            .chain(setup.locked.iter());
        for c in coordinates {
            self.sim.coordinate_index(c)?;
        }
        for m in setup
            .excitations
            .keys()
            .chain(setup.activation_overrides.keys())
        {
            self.sim.muscle_path(m)?;
        }
        Ok(())
    }

    /// The run's controls: constants, named tables and closures, the controls file, the
    /// slot-order source.
    fn run_controls(
        &mut self,
        sim: &Simulator,
        forces: &ForceSet,
        setup: &ForwardSetup,
    ) -> Result<RunControls<'a>> {
        let slot = |name: &str| {
            forces.control_index(name).ok_or_else(|| {
                sim.unknown(
                    "actuator",
                    name,
                    forces.actuators().iter().map(|a| a.name.as_str()),
                )
            })
        };
        let n = forces.num_controls();
        let mut owner: Vec<Option<&'static str>> = vec![None; n];
        // The model's own controllers come first: a second source for one of their actuators
        // is refused like any other double control.
        let model = ModelControls::new(sim.osim(), forces)?;
        for (k, _) in &model.functions {
            claim(
                &mut owner,
                *k,
                "the model's PrescribedController",
                &forces.actuators()[*k].name,
            )?;
        }
        let mut named = Vec::new();
        for (name, c) in std::mem::take(&mut self.named) {
            let k = slot(&name)?;
            claim(&mut owner, k, "a named control", &name)?;
            let source: TimeFunction<'a> = match c {
                NamedControl::Function(f) => f,
                NamedControl::Samples(samples) => Box::new(samples_function(&name, samples)?),
            };
            named.push((k, source));
        }
        let file: Option<Box<dyn ControlSource + 'a>> = match self.controls_file.take() {
            None => None,
            Some(file) => {
                let source: Box<dyn ControlSource> = if file
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("xml"))
                {
                    let c = ControlSetControls::from_file(&file, forces).map_err(Error::Input)?;
                    for (k, _) in c.columns() {
                        claim(
                            &mut owner,
                            *k,
                            "the controls file",
                            &forces.actuators()[*k].name,
                        )?;
                    }
                    Box::new(c)
                } else {
                    let (c, slots) = table_controls(forces, &file)?;
                    for k in slots {
                        claim(
                            &mut owner,
                            k,
                            "the controls file",
                            &forces.actuators()[k].name,
                        )?;
                    }
                    Box::new(c)
                };
                Some(source)
            }
        };
        let osim = sim.osim();
        let mut constant = vec![0.0; n];
        for (k, a) in forces.actuators().iter().enumerate() {
            let given = setup.excitations.get(&a.name);
            if let Some(v) = given {
                claim(&mut owner, k, "a constant excitation", &a.name)?;
                constant[k] = *v;
            } else if owner[k].is_none() && osim.forces[a.force].is_muscle() {
                constant[k] = setup.default_excitation;
            }
        }
        Ok(RunControls {
            constant,
            model,
            named,
            file,
            custom: self.custom.take(),
        })
    }
}

/// Marks actuator slot `k` as controlled by `by`; a second source for it is an error.
fn claim(owner: &mut [Option<&'static str>], k: usize, by: &'static str, name: &str) -> Result<()> {
    if let Some(other) = owner[k] {
        return Err(Error::Input(format!(
            "actuator {name:?} is controlled twice (by {other} and by {by})"
        )));
    }
    owner[k] = Some(by);
    Ok(())
}

/// A setup as the JSON reader accepts it (one set of rules for files and builders).
fn validated(setup: &ForwardSetup) -> Result<ForwardSetup> {
    if setup.final_time.is_nan() {
        return Err(Error::Input(
            "forward run: no final time (call .final_time(t))".into(),
        ));
    }
    let text = setup_json(setup).to_string();
    Ok(ForwardSetup::from_json(&text, &setup.model)?)
}

/// The initial activation of each muscle (ForceSet order) the setup asks for.
fn initial_activations(setup: &ForwardSetup, forces: &ForceSet) -> Vec<f64> {
    forces
        .muscles()
        .iter()
        .map(|m| {
            if let Some(a) = setup.activation_overrides.get(&m.name) {
                return *a;
            }
            match &setup.default_activation {
                DefaultActivation::Value(a) => *a,
                DefaultActivation::Rule(r) if r == "excitation" => setup.excitation_of(&m.name),
                DefaultActivation::Rule(_) => m.model.parameters().default_activation,
            }
        })
        .collect()
}

/// A failed run's error, with the partial trajectory.
fn failure(
    sim: &Simulator,
    setup: &ForwardSetup,
    e: crate::dynamics::ForwardError,
    display: String,
) -> Error {
    let hint = kink_hint(setup, e.time);
    let culprit = e
        .culprit
        .as_ref()
        .map(|c| format!("; likely culprit: {c}"))
        .unwrap_or_default();
    let full = format!("{display}{hint}");
    Error::Simulation(Box::new(SimulationFailure {
        time: e.time,
        message: format!("{}{culprit}{hint}", e.message),
        culprit: e.culprit,
        partial: Trajectory::new(sim.clone(), setup.clone(), *e.partial, Some(full)),
    }))
}

/// A linear function through `samples`, constant outside them.
fn samples_function(name: &str, samples: Vec<(f64, f64)>) -> Result<impl Fn(f64) -> f64> {
    if samples.is_empty() {
        return Err(Error::Input(format!(
            "control of {name:?}: no samples (times and values must have the same, non-zero length)"
        )));
    }
    if samples.iter().any(|s| !s.0.is_finite() || !s.1.is_finite())
        || samples.windows(2).any(|w| w[1].0 <= w[0].0)
    {
        return Err(Error::Input(format!(
            "control of {name:?}: times must be finite and increase strictly, values finite"
        )));
    }
    let f = if samples.len() == 1 {
        Function::Constant(samples[0].1)
    } else {
        let (x, y): (Vec<f64>, Vec<f64>) = samples.into_iter().unzip();
        Function::PiecewiseLinear(Knots { x, y })
    };
    Ok(move |t: f64| {
        let t = match &f {
            Function::PiecewiseLinear(k) => t.clamp(k.x[0], k.x[k.x.len() - 1]),
            _ => t,
        };
        f.value1(t)
    })
}

/// Controls from a table: columns matched to actuators by name or by `/forceset/<name>` path;
/// also the slots it controls.
fn table_controls(forces: &ForceSet, file: &Path) -> Result<(TabulatedControls, Vec<usize>)> {
    let table = handsim_storage::read_file(file).map_err(|e| Error::Input(e.to_string()))?;
    let mut columns = Vec::new();
    let mut slots = Vec::new();
    for (j, label) in table.labels().iter().enumerate() {
        let name = label
            .strip_prefix("/forceset/")
            .unwrap_or(label)
            .trim_end_matches("/control");
        let slot = forces.control_index(name).ok_or_else(|| {
            Error::Input(format!(
                "{}: column {label:?} names no actuator of the model",
                file.display()
            ))
        })?;
        let values = table.column(j).unwrap_or_default();
        columns.push((slot, table.times().iter().copied().zip(values).collect()));
        slots.push(slot);
    }
    let controls = TabulatedControls::new(columns)
        .map_err(|e| Error::Input(format!("{}: {e}", file.display())))?;
    Ok((controls, slots))
}

/// The controls of one run (see the module documentation for how they combine).
struct RunControls<'a> {
    constant: Vec<f64>,
    model: ModelControls,
    named: Vec<(usize, TimeFunction<'a>)>,
    file: Option<Box<dyn ControlSource + 'a>>,
    custom: Option<Box<dyn ControlSource + 'a>>,
}

impl ControlSource for RunControls<'_> {
    fn controls(&self, t: f64, out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(&self.constant) {
            *o += v;
        }
        self.model.add(t, out);
        for (k, f) in &self.named {
            if let Some(o) = out.get_mut(*k) {
                *o += f(t);
            }
        }
        if let Some(c) = &self.file {
            c.controls(t, out);
        }
        if let Some(c) = &self.custom {
            c.controls(t, out);
        }
    }
}

/// A forward run built, assembled and equilibrated, ready to integrate.
pub struct ReadyRun<'a> {
    sim: Simulator,
    setup: ForwardSetup,
    forward: Forward,
    initial: InitialState,
    controls: RunControls<'a>,
    options: ForwardOptions,
    record_reactions: bool,
    progress: Option<Box<dyn FnMut(f64) + 'a>>,
}

impl ReadyRun<'_> {
    /// The simulator the run uses (a variant of the one it was set up on if coordinates are
    /// locked, prescribed or given initial values).
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
    /// The validated setup.
    pub fn setup(&self) -> &ForwardSetup {
        &self.setup
    }
    /// The initial state (assembled, muscles equilibrated if asked).
    pub fn initial_state(&self) -> &InitialState {
        &self.initial
    }

    /// Integrates to the final time. A failure is [`Error::Simulation`], which keeps the
    /// trajectory up to the last good step ([`Error::partial`]).
    pub fn run(mut self) -> Result<Trajectory> {
        let mut none = |_: f64| {};
        let progress: &mut dyn FnMut(f64) = match &mut self.progress {
            Some(p) => p.as_mut(),
            None => &mut none,
        };
        match self
            .forward
            .run(&self.initial, &self.controls, &self.options, progress)
        {
            Ok(result) => {
                let reactions = self.reactions(&result)?;
                let trajectory =
                    Trajectory::new(self.sim.clone(), self.setup.clone(), result, None);
                Ok(trajectory.with_reactions(reactions))
            }
            Err(e) => {
                let display = e.to_string();
                Err(failure(&self.sim, &self.setup, e, display))
            }
        }
    }

    /// The reaction loads at every row of `result`, if asked for (else none).
    fn reactions(&self, result: &ForwardResult) -> Result<Vec<Reactions>> {
        if !self.record_reactions {
            return Ok(vec![]);
        }
        let model = self.sim.model();
        let mut state = self.initial.clone();
        result
            .rows
            .iter()
            .map(|row| {
                row_state(model, row, &mut state);
                self.forward
                    .reactions(&state, &self.controls)
                    .map_err(|e| Error::State {
                        model: self.sim.label().to_string(),
                        source: e.into(),
                    })
            })
            .collect()
    }
}

/// Sets `state` (system layout) to the time, coordinates, speeds and auxiliary states of
/// `row` (coordinate order); entries of no coordinate keep their values.
pub(crate) fn row_state(model: &crate::Model, row: &ForwardRow, state: &mut InitialState) {
    state.time = row.time;
    for (i, c) in model.coordinates().iter().enumerate() {
        state.q[c.q_index] = row.q[i];
        state.u[c.u_index] = row.u[i];
    }
    state.z.copy_from_slice(&row.z);
}
