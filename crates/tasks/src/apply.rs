//! Applying a loaded task: read the base model, apply the edits in order to a copy, set the
//! initial posture, and type the remaining sections against the result.

use std::path::PathBuf;

use handsim_osim::{ForceKind, Model, ReadOptions};
use serde::Serialize;

use crate::controls::{Control, ControlTable, ControlValue};
use crate::edits::{apply_edit, EditReport, Editor};
use crate::error::{ErrorKind, TaskError};
use crate::grasp_plan::{grasp_plan, GraspPlan};
use crate::kinematics::TaskKinematics;
use crate::load::Task;
use crate::sections::{self, FreeParameters, OptimizerPlan, Output, Simulation, Term};

/// What `apply` needs besides the task.
pub struct ApplyOptions<'a> {
    /// Folder generated meshes are written to (and referenced from the model by absolute path).
    pub mesh_folder: PathBuf,
    /// The simulator's kinematics, for edits that need it (`recompute_tendon_slack`,
    /// `add_weld_constraint` with `at_initial_posture`).
    pub kinematics: Option<&'a dyn TaskKinematics>,
}

/// A task applied to its base model.
#[derive(Clone, Debug, Serialize)]
pub struct AppliedTask {
    /// Task name.
    pub name: String,
    /// The edited model (initial posture set as coordinates' default values).
    #[serde(skip)]
    pub model: Model,
    /// Controls: which muscles each drives, free or fixed.
    pub controls: ControlTable,
    /// The initial posture, `(coordinate index, name, SI value)`.
    pub initial_posture: Vec<(usize, String, f64)>,
    /// `[initial_posture] grasp`, typed: solved by the simulator (`handsim::grasp::solve_grasp`),
    /// which then writes the closed fingers into `model` and `initial_posture`. Until then the
    /// fingers are where `[initial_posture]` put them.
    pub grasp: Option<GraspPlan>,
    /// Simulation settings.
    pub simulation: Simulation,
    /// Outputs.
    pub outputs: Vec<Output>,
    /// Free parameters.
    pub parameters: FreeParameters,
    /// Objective terms.
    pub objective: Vec<Term>,
    /// Optimiser settings, if given.
    pub optimizer: Option<OptimizerPlan>,
    /// What each edit changed.
    pub report: Vec<EditReport>,
    /// Mesh files written.
    pub generated_meshes: Vec<PathBuf>,
}

impl AppliedTask {
    /// Sets each muscle's `default_activation` to its control (the authors' scripts do this so
    /// activation starts at its value), given the free controls' values in parameter order.
    pub fn set_default_activations(&self, model: &mut Model, free_values: &[f64]) {
        for (force, value) in self
            .controls
            .muscle_controls(&self.parameters.controls, free_values)
        {
            set_default_activation(model, force, value);
        }
    }
}

fn set_default_activation(model: &mut Model, force: usize, value: f64) {
    match model.forces.get_mut(force).map(|f| &mut f.kind) {
        Some(ForceKind::Millard2012(m)) => m.default_activation = value,
        Some(ForceKind::Thelen2003(m)) => m.default_activation = value,
        _ => {}
    }
}

/// Applies `task` to its base model.
pub fn apply_task(task: &Task, options: &ApplyOptions<'_>) -> Result<AppliedTask, TaskError> {
    let model_at = task.at(task.model.file, &task.model.value);
    let base = handsim_osim::read(&task.model_path, &ReadOptions::default())
        .map_err(|e| {
            TaskError::at(
                ErrorKind::Model,
                &model_at,
                format!("reading base model: {e}"),
            )
        })?
        .model;
    let controls = ControlTable {
        controls: base
            .muscles()
            .map(|(_, f)| Control {
                name: f.name.clone(),
                muscles: vec![f.name.clone()],
                forces: Vec::new(),
                value: ControlValue::Unassigned,
            })
            .collect(),
        default_activation_from_controls: false,
    };
    let mut ed = Editor {
        task,
        file: task.model.file,
        model: base,
        controls,
        kinematics: options.kinematics,
        mesh_folder: options.mesh_folder.clone(),
        generated_meshes: Vec::new(),
    };
    let mut report = Vec::new();
    for (index, e) in task.edits.iter().enumerate() {
        ed.file = e.file;
        let location = task.at(e.file, &e.value);
        let (kind, changes) = apply_edit(&mut ed, e.value.get_ref())?;
        report.push(EditReport {
            index,
            kind,
            location,
            changes,
        });
    }
    let posture = crate::edits::initial_posture(&mut ed)?;
    for &(c, v) in &posture {
        ed.model.coordinates[c].default_value = v;
    }
    let Editor {
        mut model,
        mut controls,
        generated_meshes,
        ..
    } = ed;
    // Resolve control muscles to force indices of the final model.
    for c in &mut controls.controls {
        c.forces = c
            .muscles
            .iter()
            .filter_map(|m| model.force_index(m))
            .collect();
    }
    let simulation = sections::simulation(task)?;
    let outputs = sections::outputs(task, &model)?;
    let parameters = sections::parameters(task, &mut controls)?;
    if let Some(c) = controls
        .controls
        .iter()
        .find(|c| c.value == ControlValue::Unassigned)
    {
        let at = task.parameters.as_ref().map_or(model_at.clone(), |p| {
            task.at(
                p.file,
                p.value.controls.first().expect("parameters list controls"),
            )
        });
        return Err(TaskError::at(
            ErrorKind::InvalidValue,
            &at,
            format!(
                "control {:?} is neither free ([parameters] controls) nor fixed (fix_controls)",
                c.name
            ),
        ));
    }
    if controls.default_activation_from_controls {
        for c in &controls.controls {
            if let ControlValue::Fixed(v) = c.value {
                for &f in &c.forces {
                    set_default_activation(&mut model, f, v);
                }
            }
        }
    }
    let grasp = grasp_plan(task, &model)?;
    let objective = sections::objective(task, &model, &outputs)?;
    let optimizer = sections::optimizer(task)?;
    Ok(AppliedTask {
        name: task.name.clone(),
        initial_posture: posture
            .iter()
            .map(|&(c, v)| (c, model.coordinates[c].name.clone(), v))
            .collect(),
        grasp,
        model,
        controls,
        simulation,
        outputs,
        parameters,
        objective,
        optimizer,
        report,
        generated_meshes,
    })
}
