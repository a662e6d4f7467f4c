//! `handsim task grasp TASK [--mesh-folder DIR] [--json]`: apply a task file, close its fingers
//! onto the surface its `[initial_posture] grasp` names (`handsim::grasp::solve_grasp`) and
//! print the per-segment table (or the report as JSON). Fails, after printing, if a segment
//! starts deeper than the grasp's `max_penetration` (a located error).

use std::path::PathBuf;

use clap::Args as ClapArgs;

/// Arguments of `handsim task grasp`.
#[derive(ClapArgs, Debug)]
pub struct Args {
    /// The task file (`handsim-task-1` TOML) with an `[initial_posture] grasp`.
    pub task: PathBuf,
    /// Folder the task's generated contact meshes are written to (default: a temporary one).
    #[arg(long)]
    pub mesh_folder: Option<PathBuf>,
    /// Print the report as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `handsim task grasp`.
pub fn run(args: &Args) -> Result<(), String> {
    let task = handsim_tasks::load_task(&args.task).map_err(|e| e.to_string())?;
    let mesh_folder = args.mesh_folder.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("handsim-task-grasp-{}", std::process::id()))
    });
    let options = handsim_tasks::ApplyOptions {
        mesh_folder,
        kinematics: None,
    };
    let mut applied = handsim_tasks::apply_task(&task, &options).map_err(|e| e.to_string())?;
    let report = handsim::grasp::solve_grasp(&mut applied)
        .map_err(|e| e.to_string())?
        .ok_or_else(|| {
            format!(
                "{}: the task has no [initial_posture] grasp",
                args.task.display()
            )
        })?;
    if args.json {
        let text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        println!("{text}");
    } else {
        print!("{}", report.table());
    }
    report.check().map_err(|e| e.to_string())
}
