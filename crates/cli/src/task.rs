//! `handsim task`: task files (`handsim-task-1`) through the runner of the facade.
//!
//! ```text
//! handsim task show TASK [--json] [--mesh-folder DIR]
//! handsim task run TASK (--controls FILE.json | --controls-at VALUE) --out DIR
//!                  [--final-time T] [--mesh-folder DIR] [--max-steps N]
//! ```
//!
//! `run` writes `DIR/states.sto`, `DIR/forces.sto` (with the contact forces' records),
//! `DIR/grip.sto` (time, then every output column: components; for a contact output the
//! total, each group and each surface) and `DIR/report.json` (schema `handsim.task/1`: mean
//! grip force by both definitions, digit shares, wrist drift, objective, controls, times,
//! steps, status), each atomically; generated meshes go to `DIR/meshes` unless
//! `--mesh-folder` says otherwise. A failed integration still writes its files (status
//! `failed: …`) and exits with an error. `--controls` is a JSON object, free control name →
//! value; every free control must be given, and only those.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use handsim::task::{RunOptions, TaskOptions, TaskRunner};

/// `handsim task` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum TaskCommand {
    /// The applied task: controls (free, fixed), outputs, objective terms, what each edit did.
    Show(ShowArgs),
    /// One forward run of the task at given control values; writes states.sto, forces.sto,
    /// grip.sto and report.json.
    Run(RunArgs),
}

/// Arguments of `handsim task show`.
#[derive(clap::Args, Debug)]
pub struct ShowArgs {
    /// The task file.
    pub task: PathBuf,
    /// Print the applied task as JSON.
    #[arg(long)]
    pub json: bool,
    /// Folder for generated meshes (default: a temporary folder).
    #[arg(long)]
    pub mesh_folder: Option<PathBuf>,
}

/// Arguments of `handsim task run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The task file.
    pub task: PathBuf,
    /// Free control values: a JSON object, control name → value.
    #[arg(
        long,
        conflicts_with = "controls_at",
        required_unless_present = "controls_at"
    )]
    pub controls: Option<PathBuf>,
    /// Every free control at this value.
    #[arg(long)]
    pub controls_at: Option<f64>,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Final time (s) instead of the task's.
    #[arg(long)]
    pub final_time: Option<f64>,
    /// Stop (as a failed run) after this many accepted steps.
    #[arg(long)]
    pub max_steps: Option<u64>,
    /// Folder for generated meshes (default: OUT/meshes).
    #[arg(long)]
    pub mesh_folder: Option<PathBuf>,
}

/// Runs a `task` subcommand.
pub fn run(command: &TaskCommand) -> Result<(), String> {
    match command {
        TaskCommand::Show(a) => show(a),
        TaskCommand::Run(a) => run_task(a),
    }
}

fn open(task: &Path, mesh_folder: PathBuf) -> Result<TaskRunner, String> {
    TaskRunner::open(task, &TaskOptions::new(mesh_folder)).map_err(|e| e.to_string())
}

fn show(a: &ShowArgs) -> Result<(), String> {
    let meshes = a.mesh_folder.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("handsim-task-show-{}", std::process::id()))
    });
    let runner = open(&a.task, meshes)?;
    let t = runner.applied();
    if a.json {
        let text = serde_json::to_string_pretty(t).map_err(|e| e.to_string())?;
        println!("{text}");
        return Ok(());
    }
    println!("task {} ({})", t.name, runner.task_file().display());
    println!("model {}", runner.model_path().display());
    let free = runner.free_controls();
    println!("free controls ({}): {}", free.len(), free.join(", "));
    let fixed = runner.fixed_controls();
    println!(
        "fixed controls ({}): {}",
        fixed.len(),
        fixed
            .iter()
            .map(|(n, v)| format!("{n}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "default activation from controls: {}",
        t.controls.default_activation_from_controls
    );
    let s = &t.simulation;
    println!(
        "simulation: {} s to {} s, {} accuracy {}",
        s.initial_time, s.final_time, s.integrator, s.accuracy
    );
    for o in &t.outputs {
        let comps: Vec<&str> = o.components.iter().map(|c| c.0.as_str()).collect();
        println!("output {}: {}", o.name, comps.join(", "));
    }
    println!("objective: {} terms", t.objective.len());
    for e in &t.report {
        println!("edit {} {} ({})", e.index, e.kind, e.location);
        for c in &e.changes {
            println!("    {c}");
        }
    }
    Ok(())
}

/// Control values by name from a JSON object file.
fn read_controls(file: &Path) -> Result<BTreeMap<String, f64>, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not valid JSON: {e}", file.display()))?;
    let obj = value.as_object().ok_or_else(|| {
        format!(
            "{}: controls must be a JSON object, control name -> value",
            file.display()
        )
    })?;
    obj.iter()
        .map(|(k, v)| {
            v.as_f64()
                .map(|x| (k.clone(), x))
                .ok_or_else(|| format!("{}: control {k:?}: {v} is not a number", file.display()))
        })
        .collect()
}

fn run_task(a: &RunArgs) -> Result<(), String> {
    let meshes = a
        .mesh_folder
        .clone()
        .unwrap_or_else(|| a.out.join("meshes"));
    // Read the controls first: a bad file is reported before the model is built.
    let by_name = a.controls.as_deref().map(read_controls).transpose()?;
    let runner = open(&a.task, meshes)?;
    let values = match (&by_name, a.controls_at) {
        (Some(m), _) => runner
            .free_values(m)
            .map_err(|e| format!("{}: {e}", a.controls.as_ref().expect("given").display()))?,
        (None, Some(v)) => vec![v; runner.free_controls().len()],
        (None, None) => return Err("give --controls FILE.json or --controls-at VALUE".into()),
    };
    let options = RunOptions {
        final_time: a.final_time,
        max_steps: a.max_steps,
        ..RunOptions::default()
    };
    let result = runner.run(&values, &options).map_err(|e| e.to_string())?;
    result.write_outputs(&a.out).map_err(|e| e.to_string())?;
    let (weld, contact) = result.grip_force_mean();
    let show = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2} N"));
    println!(
        "{}: {}; grip (weld) {}, grip (contact) {}; objective {:.4}; {} steps, {:.2} s wall",
        result.task,
        result.status,
        show(weld),
        show(contact),
        result.objective,
        result.trajectory.stats().steps,
        result.wall_time_s
    );
    let shares = result.digit_share_percent();
    if !shares.is_empty() {
        println!(
            "digit shares: {}",
            shares
                .iter()
                .map(|(g, p)| format!("{g} {p:.1}%"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    println!("wrote {}", a.out.display());
    if result.is_complete() {
        Ok(())
    } else {
        Err(format!(
            "{} (files written to {})",
            result.status,
            a.out.display()
        ))
    }
}
