//! `handsim task export`: a task file as an experiment OpenSim 4.6 runs by itself.
//!
//! ```text
//! handsim task export tasks/arms-grip.toml (--controls FILE.json | --controls-at VALUE) --out DIR
//! ```
//!
//! Writes into `DIR` (see `handsim_tasks::export_task` and docs/task-format.md): `<task>.osim`
//! (the edited model, its controls as the PrescribedController `task_controls`), its contact
//! meshes beside it (relative file names), `<task>_forward_setup.xml` (ForwardTool),
//! `controls.json` and `README.txt`; every file atomically. `--controls` is a JSON object of
//! free control name → value; an unknown or missing free control is an error listing the
//! free controls.
//!
//! Tasks whose edits need the simulator's kinematics (`recompute_tendon_slack`,
//! `add_weld_constraint` with `at_initial_posture`, as in `tasks/arms-pinch.toml`) are refused
//! with an error saying so: this command does not supply `TaskKinematics` yet.

use std::path::PathBuf;

use handsim_tasks::{apply_task, export_task, load_task, ApplyOptions, ControlValues, ErrorKind};

/// Arguments of `handsim task export`.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The task file (`handsim-task-1` TOML).
    pub task: PathBuf,
    /// Free control values: a JSON object of control name → value.
    #[arg(
        long,
        conflicts_with = "controls_at",
        required_unless_present = "controls_at"
    )]
    pub controls: Option<PathBuf>,
    /// Every free control at this value.
    #[arg(long, value_name = "VALUE")]
    pub controls_at: Option<f64>,
    /// The export folder (created if missing; files of an earlier export are replaced).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `handsim task export`.
pub fn run(args: &ExportArgs) -> Result<(), String> {
    let values = match (&args.controls, args.controls_at) {
        (Some(file), _) => {
            let text = std::fs::read_to_string(file)
                .map_err(|e| format!("{}: cannot read controls: {e}", file.display()))?;
            ControlValues::from_json(&text, &file.display().to_string())
                .map_err(|e| e.to_string())?
        }
        (None, Some(v)) => ControlValues::All(v),
        (None, None) => return Err("give --controls FILE.json or --controls-at VALUE".into()),
    };
    let task = load_task(&args.task).map_err(|e| e.to_string())?;
    // Generated meshes go straight into the export folder, where the export references them.
    let options = ApplyOptions {
        mesh_folder: args.out.clone(),
        kinematics: None,
    };
    let applied = apply_task(&task, &options).map_err(|e| {
        if e.kind == ErrorKind::NeedsSimulator {
            format!(
                "{e}\n`handsim task export` cannot supply the simulator's kinematics \
                 (TaskKinematics) yet, so tasks using recompute_tendon_slack or \
                 add_weld_constraint with at_initial_posture cannot be exported"
            )
        } else {
            e.to_string()
        }
    })?;
    let export = export_task(&applied, &values, &args.out).map_err(|e| e.to_string())?;
    println!(
        "exported task {} to {}:",
        applied.name,
        export.folder.display()
    );
    for f in [
        &export.model_file,
        &export.setup_file,
        &export.controls_file,
        &export.readme_file,
    ]
    .into_iter()
    .chain(&export.meshes)
    {
        println!("  {}", f.display());
    }
    for n in &export.notes {
        println!("note: {n}");
    }
    println!(
        "run it: opensim-cmd run-tool {}",
        export.setup_file.display()
    );
    Ok(())
}
