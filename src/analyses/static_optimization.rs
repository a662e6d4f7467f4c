//! OpenSim's `StaticOptimization` analysis run by AnalyzeTool on a coordinates file: per
//! frame, the actuator controls x (muscle activations, reserve controls) minimising Σ|xⱼ|ᵖ
//! such that the actuators, with every other force of the model, produce the motion's
//! accelerations.
//!
//! What OpenSim computes (`Analyses/StaticOptimization.cpp`, `StaticOptimizationTarget.cpp`;
//! behaviour 19), and so this module:
//! * states: AnalyzeTool's (q assembled by its tracking, u the spline speeds with dependent
//!   speeds 0, see [`super::analyze_tool`]; a locked coordinate at its lock value, speed 0);
//! * unknowns: one control per actuator of the force set (muscles, CoordinateActuators such as
//!   reserves, PathActuators) whose `appliesForce` is true (`use_model_force_set`), in ForceSet
//!   order, bounded by `[min_control, max_control]`;
//! * each actuator's force is overridden to xⱼ·Fⱼ: Fⱼ = `optimal_force` for a non-muscle; for a
//!   muscle with `use_muscle_physiology` its active force along the tendon at a = 1 with the
//!   tendon rigid at its slack length and the fibre velocity from the path's lengthening speed
//!   (`calcInextensibleTendonActiveFiberForce`: passive fibre force, damping and tendon
//!   elasticity play no part), without it `max_isometric_force`;
//! * every other force (CoordinateLimitForce, bushings, ligaments, …), gravity and the
//!   constraints act as usual;
//! * constraints: for every coordinate that is not locked, prescribed or dependent
//!   (multibody-tree order), the forward-dynamics acceleration equals the target, the time
//!   derivative at the frame of the quintic GCV spline through the states' speed column
//!   (itself the derivative of the spline of q).
//!
//! The accelerations are linear in x: u̇_f(x) = u̇_f(0) + Σⱼ xⱼFⱼ K_f gⱼ, with gⱼ the generalized
//! force of a unit actuator force and K the constrained inverse mass operator (columns by unit
//! mobility forces, one Simbody realization each). Multiplying the rows by K_ff⁻¹ turns them
//! into generalized forces on the free coordinates: Σⱼ xⱼFⱼ (K_ff⁻¹K_f gⱼ) = K_ff⁻¹(a* − u̇_f(0)),
//! for a tree without constraints (K = M⁻¹) exactly "moment arms × force = inverse-dynamics
//! generalized force". The feasible set, hence the optimum, is OpenSim's; the rows are only
//! scaled. OpenSim solves with IPOPT to `optimizer_convergence_criterion` (1e-4) from x = 0;
//! handsim solves the same convex problem to rounding ([`handsim_optim::static_optimization`]),
//! warm-started from the previous frame, so the two differ by IPOPT's tolerance.
//!
//! A frame the actuators cannot produce is recorded at the closest reachable controls and
//! reported with each coordinate, the time and the generalized force missing.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use handsim_functions::Function;
use handsim_optim::static_optimization::{
    StaticOptError, StaticOptProblem, StaticOptSettings, StaticOptimizer,
};
use handsim_osim::{ActuatorCommon, CoordinateActuator, Force, ForceKind, Model as OsimModel};
use handsim_storage::Table;
use nalgebra::{DMatrix, DVector};

use super::coordinate_motion::CoordinateMotion;
use super::error::{AnalysisError, Result};
use super::inverse_dynamics::{is_actuator, muscle_default_states, write_table};
use super::opensim_tracking::tracked_configurations;
use crate::dynamics::{ConstantControls, ForceWorkspace, Forward, ModelForces};
use crate::forces::{ForceSet, ForceSetOptions, MuscleModel};
use crate::simbody::{ForceInput, ForceModel, ForceOutput, SimbodyError, Stage};
use crate::{Model, State};

/// The header text of OpenSim's ForceReporter storage, as its file shows it.
const FORCE_REPORTER_DESCRIPTION: &str = "\nThis file contains the forces exerted on a model \
     during a simulation.\n\nA force is a generalized force, meaning that it can be either a \
     force (N) or a torque (Nm).\n\nUnits are S.I. units (second, meters, Newtons, ...)\nIf the \
     header above contains a line with 'inDegrees', this indicates whether rotational values \
     are in degrees (yes) or radians (no).\n\n";

/// A reserve actuator added to the model for the analysis (OpenSim: a `CoordinateActuator`
/// in a `force_set_files` file appended to the model's force set).
#[derive(Clone, Debug, PartialEq)]
pub struct ReserveActuator {
    /// The actuator's name (its column in the outputs).
    pub name: String,
    /// The coordinate it acts on.
    pub coordinate: String,
    /// `optimal_force` (N·m or N per unit control).
    pub optimal_force: f64,
    /// `min_control` (−∞ allowed).
    pub min_control: f64,
    /// `max_control` (+∞ allowed).
    pub max_control: f64,
}

/// The analysis's properties.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct StaticOptimizationOptions {
    /// Output-name prefix (`None` = the model's name).
    pub name: Option<String>,
    /// `activation_exponent` p (default 2).
    pub activation_exponent: f64,
    /// `use_muscle_physiology` (default true).
    pub use_muscle_physiology: bool,
    /// `optimizer_convergence_criterion` of OpenSim's IPOPT (default 1e-4). handsim's solver
    /// converges to rounding; the value only documents what OpenSim's results carry.
    pub optimizer_convergence_criterion: f64,
    /// Newton iterations at most per frame (OpenSim `optimizer_max_iterations`, default 100).
    pub optimizer_max_iterations: usize,
    /// Reserve actuators appended to the force set.
    pub reserves: Vec<ReserveActuator>,
    /// `use_model_force_set` (default true): the model's actuators take part. False: as
    /// OpenSim, the muscles are replaced by one CoordinateActuator per free coordinate
    /// (`<coord>_actuator`, optimal force 1, unbounded; multibody-tree order, first in the force
    /// set), the model's other forces and actuators (reserves included) kept after them.
    /// (Not compared with OpenSim: OpenSim 4.6's AnalyzeTool crashes with a segmentation
    /// fault on arm26 with this setting.)
    pub use_model_force_set: bool,
    /// AnalyzeTool's assembly sweeps (2, see [`super::AnalyzeOptions::assembly_passes`]).
    pub assembly_passes: usize,
}

impl Default for StaticOptimizationOptions {
    fn default() -> Self {
        StaticOptimizationOptions {
            name: None,
            activation_exponent: 2.0,
            use_muscle_physiology: true,
            optimizer_convergence_criterion: 1e-4,
            optimizer_max_iterations: 100,
            reserves: Vec::new(),
            use_model_force_set: true,
            assembly_passes: 2,
        }
    }
}

/// One coordinate of a frame the actuators cannot produce.
#[derive(Clone, Debug, PartialEq)]
pub struct MissingForce {
    /// The coordinate.
    pub coordinate: String,
    /// The generalized force the motion requires there (N·m or N).
    pub required: f64,
    /// What the actuators still miss at their closest reachable controls (signed).
    pub missing: f64,
}

/// A frame whose motion the actuators cannot produce (recorded at the closest controls).
#[derive(Clone, Debug, PartialEq)]
pub struct InfeasibleFrame {
    /// Frame index.
    pub frame: usize,
    /// Its time (s).
    pub time: f64,
    /// The coordinates short of generalized force, largest first.
    pub missing: Vec<MissingForce>,
}

impl std::fmt::Display for InfeasibleFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "frame {} (t = {} s): the actuators cannot produce the motion:",
            self.frame, self.time
        )?;
        for m in &self.missing {
            write!(
                f,
                " {} misses {:.6e} of the required {:.6e};",
                m.coordinate, m.missing, m.required
            )?;
        }
        Ok(())
    }
}

/// The analysis's outputs.
#[derive(Clone, Debug)]
pub struct StaticOptimizationResults {
    /// The output-name prefix.
    pub name: String,
    /// Controls per actuator (ForceSet order), `<name>_StaticOptimization_activation.sto`.
    pub activations: Table,
    /// OpenSim's ForceReporter (`ModelForces`) of the working model: actuators at xⱼFⱼ, the
    /// other forces at their values, `<name>_StaticOptimization_force.sto`.
    pub forces: Table,
    /// Frames the actuators cannot produce.
    pub infeasible: Vec<InfeasibleFrame>,
    /// Assembly and solver warnings.
    pub warnings: Vec<String>,
    /// Wall time of each frame's optimisation (problem set-up and solve), s.
    pub frame_seconds: Vec<f64>,
}

impl StaticOptimizationResults {
    /// `(file name, table)` of both outputs, in OpenSim's naming.
    pub fn files(&self) -> Vec<(String, &Table)> {
        vec![
            (
                format!("{}_StaticOptimization_activation.sto", self.name),
                &self.activations,
            ),
            (
                format!("{}_StaticOptimization_force.sto", self.name),
                &self.forces,
            ),
        ]
    }

    /// Writes both files into `dir` with `precision` decimals (AnalyzeTool's
    /// `output_precision`, default 8); returns the paths.
    pub fn write(&self, dir: &Path, precision: usize) -> Result<Vec<PathBuf>> {
        self.files()
            .into_iter()
            .map(|(f, t)| write_table(t, dir, &f, precision))
            .collect()
    }
}

/// What one actuator is.
enum ActuatorKind {
    /// A muscle: its path and model.
    Muscle { path: usize, model: MuscleModel },
    /// A path actuator: its path.
    Path { path: usize },
    /// A coordinate actuator on this mobility.
    Coordinate { u_index: usize },
}

struct Actuator {
    name: String,
    kind: ActuatorKind,
    /// F for the ignore-physiology muscle and non-muscles.
    gain: f64,
    lower: f64,
    upper: f64,
}

/// `osim` with the reserves appended (each a CoordinateActuator).
pub(crate) fn with_reserves(osim: &OsimModel, reserves: &[ReserveActuator]) -> Result<OsimModel> {
    let mut m = osim.clone();
    for r in reserves {
        let coordinate = osim
            .coordinates
            .iter()
            .position(|c| c.name == r.coordinate)
            .ok_or_else(|| AnalysisError::UnknownName {
                what: "coordinate",
                name: r.coordinate.clone(),
                model: osim.name.clone(),
                known: super::error::name_list(
                    osim.coordinates.iter().map(|c| c.name.as_str()),
                    12,
                ),
            })?;
        if m.forces.iter().any(|f| f.name == r.name) {
            return Err(AnalysisError::Options(format!(
                "reserve actuator {:?}: the model already has a force of that name",
                r.name
            )));
        }
        m.forces.push(Force {
            name: r.name.clone(),
            applies_force: true,
            kind: ForceKind::CoordinateActuator(CoordinateActuator {
                actuator: ActuatorCommon {
                    optimal_force: r.optimal_force,
                    min_control: r.min_control,
                    max_control: r.max_control,
                },
                coordinate,
            }),
        });
    }
    Ok(m)
}

/// OpenSim's `use_model_force_set = false` (`CoordinateActuator::
/// CreateForceSetOfCoordinateActuatorsForModel(s, model, 1, false)` then the non-muscle forces
/// appended back): a CoordinateActuator `<coord>_actuator` of optimal force 1 and unbounded
/// controls per coordinate that is not locked, prescribed or dependent (multibody-tree order),
/// followed by the model's forces that are no muscle.
fn coordinate_actuators_for_muscles(osim: &OsimModel, model: &Model) -> OsimModel {
    let coords = model.coordinates();
    let mut free: Vec<usize> = (0..coords.len())
        .filter(|&i| !(coords[i].locked || coords[i].prescribed || coords[i].dependent))
        .collect();
    free.sort_by_key(|&i| coords[i].u_index);
    let mut m = osim.clone();
    m.forces = free
        .iter()
        .map(|&i| Force {
            name: format!("{}_actuator", osim.coordinates[i].name),
            applies_force: true,
            kind: ForceKind::CoordinateActuator(CoordinateActuator {
                actuator: ActuatorCommon {
                    optimal_force: 1.0,
                    min_control: f64::NEG_INFINITY,
                    max_control: f64::INFINITY,
                },
                coordinate: i,
            }),
        })
        .chain(osim.forces.iter().filter(|f| !f.is_muscle()).cloned())
        .collect();
    m
}

/// The actuators of the working model, ForceSet order (disabled ones left out, as OpenSim
/// removes them).
fn actuators(
    osim: &OsimModel,
    model: &Model,
    forces: &ForceSet,
    physiology: bool,
) -> Result<Vec<Actuator>> {
    let mut out = Vec::new();
    for f in osim
        .forces
        .iter()
        .filter(|f| f.applies_force && is_actuator(f))
    {
        let path = || {
            model.path_index(&f.name).ok_or_else(|| {
                AnalysisError::Options(format!("actuator {:?}: its path was not built", f.name))
            })
        };
        let common = match &f.kind {
            ForceKind::Millard2012(m) => &m.muscle,
            ForceKind::Thelen2003(m) => &m.muscle,
            ForceKind::CoordinateActuator(a) => {
                let u_index = model.coordinates()[a.coordinate].u_index;
                out.push(Actuator {
                    name: f.name.clone(),
                    kind: ActuatorKind::Coordinate { u_index },
                    gain: a.actuator.optimal_force,
                    lower: a.actuator.min_control,
                    upper: a.actuator.max_control,
                });
                continue;
            }
            ForceKind::PathActuator(a) => {
                out.push(Actuator {
                    name: f.name.clone(),
                    kind: ActuatorKind::Path { path: path()? },
                    gain: a.actuator.optimal_force,
                    lower: a.actuator.min_control,
                    upper: a.actuator.max_control,
                });
                continue;
            }
            _ => {
                return Err(AnalysisError::Options(format!(
                    "actuator {:?} ({}) is not supported by static optimization yet",
                    f.name,
                    f.kind.type_name()
                )))
            }
        };
        let k = forces.muscle_index(&f.name).ok_or_else(|| {
            AnalysisError::Options(format!("muscle {:?} is not in the force set", f.name))
        })?;
        out.push(Actuator {
            name: f.name.clone(),
            kind: ActuatorKind::Muscle {
                path: path()?,
                model: forces.muscles()[k].model.clone(),
            },
            gain: if physiology {
                f64::NAN
            } else {
                common.max_isometric_force
            },
            lower: common.min_control,
            upper: common.max_control,
        });
    }
    Ok(out)
}

/// Runs the loads of the non-actuator forces once and keeps them.
struct Recorder<'a> {
    inner: ModelForces<'a>,
    body: Vec<f64>,
    mobility: Vec<f64>,
}

impl ForceModel for Recorder<'_> {
    fn calc_force(
        &mut self,
        input: &ForceInput<'_>,
        out: &mut ForceOutput<'_>,
    ) -> std::result::Result<(), SimbodyError> {
        self.inner.calc_force(input, out)?;
        self.body.clear();
        self.body.extend_from_slice(out.body_forces);
        self.mobility.clear();
        self.mobility.extend_from_slice(out.mobility_forces);
        Ok(())
    }
}

/// Recorded loads plus a unit generalized force on one mobility.
struct Fixed<'a> {
    body: &'a [f64],
    mobility: &'a [f64],
    unit: usize,
}

impl ForceModel for Fixed<'_> {
    fn calc_force(
        &mut self,
        _input: &ForceInput<'_>,
        out: &mut ForceOutput<'_>,
    ) -> std::result::Result<(), SimbodyError> {
        out.body_forces.copy_from_slice(self.body);
        out.mobility_forces.copy_from_slice(self.mobility);
        out.mobility_forces[self.unit] += 1.0;
        Ok(())
    }
}

/// Runs StaticOptimization over every frame of `motion` (read as AnalyzeTool does, see
/// [`CoordinateMotion`]). `osim` must be the typed model `model` was built from.
pub fn static_optimization(
    osim: &OsimModel,
    model: &Arc<Model>,
    motion: &CoordinateMotion,
    options: &StaticOptimizationOptions,
) -> Result<StaticOptimizationResults> {
    let p = options.activation_exponent;
    if !(p.is_finite() && p > 1.0) {
        return Err(AnalysisError::Options(format!(
            "activation_exponent must be a finite number > 1, got {p}"
        )));
    }
    let mut working = with_reserves(osim, &options.reserves)?;
    if !options.use_model_force_set {
        working = coordinate_actuators_for_muscles(&working, model);
    }
    let build = |m: &OsimModel| {
        ForceSet::build(m, model, &ForceSetOptions::default())
            .map_err(|e| AnalysisError::Options(format!("forces of the model: {e}")))
    };
    let all = build(&working)?;
    let acts = actuators(&working, model, &all, options.use_muscle_physiology)?;
    // the other forces: the working model with every actuator disabled
    let mut passive = working.clone();
    for f in passive.forces.iter_mut().filter(|f| is_actuator(f)) {
        f.applies_force = false;
    }
    let others = Arc::new(build(&passive)?);
    let forward = Forward::new(model.clone(), others.clone())
        .map_err(|e| AnalysisError::Options(format!("building the Simbody system: {e}")))?;
    let sys = forward.system();
    let controls = ConstantControls::new(vec![0.0; others.num_controls()]);
    let mut ws = ForceWorkspace::new(model, &others);

    // free coordinates (rows) in multibody-tree order, and their target accelerations
    let coords = model.coordinates();
    let mut free: Vec<usize> = (0..coords.len())
        .filter(|&i| !(coords[i].locked || coords[i].prescribed || coords[i].dependent))
        .collect();
    free.sort_by_key(|&i| coords[i].u_index);
    let nf = free.len();
    let na = acts.len();
    if na < nf {
        return Err(AnalysisError::Options(format!(
            "over-constrained: {na} actuators for {nf} free coordinates (OpenSim needs at least \
             as many actuators as degrees of freedom)"
        )));
    }
    let nc = coords.len();
    let ns = motion.num_sweep_frames();
    let speed_splines: Vec<Function> = free
        .iter()
        .map(|&i| {
            let col: Vec<f64> = (0..ns).map(|k| motion.sweep_u[k * nc + i]).collect();
            Function::gcv_spline(3, 0.0, motion.sweep_times.clone(), col).map_err(|e| {
                AnalysisError::Motion {
                    source_name: motion.source_name.clone(),
                    message: format!(
                        "fitting the quintic GCV spline of the speed of {:?}: {e}",
                        coords[i].name
                    ),
                }
            })
        })
        .collect::<Result<_>>()?;

    let (configurations, mut warnings) =
        tracked_configurations(model, motion, options.assembly_passes).map_err(|e| {
            AnalysisError::Frame {
                frame: 0,
                time: motion.times.first().copied().unwrap_or(f64::NAN),
                message: format!("assembly: {e}"),
            }
        })?;

    // outputs
    let name = options.name.clone().unwrap_or_else(|| osim.name.clone());
    let mut activations = Table::new(
        "Static Optimization",
        acts.iter().map(|a| a.name.clone()).collect(),
    );
    // OpenSim's Storage-based ForceReporter labels a CoordinateLimitForce's energy column
    // plainly `PotentialEnergy` (the forward reporter's `<name>.PotentialEnergy` is handsim's)
    let energy_labels: Vec<String> = all
        .coordinate_limits()
        .iter()
        .map(|l| format!("{}.PotentialEnergy", l.model.name()))
        .collect();
    let report_labels: Vec<String> = all
        .report_labels(&working)
        .into_iter()
        .map(|l| {
            if energy_labels.contains(&l) {
                "PotentialEnergy".to_string()
            } else {
                l
            }
        })
        .collect();
    let act_columns: Vec<Option<usize>> = acts
        .iter()
        .map(|a| report_labels.iter().position(|l| *l == a.name))
        .collect();
    activations.push_description_text("This file contains static optimization results.\n\n");
    let mut forces_table = Table::new("ModelForces", report_labels.clone());
    forces_table.push_description_text(FORCE_REPORTER_DESCRIPTION);

    let mut kst = State::new(model.clone()).map_err(|e| AnalysisError::Options(e.to_string()))?;
    let mut st = sys
        .default_state()
        .map_err(|e| AnalysisError::Options(format!("Simbody state: {e}")))?;
    muscle_default_states(&others, sys, &mut st)
        .map_err(|e| AnalysisError::Options(format!("muscle states: {e}")))?;
    let (nq, nu) = (sys.nq(), sys.nu());
    let mut q = vec![0.0; nq];
    let mut u = vec![0.0; nu];
    let mut udot0 = vec![0.0; nu];
    let mut udot = vec![0.0; nu];
    let mut optimizer = StaticOptimizer::new(StaticOptSettings {
        max_iterations: options.optimizer_max_iterations.max(1),
        ..StaticOptSettings::default()
    });
    let mut infeasible = Vec::new();
    let mut frame_seconds = Vec::with_capacity(motion.num_frames());
    for (k, qk) in configurations.iter().enumerate() {
        let started = Instant::now();
        let t = motion.times[k];
        // a locked coordinate's speed: 0 (Model::assemble projects it onto its lock)
        let uk: Vec<f64> = motion
            .u_frame(k)
            .iter()
            .zip(coords)
            .map(|(&u, c)| if c.locked { 0.0 } else { u })
            .collect();
        let uk = uk.as_slice();
        let fail = |message: String| AnalysisError::Frame {
            frame: k,
            time: t,
            message,
        };
        let sim = |e: SimbodyError| fail(e.to_string());

        // kinematics: path lengths, speeds, unit-force generalized forces
        kst.set_time(t);
        kst.set_all_q(qk).map_err(|e| fail(e.to_string()))?;
        kst.set_all_u(uk).map_err(|e| fail(e.to_string()))?;
        kst.realize().map_err(|e| fail(e.to_string()))?;
        let mut columns: Vec<Vec<f64>> = Vec::with_capacity(na);
        let mut gains = Vec::with_capacity(na);
        for a in &acts {
            let (g, gain) = match &a.kind {
                ActuatorKind::Muscle { path, model: m } => {
                    let g = kst
                        .path_generalized_forces(*path)
                        .map_err(|e| fail(format!("{}: {e}", a.name)))?
                        .to_vec();
                    let gain = if a.gain.is_nan() {
                        let length = kst.path_length(*path);
                        let speed = kst
                            .lengthening_speed(*path)
                            .map_err(|e| fail(format!("{}: {e}", a.name)))?;
                        inextensible_active_force(m, length, speed)
                            .map_err(|e| fail(format!("{}: {e}", a.name)))?
                    } else {
                        a.gain
                    };
                    (g, gain)
                }
                ActuatorKind::Path { path } => (
                    kst.path_generalized_forces(*path)
                        .map_err(|e| fail(format!("{}: {e}", a.name)))?
                        .to_vec(),
                    a.gain,
                ),
                ActuatorKind::Coordinate { u_index } => {
                    let mut g = vec![0.0; nu];
                    g[*u_index] = 1.0;
                    (g, a.gain)
                }
            };
            columns.push(g);
            gains.push(gain);
        }

        // dynamics: u̇(0) with the other forces, then K's free columns
        for (i, c) in coords.iter().enumerate() {
            q[c.q_index] = qk[i];
            u[c.u_index] = uk[i];
        }
        st.set_time(t);
        st.set_q(&q).map_err(sim)?;
        st.set_u(&u).map_err(sim)?;
        let mut rec = Recorder {
            inner: ModelForces {
                model,
                forces: &others,
                controls: &controls,
                workspace: &mut ws,
            },
            body: Vec::new(),
            mobility: Vec::new(),
        };
        sys.realize_with_force(&mut st, Stage::Acceleration, &mut rec)
            .map_err(sim)?;
        let (body, mobility) = (
            std::mem::take(&mut rec.body),
            std::mem::take(&mut rec.mobility),
        );
        drop(rec);
        st.udot(&mut udot0).map_err(sim)?;
        let mut kf = DMatrix::<f64>::zeros(nf, nu); // rows of K at the free mobilities
        for (r, &i) in free.iter().enumerate() {
            let mut unit = Fixed {
                body: &body,
                mobility: &mobility,
                unit: coords[i].u_index,
            };
            sys.realize_with_force(&mut st, Stage::Acceleration, &mut unit)
                .map_err(sim)?;
            st.udot(&mut udot).map_err(sim)?;
            for m in 0..nu {
                // K is symmetric: column u_index(i) is row r of K_f
                kf[(r, m)] = udot[m] - udot0[m];
            }
        }
        let kff = DMatrix::from_fn(nf, nf, |r, s| kf[(r, coords[free[s]].u_index)]);
        let lu = kff.lu();
        let mut a_acc = DMatrix::<f64>::zeros(nf, na);
        for (j, g) in columns.iter().enumerate() {
            let v = &kf * DVector::from_column_slice(g);
            a_acc.set_column(j, &(v * gains[j]));
        }
        let target = DVector::from_iterator(
            nf,
            free.iter()
                .zip(&speed_splines)
                .map(|(&i, s)| s.d1(t) - udot0[coords[i].u_index]),
        );
        let (matrix, rhs) = match (lu.solve(&a_acc), lu.solve(&target)) {
            (Some(a), Some(b)) => (a, b),
            _ => {
                return Err(fail(
                    "the free coordinates' inverse mass block is singular".to_string(),
                ))
            }
        };
        let problem = StaticOptProblem::new(
            matrix,
            rhs,
            DVector::from_iterator(na, acts.iter().map(|a| a.lower)),
            DVector::from_iterator(na, acts.iter().map(|a| a.upper)),
        )
        .and_then(|pr| pr.with_exponent(p))
        .map_err(|e| fail(format!("static optimization problem: {e}")))?;
        let x = match optimizer.solve(&problem) {
            Ok(sol) => sol.controls,
            Err(StaticOptError::Infeasible(inf)) => {
                infeasible.push(InfeasibleFrame {
                    frame: k,
                    time: t,
                    missing: inf
                        .shortfalls
                        .iter()
                        .map(|s| MissingForce {
                            coordinate: coords[free[s.row]].name.clone(),
                            required: s.required,
                            missing: s.missing,
                        })
                        .collect(),
                });
                inf.closest.clone()
            }
            Err(e) => {
                warnings.push(format!("frame {k} (t = {t} s): {e}"));
                DVector::from_element(na, f64::NAN)
            }
        };
        frame_seconds.push(started.elapsed().as_secs_f64());

        // rows: controls, and the force reporter
        activations
            .push_row(t, x.as_slice())
            .map_err(|e| fail(e.to_string()))?;
        let mut values = crate::dynamics::model_forces::report_values(&others, &ws, &q, &u);
        values.resize(report_labels.len(), 0.0);
        for (j, col) in act_columns.iter().enumerate() {
            if let Some(c) = col {
                values[*c] = x[j] * gains[j];
            }
        }
        forces_table
            .push_row(t, &values)
            .map_err(|e| fail(e.to_string()))?;
    }
    Ok(StaticOptimizationResults {
        name,
        activations,
        forces: forces_table,
        infeasible,
        warnings,
        frame_seconds,
    })
}

/// A muscle's `calcInextensibleTendonActiveFiberForce(s, 1)` (N), or why it has none.
fn inextensible_active_force(
    m: &MuscleModel,
    length: f64,
    speed: f64,
) -> std::result::Result<f64, String> {
    match m {
        MuscleModel::Millard2012(m) => {
            Ok(m.inextensible_tendon_active_fiber_force(1.0, length, speed))
        }
        MuscleModel::Thelen2003(m) => m
            .inextensible_tendon_active_fiber_force(1.0, length, speed)
            .ok_or_else(|| "the Thelen force-velocity inversion did not converge".to_string()),
        // Not reproduced yet: refused by name rather than given a made-up capacity.
        MuscleModel::Schutte1993(_) | MuscleModel::Delp1990(_) => Err(
            "static optimisation with use_muscle_physiology does not support the deprecated \
             muscle types (Schutte1993Muscle_Deprecated, Delp1990Muscle_Deprecated) yet; run \
             with --ignore-muscle-physiology"
                .to_string(),
        ),
    }
}
