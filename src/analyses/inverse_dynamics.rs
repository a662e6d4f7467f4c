//! OpenSim's InverseDynamicsTool on a coordinates file: per frame, the generalized forces that,
//! with the model's own forces (those not excluded) and gravity, produce the motion's
//! accelerations, constraints ignored.
//!
//! What the tool does (`Tools/InverseDynamicsTool.cpp`, `Simulation/InverseDynamicsSolver.cpp`),
//! and so this module:
//! 1. the file's columns, low-pass filtered if asked (padding first, as AnalyzeTool), Rotational
//!    columns converted from degrees (not Coupled ones, behaviour 11), each fitted with the
//!    interpolating quintic GCV spline; a coordinate without a column is the constant
//!    `default_value` (not 0 as in AnalyzeTool);
//! 2. per frame: q = spline value, u = first derivative, u̇ = second derivative, for **every**
//!    coordinate, dependent and locked ones included — nothing is assembled, and a coupler's
//!    dependent coordinate takes its own column (or its default value, speed 0);
//! 3. the forces named in `forces_to_exclude` are disabled (`Muscles`, `Actuators`, `All` or a
//!    force's name; the tool's default list is empty, its GUI and handsim's CLI use `Muscles`);
//!    every other force acts with zero controls at (q, u);
//! 4. τ = Simbody's `calcResidualForceIgnoringConstraints`: M u̇ + c(q, u) − (applied forces),
//!    one value per mobility, constraints (couplers, locks, prescribed motion) ignored;
//! 5. one column per coordinate in multibody-tree order, `<coord>_moment` for Rotational
//!    coordinates and `<coord>_force` otherwise (Translational **and Coupled**), over every
//!    frame of the (padded) file within `time_range`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use handsim_functions::Function;
use handsim_osim::{ForceKind, Model as OsimModel, MotionType};
use handsim_storage::{NumberFormat, Table};

use super::coordinate_motion::{frame_range, CoordinateMotion, MissingColumns, MotionOptions};
use super::error::{AnalysisError, Result};
use crate::dynamics::{ConstantControls, ForceWorkspace, Forward, ModelForces};
use crate::forces::{ForceSet, ForceSetOptions};
use crate::simbody::{SimbodyError, Stage};
use crate::Model;

/// What InverseDynamicsTool computes and how.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct InverseDynamicsOptions {
    /// `forces_to_exclude`: `Muscles`, `Actuators`, `All` (case-insensitive keywords) or force
    /// names. Default `["Muscles"]` (what OpenSim's GUI writes).
    pub forces_to_exclude: Vec<String>,
    /// `lowpass_cutoff_frequency_for_coordinates`, Hz; `None` = no filtering (OpenSim's −1).
    pub lowpass_hz: Option<f64>,
    /// `time_range` start, s (`None` = −∞: from the first frame of the padded file).
    pub initial_time: Option<f64>,
    /// `time_range` end, s (`None` = +∞).
    pub final_time: Option<f64>,
    /// `output_gen_force_file` (default `inverse_dynamics.sto`).
    pub output_file: String,
}

impl Default for InverseDynamicsOptions {
    fn default() -> Self {
        InverseDynamicsOptions {
            forces_to_exclude: vec!["Muscles".to_string()],
            lowpass_hz: None,
            initial_time: None,
            final_time: None,
            output_file: "inverse_dynamics.sto".to_string(),
        }
    }
}

/// The generalized forces, ready to be written.
#[derive(Clone, Debug)]
pub struct InverseDynamicsResults {
    /// File name to write (`output_gen_force_file`).
    pub file_name: String,
    /// `Inverse Dynamics Generalized Forces`: one `<coord>_moment|_force` column per
    /// coordinate, multibody-tree order (N·m or N).
    pub forces: Table,
    /// Names of the forces that were disabled.
    pub excluded: Vec<String>,
    /// Coordinates without a column (held at their default value) and exclusion names that
    /// matched nothing.
    pub warnings: Vec<String>,
}

impl InverseDynamicsResults {
    /// Writes the table into `dir` (created if missing) in OpenSim's legacy `Storage` layout
    /// with `precision` decimals (OpenSim's default 8); returns the path written.
    pub fn write(&self, dir: &Path, precision: usize) -> Result<PathBuf> {
        write_table(&self.forces, dir, &self.file_name, precision)
    }
}

/// Writes one OpenSim `Storage` file (shared by the inverse analyses).
pub(crate) fn write_table(
    table: &Table,
    dir: &Path,
    file: &str,
    precision: usize,
) -> Result<PathBuf> {
    if !(1..=20).contains(&precision) {
        return Err(AnalysisError::Options(format!(
            "output precision must be 1..=20 decimals, got {precision}"
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| AnalysisError::Write {
        path: dir.to_path_buf(),
        message: format!("cannot create the output folder: {e}"),
    })?;
    let p = dir.join(file);
    handsim_storage::write_legacy(table, &p, NumberFormat::Fixed(precision)).map_err(|e| {
        AnalysisError::Write {
            path: p.clone(),
            message: e.to_string(),
        }
    })?;
    Ok(p)
}

/// Whether force `f` is an actuator (OpenSim's `Actuator` subclasses handsim reads).
pub(crate) fn is_actuator(f: &handsim_osim::Force) -> bool {
    f.is_muscle()
        || matches!(
            f.kind,
            ForceKind::CoordinateActuator(_)
                | ForceKind::PointActuator(_)
                | ForceKind::TorqueActuator(_)
                | ForceKind::PathActuator(_)
        )
}

/// `osim` with the forces named by `exclude` disabled (OpenSim `DynamicsTool::
/// disableModelForces`); returns the copy, the disabled names and warnings for names that
/// matched nothing.
pub(crate) fn disable_forces(
    osim: &OsimModel,
    exclude: &[String],
) -> (OsimModel, Vec<String>, Vec<String>) {
    let mut m = osim.clone();
    let mut warnings = Vec::new();
    for name in exclude {
        let upper = name.to_uppercase();
        let matches = |f: &handsim_osim::Force| match upper.as_str() {
            "ALL" => true,
            "ACTUATORS" => is_actuator(f),
            "MUSCLES" => f.is_muscle(),
            _ => f.name == *name,
        };
        let mut found = false;
        for f in m.forces.iter_mut() {
            if matches(f) {
                f.applies_force = false;
                found = true;
            }
        }
        if !found && !matches!(upper.as_str(), "ALL" | "ACTUATORS" | "MUSCLES") {
            warnings.push(format!(
                "no force or group named {name:?} to exclude (groups are not supported)"
            ));
        }
    }
    let excluded = osim
        .forces
        .iter()
        .zip(&m.forces)
        .filter(|(a, b)| a.applies_force && !b.applies_force)
        .map(|(a, _)| a.name.clone())
        .collect();
    (m, excluded, warnings)
}

/// Per coordinate (typed-model order) the function the tool evaluates: the spline of its
/// column, or the constant default value.
fn coordinate_functions(osim: &OsimModel, motion: &CoordinateMotion) -> Result<Vec<Function>> {
    let n = motion.coordinates.len();
    let ns = motion.num_sweep_frames();
    (0..n)
        .map(|i| {
            let c = &osim.coordinates[i];
            if motion.report.missing.contains(&c.name) {
                return Ok(Function::Constant(c.default_value));
            }
            let col: Vec<f64> = (0..ns).map(|k| motion.sweep_q[k * n + i]).collect();
            Function::gcv_spline(3, 0.0, motion.sweep_times.clone(), col).map_err(|e| {
                AnalysisError::Motion {
                    source_name: motion.source_name.clone(),
                    message: format!("fitting the quintic GCV spline of {:?}: {e}", c.name),
                }
            })
        })
        .collect()
}

/// Runs InverseDynamicsTool on `table` (a coordinates file already read; `source_name` names it
/// in messages). `osim` must be the typed model `model` was built from.
pub fn inverse_dynamics(
    osim: &OsimModel,
    model: &Arc<Model>,
    table: &Table,
    source_name: &str,
    options: &InverseDynamicsOptions,
) -> Result<InverseDynamicsResults> {
    let motion = CoordinateMotion::from_table(
        osim,
        table,
        source_name,
        &MotionOptions {
            missing: MissingColumns::DefaultValue,
            lowpass_hz: options.lowpass_hz,
            ..MotionOptions::default()
        },
    )?;
    let functions = coordinate_functions(osim, &motion)?;
    let mut warnings: Vec<String> = motion
        .report
        .missing
        .iter()
        .map(|c| format!("no column for coordinate {c:?}: held at its default value"))
        .collect();

    // the model's forces minus the excluded ones, at zero controls
    let (enabled, excluded, w) = disable_forces(osim, &options.forces_to_exclude);
    warnings.extend(w);
    let forces = ForceSet::build(&enabled, model, &ForceSetOptions::default())
        .map_err(|e| AnalysisError::Options(format!("forces of the model: {e}")))?;
    let forces = Arc::new(forces);
    let forward = Forward::new(model.clone(), forces.clone())
        .map_err(|e| AnalysisError::Options(format!("building the Simbody system: {e}")))?;
    let sys = forward.system();
    let controls = ConstantControls::new(vec![0.0; forces.num_controls()]);
    let mut ws = ForceWorkspace::new(model, &forces);

    // frames: the padded file's range clipped to time_range (OpenSim findIndex at both ends)
    let times = &motion.sweep_times;
    let start = options.initial_time.map_or(times[0], |t| t.max(times[0]));
    let end = options
        .final_time
        .map_or(times[times.len() - 1], |t| t.min(times[times.len() - 1]));
    let (first, last) = frame_range(times, Some(start), Some(end)).ok_or_else(|| {
        AnalysisError::Options(format!(
            "no frame in the time range [{start}, {end}] s (file covers [{}, {}] s)",
            times[0],
            times[times.len() - 1]
        ))
    })?;

    // columns in multibody-tree (u) order
    let coords = model.coordinates();
    let mut tree: Vec<usize> = (0..coords.len()).collect();
    tree.sort_by_key(|&i| coords[i].u_index);
    let labels: Vec<String> = tree
        .iter()
        .map(|&i| {
            let c = &osim.coordinates[i];
            let suffix = if c.motion_type == MotionType::Rotational {
                "_moment"
            } else {
                "_force"
            };
            format!("{}{suffix}", c.name)
        })
        .collect();
    let mut out = Table::new("Inverse Dynamics Generalized Forces", labels);

    let mut st = sys
        .default_state()
        .map_err(|e| AnalysisError::Options(format!("Simbody state: {e}")))?;
    muscle_default_states(&forces, sys, &mut st)
        .map_err(|e| AnalysisError::Options(format!("muscle states: {e}")))?;
    let (nq, nu) = (sys.nq(), sys.nu());
    let mut q = vec![0.0; nq];
    let mut u = vec![0.0; nu];
    let mut udot = vec![0.0; nu];
    let mut tau = vec![0.0; nu];
    for (k, &t) in times.iter().enumerate().take(last + 1).skip(first) {
        let fail = |e: SimbodyError| AnalysisError::Frame {
            frame: k - first,
            time: t,
            message: e.to_string(),
        };
        for (i, c) in coords.iter().enumerate() {
            q[c.q_index] = functions[i].value1(t);
            u[c.u_index] = functions[i].d1(t);
            udot[c.u_index] = functions[i].d2(t);
        }
        st.set_time(t);
        st.set_q(&q).map_err(fail)?;
        st.set_u(&u).map_err(fail)?;
        let mut force = ModelForces {
            model,
            forces: &forces,
            controls: &controls,
            workspace: &mut ws,
        };
        sys.realize_with_force(&mut st, Stage::Dynamics, &mut force)
            .map_err(fail)?;
        sys.residual_forces(&st, &udot, &mut tau).map_err(fail)?;
        let row: Vec<f64> = tree.iter().map(|&i| tau[coords[i].u_index]).collect();
        out.push_row(t, &row).map_err(|e| AnalysisError::Frame {
            frame: k - first,
            time: t,
            message: e.to_string(),
        })?;
    }
    Ok(InverseDynamicsResults {
        file_name: options.output_file.clone(),
        forces: out,
        excluded,
        warnings,
    })
}

/// Muscle states at `initSystem` (activation = `default_activation`, fibre length its
/// initial value), as the state OpenSim's tools start from; only muscles that are not excluded
/// read them.
pub(crate) fn muscle_default_states(
    forces: &ForceSet,
    sys: &crate::simbody::System,
    st: &mut crate::simbody::State,
) -> std::result::Result<(), SimbodyError> {
    let mut z = vec![0.0; forces.num_states()];
    for m in forces.muscles() {
        if let Some(i) = m.activation_state {
            z[i] = m.model.parameters().default_activation;
        }
        if let Some(i) = m.fiber_length_state {
            z[i] = m.model.initial_fiber_length();
        }
    }
    sys.set_z(st, &z)
}
