//! Forward setups as data: the `handsim-forward-setup-1` JSON files that both the OpenSim
//! oracle scripts and handsim read, so both sides run the same experiment.
//!
//! The serde types below are the one definition of the schema: handsim reads setups with
//! them and `handsim forward` writes them (into `summary.json`) with them. The oracle's key
//! lists (`tools/oracle/forward_common.py`) and the key table of `tools/oracle/README.md`
//! (section "forward_*.py", which says what each key means) are checked against these types
//! by this module's tests.
//!
//! A setup names the model, the integrator, the time span, initial coordinate values and
//! speeds, locked and prescribed coordinates, constant excitations and the default
//! activations. [`ForwardSetup::apply`] writes these into the typed model exactly as the
//! oracle does through OpenSim's API (initial values become default values, locks and
//! prescribed functions become coordinate properties, default activations muscle
//! properties), so [`crate::Model::build`] and [`super::Forward::initial_state`] then
//! reproduce `initSystem` + `equilibrateMuscles`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use handsim_functions::{Function, Knots};
use handsim_osim::{ForceKind, Model as OsimModel};
use serde::{Deserialize, Serialize};

use super::controls::ConstantControls;
use super::forward::{Forward, ForwardOptions, InitialState};
use crate::forces::{ForceSet, ForceSetOptions};
use crate::simbody::{IntegratorMethod, IntegratorSettings};
use crate::{Model, State};

/// The schema tag of a setup file.
pub const SETUP_SCHEMA: &str = "handsim-forward-setup-1";

/// A function of time in a setup (`type` tag as OpenSim's class name).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", deny_unknown_fields)]
pub enum SetupFunction {
    /// `PiecewiseLinearFunction` through (x s, y rad or m).
    PiecewiseLinearFunction {
        /// Times (s), strictly increasing.
        x: Vec<f64>,
        /// Values.
        y: Vec<f64>,
    },
    /// `Constant`.
    Constant {
        /// The value.
        value: f64,
    },
    /// `StepFunction` (SimTK's quintic smooth step, constant outside the transition).
    StepFunction {
        /// Transition start (s).
        start_time: f64,
        /// Transition end (s), after the start.
        end_time: f64,
        /// Value before the transition.
        start_value: f64,
        /// Value after it.
        end_value: f64,
    },
    /// `SimmSpline`: OpenSim's cubic spline through (x s, y) with Forsythe–Malcolm–Moler end
    /// conditions (a cubic through the first and last four points fixes the end third
    /// derivatives; not a "natural" spline despite OpenSim's alias), C² inside, continued by
    /// its tangent line beyond the ends (so q̈ jumps to 0 there).
    SimmSpline {
        /// Times (s), at least 2, non-decreasing.
        x: Vec<f64>,
        /// Values.
        y: Vec<f64>,
    },
    /// `NaturalCubicSpline`: OpenSim 4.6 reads this legacy name as a `SimmSpline` (the same
    /// function); kept as its own tag so a setup says what its author wrote.
    NaturalCubicSpline {
        /// Times (s), at least 2, non-decreasing.
        x: Vec<f64>,
        /// Values.
        y: Vec<f64>,
    },
    /// `GCVSpline`: Woltring's natural spline of degree `2·half_order − 1` through (or, with
    /// `error_variance > 0`, near) the samples, as OpenSim fits it; `error_variance < 0` lets
    /// generalized cross-validation choose the smoothing. Its derivatives of order `half_order`
    /// to `2·half_order − 2` vanish at the end knots, and beyond them it continues as the
    /// polynomial of degree `half_order − 1` (half order 3: a parabola, so q, q̇ and q̈ stay
    /// continuous). The defaults (half order 3 = quintic, interpolating) are what OpenSim's
    /// tools fit to motion data (`GCVSplineSet(5, storage)`).
    #[serde(rename = "GCVSpline")]
    GcvSpline {
        /// Half order m (degree 2m − 1; OpenSim's `half_order` property), default
        /// [`GCV_DEFAULT_HALF_ORDER`].
        #[serde(default = "gcv_default_half_order")]
        half_order: usize,
        /// OpenSim's `error_variance`: 0 interpolates (the default), > 0 smooths, < 0 GCV.
        #[serde(default)]
        error_variance: f64,
        /// Times (s), strictly increasing, at least `2·half_order`.
        x: Vec<f64>,
        /// Values.
        y: Vec<f64>,
    },
}

/// Default `half_order` of a setup's `GCVSpline`: 3, degree 5, the quintic spline OpenSim's
/// tools (AnalyzeTool, InverseDynamicsTool, StaticOptimization, CMC) fit to motion data.
pub const GCV_DEFAULT_HALF_ORDER: usize = 3;

fn gcv_default_half_order() -> usize {
    GCV_DEFAULT_HALF_ORDER
}

impl SetupFunction {
    /// The OpenSim function it describes.
    pub fn to_function(&self) -> Result<Function, String> {
        match self {
            SetupFunction::Constant { value } if value.is_finite() => {
                Ok(Function::Constant(*value))
            }
            SetupFunction::Constant { value } => {
                Err(format!("Constant value {value} is not finite"))
            }
            SetupFunction::StepFunction {
                start_time,
                end_time,
                start_value,
                end_value,
            } => {
                let all = [*start_time, *end_time, *start_value, *end_value];
                if all.iter().any(|v| !v.is_finite()) || end_time <= start_time {
                    return Err(format!(
                        "StepFunction needs finite values and end_time > start_time \
                         (got {start_time} .. {end_time})"
                    ));
                }
                Ok(Function::Step(handsim_functions::Step {
                    start_time: *start_time,
                    end_time: *end_time,
                    start_value: *start_value,
                    end_value: *end_value,
                }))
            }
            SetupFunction::PiecewiseLinearFunction { x, y } => {
                if x.len() != y.len() || x.len() < 2 {
                    return Err(format!(
                        "PiecewiseLinearFunction needs matching x and y with at least 2 points \
                         (x has {}, y has {})",
                        x.len(),
                        y.len()
                    ));
                }
                if x.iter().chain(y).any(|v| !v.is_finite()) || x.windows(2).any(|w| w[1] <= w[0]) {
                    return Err(
                        "PiecewiseLinearFunction: values must be finite and x strictly increasing"
                            .into(),
                    );
                }
                Ok(Function::PiecewiseLinear(Knots {
                    x: x.clone(),
                    y: y.clone(),
                }))
            }
            SetupFunction::SimmSpline { x, y } | SetupFunction::NaturalCubicSpline { x, y } => {
                Function::simm_spline(x.clone(), y.clone()).map_err(|e| e.to_string())
            }
            SetupFunction::GcvSpline {
                half_order,
                error_variance,
                x,
                y,
            } => Function::gcv_spline(*half_order, *error_variance, x.clone(), y.clone())
                .map_err(|e| e.to_string()),
        }
    }

    /// The function a motion's samples `(times s, values)` are prescribed with: what OpenSim's
    /// tools fit to motion data, an interpolating quintic `GCVSpline` (half order 3, error
    /// variance 0: through every sample, C⁴ inside, a parabola beyond the ends), so that the
    /// prescribed speed and acceleration are smooth and RK-Merson does not stall at samples
    /// as it does at the kinks of a piecewise-linear interpolation. Fewer than 6 samples
    /// (the quintic fit's minimum) give a `SimmSpline` (2–5 samples: a line, a parabola, FMM
    /// cubics) and one sample a `Constant`.
    pub fn from_samples(times: Vec<f64>, values: Vec<f64>) -> SetupFunction {
        match times.len() {
            1 => SetupFunction::Constant {
                value: values.first().copied().unwrap_or(f64::NAN),
            },
            n if n < 2 * GCV_DEFAULT_HALF_ORDER => SetupFunction::SimmSpline {
                x: times,
                y: values,
            },
            _ => SetupFunction::GcvSpline {
                half_order: GCV_DEFAULT_HALF_ORDER,
                error_variance: 0.0,
                x: times,
                y: values,
            },
        }
    }
}

/// `default_activation` of a setup: a number for every muscle, `"model"` (keep the file's) or
/// `"excitation"` (each muscle starts at its own excitation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum DefaultActivation {
    /// The same value for every muscle.
    Value(f64),
    /// `"model"` or `"excitation"`.
    Rule(String),
}

fn default_true() -> bool {
    true
}
fn default_report() -> String {
    "every_internal_step".into()
}
fn default_activation_model() -> DefaultActivation {
    DefaultActivation::Rule("model".into())
}

/// A `handsim-forward-setup-1` file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForwardSetup {
    /// Must be [`SETUP_SCHEMA`].
    pub schema: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The model, relative to the shared-models directory (or absolute).
    pub model: String,
    /// Integrator name (OpenSim's `Manager::IntegratorMethod` names).
    pub integrator: String,
    /// Integrator accuracy.
    pub accuracy: f64,
    /// Minimum step (s), Simbody's default if absent.
    #[serde(default)]
    pub min_step: Option<f64>,
    /// Maximum step (s).
    #[serde(default)]
    pub max_step: Option<f64>,
    /// Internal step limit.
    #[serde(default)]
    pub step_limit: Option<u32>,
    /// Initial time (s).
    pub initial_time: f64,
    /// Final time (s).
    pub final_time: f64,
    /// Initial coordinate values (rad, m) by coordinate name; others keep their defaults.
    #[serde(default)]
    pub initial_values: BTreeMap<String, f64>,
    /// Initial speeds by coordinate name.
    #[serde(default)]
    pub initial_speeds: BTreeMap<String, f64>,
    /// Coordinates locked at their initial value.
    #[serde(default)]
    pub locked: Vec<String>,
    /// Coordinates prescribed as functions of time.
    #[serde(default)]
    pub prescribed: BTreeMap<String, SetupFunction>,
    /// Constant excitations by muscle name.
    #[serde(default)]
    pub excitations: BTreeMap<String, f64>,
    /// Excitation of muscles not listed.
    #[serde(default)]
    pub default_excitation: f64,
    /// Default activation rule.
    #[serde(default = "default_activation_model")]
    pub default_activation: DefaultActivation,
    /// Per-muscle default activations (override the rule).
    #[serde(default)]
    pub activation_overrides: BTreeMap<String, f64>,
    /// Static fibre equilibrium at the initial state (ForwardTool does it).
    #[serde(default = "default_true")]
    pub equilibrate_muscles: bool,
    /// Only `every_internal_step`.
    #[serde(default = "default_report")]
    pub report: String,
}

/// A bad setup, or one that does not fit its model.
#[derive(Debug, thiserror::Error)]
#[error("forward setup {file}: {message}")]
pub struct SetupError {
    /// The setup file (or `<setup>`).
    pub file: String,
    /// What is wrong.
    pub message: String,
}

/// Everything a run of a setup needs, built and initialised.
pub struct PreparedRun {
    /// The typed model with the setup applied.
    pub osim: OsimModel,
    /// The simulator model.
    pub model: Arc<Model>,
    /// Its forces.
    pub forces: Arc<ForceSet>,
    /// The simulator.
    pub forward: Forward,
    /// The initial state (assembled, muscles equilibrated if asked).
    pub initial: InitialState,
    /// The constant controls.
    pub controls: ConstantControls,
    /// Integrator settings and final time.
    pub options: ForwardOptions,
}

impl ForwardSetup {
    /// Reads and validates a setup file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<ForwardSetup, SetupError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SetupError {
            file: file.clone(),
            message: format!("cannot read: {e}"),
        })?;
        ForwardSetup::from_json(&text, &file)
    }

    /// Parses and validates setup JSON; `file` names it in errors.
    pub fn from_json(text: &str, file: &str) -> Result<ForwardSetup, SetupError> {
        let s: ForwardSetup = serde_json::from_str(text).map_err(|e| SetupError {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        s.validate(file)?;
        Ok(s)
    }

    /// The setup as `handsim-forward-setup-1` JSON (every key written, absent limits as
    /// `null`), which [`ForwardSetup::from_json`] reads back to the same setup.
    pub fn to_json(&self) -> serde_json::Value {
        // Serializing plain data (maps with string keys, numbers, strings) cannot fail; a
        // non-finite number becomes null, which validation of a read-back setup refuses.
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// Checks what the types cannot: the schema tag, integrator and report names, the
    /// activation rule, a positive accuracy, a time span and valid prescribed functions.
    /// `file` names the setup in errors.
    pub fn validate(&self, file: &str) -> Result<(), SetupError> {
        let err = |message: String| SetupError {
            file: file.to_string(),
            message,
        };
        let s = self;
        if s.schema != SETUP_SCHEMA {
            return Err(err(format!(
                "schema must be {SETUP_SCHEMA:?}, got {:?}",
                s.schema
            )));
        }
        s.integrator_method().map_err(err)?;
        if s.report != "every_internal_step" {
            return Err(err(format!(
                "report {:?}: only \"every_internal_step\" is supported",
                s.report
            )));
        }
        if let DefaultActivation::Rule(r) = &s.default_activation {
            if r != "model" && r != "excitation" {
                return Err(err(format!(
                    "default_activation {r:?}: must be a number, \"model\" or \"excitation\""
                )));
            }
        }
        if !(s.accuracy > 0.0 && s.accuracy.is_finite()) {
            return Err(err(format!("accuracy {} must be positive", s.accuracy)));
        }
        if s.final_time.is_nan() || s.final_time <= s.initial_time {
            return Err(err(format!(
                "final_time {} must be after initial_time {}",
                s.final_time, s.initial_time
            )));
        }
        for (n, f) in &s.prescribed {
            f.to_function()
                .map_err(|e| err(format!("prescribed {n}: {e}")))?;
        }
        Ok(())
    }

    fn integrator_method(&self) -> Result<IntegratorMethod, String> {
        Ok(match self.integrator.as_str() {
            "RungeKuttaMerson" => IntegratorMethod::RungeKuttaMerson,
            "RungeKuttaFeldberg" => IntegratorMethod::RungeKuttaFeldberg,
            "RungeKutta2" => IntegratorMethod::RungeKutta2,
            "RungeKutta3" => IntegratorMethod::RungeKutta3,
            "ExplicitEuler" => IntegratorMethod::ExplicitEuler,
            "SemiExplicitEuler2" => IntegratorMethod::SemiExplicitEuler2,
            "Verlet" => IntegratorMethod::Verlet,
            "CPodes" => IntegratorMethod::CPodes,
            other => {
                return Err(format!(
                    "integrator {other:?} is not supported (RungeKuttaMerson, \
                     RungeKuttaFeldberg, RungeKutta2, RungeKutta3, ExplicitEuler, \
                     SemiExplicitEuler2, Verlet, CPodes)"
                ))
            }
        })
    }

    /// The model file: `model` resolved against `models_dir` unless absolute.
    pub fn model_path(&self, models_dir: &Path) -> PathBuf {
        let p = Path::new(&self.model);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            models_dir.join(p)
        }
    }

    /// The excitation of muscle `name`.
    pub fn excitation_of(&self, name: &str) -> f64 {
        self.excitations
            .get(name)
            .copied()
            .unwrap_or(self.default_excitation)
    }

    /// Writes the setup into the typed model, as the oracle does through OpenSim's API.
    pub fn apply(&self, osim: &mut OsimModel) -> Result<(), String> {
        let coord = |osim: &OsimModel, n: &str, what: &str| {
            osim.coordinates
                .iter()
                .position(|c| c.name == n)
                .ok_or_else(|| format!("{what}: no coordinate {n:?} in the model"))
        };
        let muscle_names: Vec<&str> = osim
            .forces
            .iter()
            .filter(|f| f.is_muscle())
            .map(|f| f.name.as_str())
            .collect();
        for n in self
            .excitations
            .keys()
            .chain(self.activation_overrides.keys())
        {
            if !muscle_names.contains(&n.as_str()) {
                return Err(format!("no muscle {n:?} in the model"));
            }
        }
        for (n, v) in &self.initial_values {
            let i = coord(osim, n, "initial_values")?;
            osim.coordinates[i].default_value = *v;
        }
        for (n, v) in &self.initial_speeds {
            let i = coord(osim, n, "initial_speeds")?;
            osim.coordinates[i].default_speed_value = *v;
        }
        for (n, f) in &self.prescribed {
            let i = coord(osim, n, "prescribed")?;
            let f = f.to_function()?;
            let c = &mut osim.coordinates[i];
            c.default_value = f.value1(self.initial_time);
            c.prescribed_function = Some(f);
            c.prescribed = true;
        }
        for n in &self.locked {
            let i = coord(osim, n, "locked")?;
            osim.coordinates[i].locked = true;
        }
        for f in &mut osim.forces {
            let name = f.name.clone();
            match &mut f.kind {
                ForceKind::Millard2012(_)
                | ForceKind::Thelen2003(_)
                | ForceKind::Schutte1993(_) => {
                    let default_activation = match &mut f.kind {
                        ForceKind::Millard2012(m) => &mut m.default_activation,
                        ForceKind::Thelen2003(m) => &mut m.default_activation,
                        ForceKind::Schutte1993(m) => &mut m.default_activation,
                        ForceKind::Delp1990(m) => &mut m.default_activation,
                        _ => unreachable!("matched above"),
                    };
                    if let Some(a) = self.activation_overrides.get(&name) {
                        *default_activation = *a;
                    } else {
                        match &self.default_activation {
                            DefaultActivation::Value(a) => *default_activation = *a,
                            DefaultActivation::Rule(r) if r == "excitation" => {
                                *default_activation = self.excitation_of(&name)
                            }
                            DefaultActivation::Rule(_) => {}
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Integrator settings and final time of the setup (Manager semantics: every internal step
    /// reported; unset limits stay Simbody's defaults).
    pub fn options(&self) -> ForwardOptions {
        ForwardOptions {
            integrator: IntegratorSettings {
                method: self.integrator_method().unwrap_or_default(),
                accuracy: Some(self.accuracy),
                min_step: self.min_step,
                max_step: self.max_step,
                internal_step_limit: self.step_limit,
                ..IntegratorSettings::manager()
            },
            final_time: self.final_time,
            ..ForwardOptions::default()
        }
    }

    /// The constant controls of `forces`: each muscle its excitation, other actuators 0.
    pub fn controls(&self, osim: &OsimModel, forces: &ForceSet) -> ConstantControls {
        ConstantControls::new(
            forces
                .actuators()
                .iter()
                .map(|a| {
                    if osim.forces[a.force].is_muscle() {
                        self.excitation_of(&a.name)
                    } else {
                        0.0
                    }
                })
                .collect(),
        )
    }

    /// Reads the model (from `models_dir` unless absolute), applies the setup, builds model and
    /// forces, assembles and equilibrates: ready to [`Forward::run`].
    pub fn prepare(&self, models_dir: &Path) -> Result<PreparedRun, SetupError> {
        self.prepare_with(models_dir, &ForceSetOptions::default())
    }

    /// As [`ForwardSetup::prepare`] with force-set options (e.g. leave out unsupported forces,
    /// each listed in [`ForceSet::skipped`]).
    pub fn prepare_with(
        &self,
        models_dir: &Path,
        force_options: &ForceSetOptions,
    ) -> Result<PreparedRun, SetupError> {
        let file = self.model_path(models_dir);
        let err = |message: String| SetupError {
            file: self.model.clone(),
            message,
        };
        let mut osim = handsim_osim::read(&file, &Default::default())
            .map_err(|e| err(e.to_string()))?
            .model;
        self.apply(&mut osim).map_err(err)?;
        self.prepare_model(osim, force_options)
    }

    /// As [`ForwardSetup::prepare`] for a typed model the setup has already been applied to.
    pub fn prepare_model(
        &self,
        osim: OsimModel,
        force_options: &ForceSetOptions,
    ) -> Result<PreparedRun, SetupError> {
        let err = |message: String| SetupError {
            file: self.model.clone(),
            message,
        };
        let model = Arc::new(Model::build(&osim).map_err(|e| err(e.to_string()))?);
        let forces = Arc::new(
            ForceSet::build(&osim, &model, force_options).map_err(|e| err(e.to_string()))?,
        );
        let forward = Forward::new(Arc::clone(&model), Arc::clone(&forces))
            .map_err(|e| err(e.to_string()))?;
        let mut st = State::new(Arc::clone(&model)).map_err(|e| err(e.to_string()))?;
        st.set_time(self.initial_time);
        st.assemble()
            .map_err(|e| err(format!("initial assembly: {e}")))?;
        let controls = self.controls(&osim, &forces);
        let initial = forward
            .initial_state(
                &mut st,
                self.initial_time,
                None,
                self.equilibrate_muscles,
                &controls,
            )
            .map_err(|e| err(e.to_string()))?;
        Ok(PreparedRun {
            osim,
            model,
            forces,
            forward,
            initial,
            controls,
            options: self.options(),
        })
    }
}

#[cfg(test)]
mod tests {
    //! The schema is the serde types above; the oracle's key sets
    //! (`tools/oracle/forward_common.py`) and the README's key table must list the same keys.

    use std::collections::BTreeSet;
    use std::path::PathBuf;

    use super::*;

    fn repo() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    /// A setup with every optional value present, so that serde writes every key.
    fn full_setup() -> ForwardSetup {
        let one = |k: &str, v: f64| BTreeMap::from([(k.to_string(), v)]);
        ForwardSetup {
            schema: SETUP_SCHEMA.into(),
            description: "every key".into(),
            model: "m.osim".into(),
            integrator: "RungeKuttaMerson".into(),
            accuracy: 1e-5,
            min_step: Some(1e-8),
            max_step: Some(1e-2),
            step_limit: Some(1000),
            initial_time: 0.0,
            final_time: 1.0,
            initial_values: one("q", 0.1),
            initial_speeds: one("q", 0.2),
            locked: vec!["r".into()],
            prescribed: BTreeMap::from([
                (
                    "a".to_string(),
                    SetupFunction::PiecewiseLinearFunction {
                        x: vec![0.0, 1.0],
                        y: vec![0.0, 1.0],
                    },
                ),
                ("b".to_string(), SetupFunction::Constant { value: 0.5 }),
                (
                    "c".to_string(),
                    SetupFunction::StepFunction {
                        start_time: 0.0,
                        end_time: 1.0,
                        start_value: 0.0,
                        end_value: 1.0,
                    },
                ),
                (
                    "d".to_string(),
                    SetupFunction::SimmSpline {
                        x: vec![0.0, 0.5, 1.0],
                        y: vec![0.0, 0.2, 1.0],
                    },
                ),
                (
                    "e".to_string(),
                    SetupFunction::NaturalCubicSpline {
                        x: vec![0.0, 0.5, 1.0],
                        y: vec![0.0, 0.2, 1.0],
                    },
                ),
                (
                    "f".to_string(),
                    SetupFunction::GcvSpline {
                        half_order: 2,
                        error_variance: 0.0,
                        x: vec![0.0, 0.25, 0.5, 1.0],
                        y: vec![0.0, 0.1, 0.2, 1.0],
                    },
                ),
            ]),
            excitations: one("m", 0.3),
            default_excitation: 0.01,
            default_activation: DefaultActivation::Value(0.2),
            activation_overrides: one("m", 0.4),
            equilibrate_muscles: false,
            report: "every_internal_step".into(),
        }
    }

    fn object_keys(v: &serde_json::Value) -> BTreeSet<String> {
        v.as_object()
            .map(|o| o.keys().cloned().collect())
            .unwrap_or_default()
    }

    /// The keys serde writes, proven to be the keys it reads: the written JSON reads back to
    /// the same setup, any other key is refused, and a key is required exactly when leaving
    /// it out fails with serde's "missing field".
    fn serde_keys() -> (BTreeSet<String>, BTreeSet<String>) {
        let json = full_setup().to_json();
        let back = ForwardSetup::from_json(&json.to_string(), "<full>").unwrap();
        assert_eq!(back, full_setup(), "write → read changes the setup");
        let mut extra = json.clone();
        extra["no_such_key"] = serde_json::json!(1);
        assert!(ForwardSetup::from_json(&extra.to_string(), "<extra>").is_err());
        let keys = object_keys(&json);
        let required = keys
            .iter()
            .filter(|k| {
                let mut v = json.clone();
                v.as_object_mut().unwrap().remove(k.as_str());
                match serde_json::from_value::<ForwardSetup>(v) {
                    Ok(_) => false,
                    Err(e) => {
                        assert!(e.to_string().contains("missing field"), "{k}: {e}");
                        true
                    }
                }
            })
            .cloned()
            .collect();
        (keys, required)
    }

    /// The strings of the Python set literal `NAME = {...}` (or dict entry `"NAME": {...}`).
    fn python_set(text: &str, start: &str) -> BTreeSet<String> {
        let from = text
            .find(start)
            .unwrap_or_else(|| panic!("forward_common.py has no `{start}`"));
        let body = &text[from + start.len()..];
        let body = &body[..body.find('}').expect("unclosed set")];
        body.split('"')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect()
    }

    fn differences(what: &str, rust: &BTreeSet<String>, other: &BTreeSet<String>) -> String {
        format!(
            "{what}: only in the serde types {:?}, only in the other list {:?}",
            rust.difference(other).collect::<Vec<_>>(),
            other.difference(rust).collect::<Vec<_>>()
        )
    }

    #[test]
    fn oracle_key_sets_are_the_serde_schema() {
        let (keys, required) = serde_keys();
        let py = std::fs::read_to_string(repo().join("tools/oracle/forward_common.py")).unwrap();
        assert!(py.contains(&format!("SCHEMA = \"{SETUP_SCHEMA}\"")));
        let known = python_set(&py, "KNOWN_KEYS = {");
        assert_eq!(keys, known, "{}", differences("KNOWN_KEYS", &keys, &known));
        let req = python_set(&py, "REQUIRED_KEYS = {");
        assert_eq!(
            required,
            req,
            "{}",
            differences("REQUIRED_KEYS", &required, &req)
        );
        // prescribed functions: type tag → the other keys
        let json = full_setup().to_json();
        let functions = json["prescribed"].as_object().unwrap();
        assert_eq!(functions.len(), 6, "one of each SetupFunction variant");
        let mut optional = BTreeSet::new();
        for f in functions.values() {
            let tag = f["type"].as_str().unwrap();
            let mut fields = object_keys(f);
            fields.remove("type");
            let oracle = python_set(&py, &format!("\"{tag}\": {{"));
            assert_eq!(fields, oracle, "{}", differences(tag, &fields, &oracle));
            // a function key is optional exactly when leaving it out still parses
            for k in &fields {
                let mut v = f.clone();
                v.as_object_mut().unwrap().remove(k.as_str());
                if serde_json::from_value::<SetupFunction>(v).is_ok() {
                    optional.insert(format!("{tag}.{k}"));
                }
            }
        }
        // the oracle's defaults of optional function keys: only GCVSpline has any
        let gcv: BTreeSet<String> = python_set(&py, "GCV_DEFAULTS = {")
            .into_iter()
            .map(|k| format!("GCVSpline.{k}"))
            .collect();
        assert_eq!(
            optional,
            gcv,
            "{}",
            differences("GCV_DEFAULTS", &optional, &gcv)
        );
        assert!(py.contains(&format!("\"half_order\": {GCV_DEFAULT_HALF_ORDER},")));
    }

    #[test]
    fn gcv_spline_defaults_and_samples() {
        let f: SetupFunction = serde_json::from_str(
            r#"{"type": "GCVSpline", "x": [0, 1, 2, 3, 4, 5], "y": [0, 1, 4, 9, 16, 25]}"#,
        )
        .unwrap();
        assert_eq!(
            f,
            SetupFunction::GcvSpline {
                half_order: 3,
                error_variance: 0.0,
                x: (0..6).map(f64::from).collect(),
                y: (0..6).map(|i| f64::from(i * i)).collect(),
            }
        );
        // a quintic natural spline reproduces a parabola: value and derivatives
        let g = f.to_function().unwrap();
        assert!((g.value1(2.5) - 6.25).abs() < 1e-9);
        assert!((g.d1(2.5) - 5.0).abs() < 1e-9);
        assert!((g.d2(2.5) - 2.0).abs() < 1e-8);
        // samples → the chosen spline (and its fallbacks)
        let t: Vec<f64> = (0..10).map(|i| 0.1 * f64::from(i)).collect();
        assert!(matches!(
            SetupFunction::from_samples(t.clone(), t.clone()),
            SetupFunction::GcvSpline { half_order: 3, error_variance, .. } if error_variance == 0.0
        ));
        assert!(matches!(
            SetupFunction::from_samples(t[..5].to_vec(), t[..5].to_vec()),
            SetupFunction::SimmSpline { .. }
        ));
        assert_eq!(
            SetupFunction::from_samples(vec![0.0], vec![0.5]),
            SetupFunction::Constant { value: 0.5 }
        );
        // too few points for the half order, or repeated times, are refused by validation
        let bad = SetupFunction::GcvSpline {
            half_order: 3,
            error_variance: 0.0,
            x: vec![0.0, 1.0, 2.0, 3.0],
            y: vec![0.0; 4],
        };
        assert!(bad.to_function().is_err());
        let bad = SetupFunction::SimmSpline {
            x: vec![1.0, 0.0],
            y: vec![0.0; 2],
        };
        assert!(bad.to_function().is_err());
    }

    #[test]
    fn readme_key_table_is_the_serde_schema() {
        let (keys, _) = serde_keys();
        let readme = std::fs::read_to_string(repo().join("tools/oracle/README.md")).unwrap();
        let section = &readme[readme.find("## forward_*.py").expect("forward section")..];
        let table = &section[section.find("| key | meaning |").expect("key table")..];
        let documented: BTreeSet<String> = table
            .lines()
            .skip(2)
            .take_while(|l| l.starts_with('|'))
            .flat_map(|l| {
                let cell = l.split('|').nth(1).unwrap_or_default();
                cell.split('`')
                    .skip(1)
                    .step_by(2)
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
            .collect();
        assert_eq!(
            keys,
            documented,
            "{}",
            differences("README key table", &keys, &documented)
        );
    }

    #[test]
    fn committed_setups_parse() {
        let mut n = 0;
        for dir in ["tests/reference/forward", "tests/reference/muscle_forward"] {
            for e in std::fs::read_dir(repo().join(dir)).unwrap() {
                let p = e.unwrap().path();
                if p.to_string_lossy().ends_with(".setup.json") {
                    let s = ForwardSetup::from_file(&p).unwrap();
                    // and written back, it reads as the same setup
                    let again = ForwardSetup::from_json(&s.to_json().to_string(), "<again>");
                    assert_eq!(again.unwrap(), s, "{}", p.display());
                    n += 1;
                }
            }
        }
        assert_eq!(
            n, 4,
            "tenodesis_passive, active_short, wrist_blend, tug_of_war"
        );
    }
}
