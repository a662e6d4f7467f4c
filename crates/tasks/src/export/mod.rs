//! `handsim task export`: a task as an experiment OpenSim 4.6 runs by itself — the edited
//! model with its contact meshes beside it and the task's controls as a `PrescribedController`,
//! a `ForwardTool` setup, the control values and a README.
//!
//! | file | what |
//! |---|---|
//! | `<task>.osim` | the edited model ([`crate::AppliedTask::model`]): initial posture = default values, `default_activation` = control when the task says so, controller `task_controls` |
//! | contact meshes | copied beside the model, `ContactMesh` `filename` = the bare file name (OpenSim opens it relative to the model file) |
//! | `<task>_forward_setup.xml` | ForwardTool: times and accuracy of `[simulation]`, equilibrated muscles, ForceReporter (+ constraint forces), JointReaction of the `weld_reaction` joints |
//! | `controls.json` | the free controls' values, name → value (readable by [`ControlValues::from_json`]) |
//! | `README.txt` | how to run it (`opensim-cmd run-tool`, Python) and what cannot be expressed |
//!
//! Every file is written atomically (temporary file, then rename). What ForwardTool cannot
//! express (another integrator, a report interval) is written as a note into the setup and
//! the README and returned in [`TaskExport::notes`]; a task OpenSim would run differently
//! (a controller of the base model already driving a task muscle) is an
//! [`ErrorKind::Unexportable`] error naming the component.

mod contact_meshes;
mod control_values;
mod forward_setup;
mod prescribed_controller;
mod readme;
mod write_atomic;

use std::path::{Path, PathBuf};

use handsim_osim::FrameRef;
use serde::Serialize;

pub use control_values::ControlValues;
pub use forward_setup::{MAX_STEP, MIN_STEP, RESULTS_DIRECTORY, STEP_LIMIT};
pub use prescribed_controller::CONTROLLER_NAME;

use crate::apply::AppliedTask;
use crate::controls::ControlValue;
use crate::error::{ErrorKind, TaskError};
use crate::sections::OutputKind;
use contact_meshes::relocate_contact_meshes;
use forward_setup::{forward_setup_xml, simulation_notes, ReactionRecord};
use prescribed_controller::prescribed_controller;
use readme::{readme_text, ReadmeFacts};
use write_atomic::write_atomic;

/// What an export wrote.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskExport {
    /// The export folder.
    pub folder: PathBuf,
    /// The model file (`<folder>/<task>.osim`).
    pub model_file: PathBuf,
    /// The ForwardTool setup (`<folder>/<task>_forward_setup.xml`).
    pub setup_file: PathBuf,
    /// `<folder>/controls.json`.
    pub controls_file: PathBuf,
    /// `<folder>/README.txt`.
    pub readme_file: PathBuf,
    /// Contact mesh files copied into the folder.
    pub meshes: Vec<PathBuf>,
    /// The ForwardTool's `name` (its results are `results/<name>_*.sto`).
    pub tool_name: String,
    /// Every control, `(name, value, free?)`, in the task's control order.
    pub controls: Vec<(String, f64, bool)>,
    /// What ForwardTool cannot express of the task (also in the setup and the README).
    pub notes: Vec<String>,
}

/// A file stem from a task name: characters other than letters, digits, `-`, `_`, `.` become
/// `_`.
pub fn export_stem(task_name: &str) -> String {
    let s: String = task_name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with('.') {
        format!("task{s}")
    } else {
        s
    }
}

/// The frame a JointReaction analysis names: `ground`, a body's name, an offset frame's path.
fn frame_name(model: &handsim_osim::Model, f: FrameRef) -> String {
    match f {
        FrameRef::Ground => "ground".into(),
        FrameRef::Body(b) => model.bodies[b].name.clone(),
        FrameRef::Offset(o) => model.offset_frames[o]
            .path
            .trim_start_matches('/')
            .to_string(),
    }
}

/// Exports `task` with its free controls at `values` into folder `out` (created if missing;
/// files of an earlier export there are replaced).
///
/// # Errors
/// Control values: see [`ControlValues::free_values`]. [`ErrorKind::Io`] naming a file that
/// cannot be written or a mesh that cannot be copied; [`ErrorKind::Unexportable`] /
/// [`ErrorKind::DuplicateName`] for a model OpenSim would run differently (see
/// [`CONTROLLER_NAME`]).
pub fn export_task(
    task: &AppliedTask,
    values: &ControlValues,
    out: &Path,
) -> Result<TaskExport, TaskError> {
    let free_values = values.free_values(task)?;
    std::fs::create_dir_all(out).map_err(|e| {
        TaskError::bare(
            ErrorKind::Io,
            format!("export: cannot create folder {}: {e}", out.display()),
        )
    })?;
    let stem = export_stem(&task.name);
    let model_name = format!("{stem}.osim");
    let setup_name = format!("{stem}_forward_setup.xml");

    let mut model = task.model.clone();
    let muscle_controls = task
        .controls
        .muscle_controls(&task.parameters.controls, &free_values);
    if task.controls.default_activation_from_controls {
        task.set_default_activations(&mut model, &free_values);
    }
    let controller = prescribed_controller(&model, &muscle_controls)?;
    model.controllers.push(controller);
    let meshes = relocate_contact_meshes(&mut model, out)?;
    model.folder = Some(out.to_path_buf());

    let model_file = out.join(&model_name);
    let text = handsim_osim::to_xml_string(&model);
    write_atomic(&model_file, text.as_bytes())?;

    let notes = simulation_notes(&task.simulation);
    let reactions: Vec<ReactionRecord> = task
        .outputs
        .iter()
        .filter_map(|o| match &o.kind {
            OutputKind::WeldReaction {
                joint,
                expressed_in,
            } => Some(ReactionRecord {
                joint: model.joints[*joint].name.clone(),
                frame: frame_name(&model, *expressed_in),
            }),
            _ => None,
        })
        .collect();
    let setup = forward_setup_xml(&stem, &model_name, &task.simulation, &reactions, &notes);
    let setup_file = out.join(&setup_name);
    write_atomic(&setup_file, setup.as_bytes())?;

    let controls: Vec<(String, f64, bool)> = task
        .controls
        .controls
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c.value {
            ControlValue::Fixed(v) => Some((c.name.clone(), v, false)),
            ControlValue::Free => task
                .parameters
                .controls
                .iter()
                .position(|&f| f == i)
                .map(|k| (c.name.clone(), free_values[k], true)),
            ControlValue::Unassigned => None,
        })
        .collect();
    let free_map: serde_json::Map<String, serde_json::Value> = task
        .parameters
        .controls
        .iter()
        .zip(&free_values)
        .map(|(&i, &v)| (task.controls.controls[i].name.clone(), v.into()))
        .collect();
    let mut json = serde_json::to_string_pretty(&serde_json::Value::Object(free_map))
        .expect("a map of numbers serialises");
    json.push('\n');
    let controls_file = out.join("controls.json");
    write_atomic(&controls_file, json.as_bytes())?;

    let mesh_names: Vec<String> = meshes
        .iter()
        .filter_map(|m| m.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    let weld_joints: Vec<String> = reactions.iter().map(|r| r.joint.clone()).collect();
    let readme = readme_text(&ReadmeFacts {
        task: &task.name,
        tool_name: &stem,
        model_file: &model_name,
        setup_file: &setup_name,
        meshes: &mesh_names,
        controls: &controls,
        notes: &notes,
        initial_time: task.simulation.initial_time,
        final_time: task.simulation.final_time,
        weld_joints: &weld_joints,
    });
    let readme_file = out.join("README.txt");
    write_atomic(&readme_file, readme.as_bytes())?;

    Ok(TaskExport {
        folder: out.to_path_buf(),
        model_file,
        setup_file,
        controls_file,
        readme_file,
        meshes,
        tool_name: stem,
        controls,
        notes,
    })
}
