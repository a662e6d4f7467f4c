//! The initial grasp posture of a task file: applies the task, closes each finger onto the
//! surface its `[initial_posture] grasp` names, and prints the per-segment table (final joint
//! values, why each joint stopped, each segment's penetration) and the solver's wall time.
//!
//! ```text
//! cargo run --release --example grasp_table [-- TASK.toml [MESH_FOLDER]]
//! ```
//!
//! Default task: `tasks/hand-grip.toml` (our hand model, shipped). Exits with an error if a
//! segment starts deeper than the grasp's `max_penetration`.

use std::path::PathBuf;
use std::time::Instant;

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let task_file = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tasks/hand-grip.toml"));
    let meshes = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("handsim_grasp_table_meshes"));
    let task = handsim_tasks::load_task(&task_file)?;
    let options = handsim_tasks::ApplyOptions {
        mesh_folder: meshes,
        kinematics: None,
    };
    let mut applied = handsim_tasks::apply_task(&task, &options)?;
    let start = Instant::now();
    let Some(report) = handsim::grasp::solve_grasp(&mut applied)? else {
        println!("{}: no [initial_posture] grasp", task_file.display());
        return Ok(());
    };
    let seconds = start.elapsed().as_secs_f64();
    println!("{}", task_file.display());
    print!("{}", report.table());
    println!("solved in {seconds:.2} s");
    report.check()?;
    Ok(())
}
