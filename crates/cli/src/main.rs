//! `handsim`: the command-line tool.
//!
//! Subcommands:
//! * `handsim inspect MODEL [--json] [--allow-unsupported]` — what a `.osim` model contains
//!   (see [`inspect`] and `crates/cli/README.md` for the JSON schema `handsim.inspect/1`).
//!
//! * `handsim analyze --model M --coordinates MOT --out DIR [...]` — OpenSim AnalyzeTool
//!   MuscleAnalysis lengths/moment arms and BodyKinematics positions (see [`analyze`]).
//! * `handsim inverse-dynamics --model M --coordinates MOT --out DIR [...]` — OpenSim
//!   InverseDynamicsTool generalized forces (see [`inverse_dynamics`]).
//! * `handsim static-opt --model M --coordinates MOT [--reserves FILE] --out DIR [...]` —
//!   OpenSim StaticOptimization activations and forces (see [`static_opt`]).
//! * `handsim forward (--setup S.json | --model M ...) --out DIR` — forward dynamics, OpenSim's
//!   Manager semantics (see [`forward`]).
//! * `handsim check DIR [--json]` — for every `.osim` under a folder: reads, builds, assembles,
//!   runs 10 ms, and what is unsupported (see [`check`]).
//! * `handsim bench paths --model M [--repeat N] [--threads T] [--compare-opensim]` — path
//!   evaluation speed, and the ratio to OpenSim (see [`mod@bench`]).
//! * `handsim bench forward --setup S.json [--final-time T] [--compare-opensim]` — a forward
//!   run timed side by side with OpenSim (see [`bench_forward`]).
//! * `handsim task grasp TASK [--json]` — a task's initial grasp posture: the fingers closed onto
//!   its dynamometer, per-segment penetration (see [`task_grasp`]).
//!
//! * `handsim task show TASK` / `handsim task run TASK (--controls F.json | --controls-at V)
//!   --out DIR` — a task file applied, and run end to end (see [`task`]).
//! * `handsim task export TASK (--controls FILE.json | --controls-at VALUE) --out DIR` — a task
//!   as an experiment OpenSim runs by itself (see [`task_export`]).
//! * `handsim study TASK [--runs N] [--optimizer sa|cmaes] [--seed S] [--threads T]
//!   [--max-evaluations E] [--shard I/N] [--resume] [--postures all] --out DIR` and
//!   `handsim study merge DIR... --out DIR` — seeded, parallel, resumable optimisation studies
//!   of a task (see [`study`]).
//! * `handsim plot STUDY_DIR... --out DIR` — the SVG figures of study folders (see [`plot`]).
//!
//! Errors are printed as `error: <located message>` on stderr with exit code 2.
#![warn(missing_docs)]

mod analyze;
mod bench;
mod bench_forward;
mod check;
mod forward;
mod inspect;
mod inverse_dynamics;
mod opensim_script;
mod plot;
mod static_opt;
mod study;
mod task;
mod task_export;
mod task_grasp;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The handsim command line.
#[derive(Parser, Debug)]
#[command(
    name = "handsim",
    version,
    about = "OpenSim-compatible hand and wrist simulator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Summarise a model: bodies, joints, coordinates, constraints, forces, muscles, paths, wraps.
    Inspect {
        /// The `.osim` file.
        model: PathBuf,
        /// Print JSON (schema `handsim.inspect/1`) instead of text.
        #[arg(long)]
        json: bool,
        /// Load models with unsupported component types (skipped and listed) instead of failing.
        #[arg(long)]
        allow_unsupported: bool,
    },
    /// OpenSim AnalyzeTool on a coordinates file: MuscleAnalysis Length and MomentArm files,
    /// BodyKinematics positions, in OpenSim's file layout.
    Analyze(analyze::Args),
    /// OpenSim InverseDynamicsTool on a coordinates file: generalized forces per coordinate
    /// (`<coord>_moment` / `<coord>_force`), in OpenSim's file layout.
    InverseDynamics(inverse_dynamics::Args),
    /// OpenSim StaticOptimization on a coordinates file: per-frame activations minimising
    /// Σ aᵖ, written as `<name>_StaticOptimization_activation.sto` and `_force.sto`.
    StaticOpt(static_opt::Args),
    /// Forward dynamics (muscles, passive forces, locks, prescribed motion) from a setup file
    /// or flags; writes states.sto, forces.sto and summary.json.
    Forward(forward::Args),
    /// A compatibility table over a folder: for every `.osim` under DIR, whether it reads,
    /// builds, assembles and runs 10 ms forward, and what is unsupported.
    Check {
        /// The folder (searched recursively).
        dir: PathBuf,
        /// Print JSON (schema `handsim.check/1`) instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Benchmarks against OpenSim.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Task files (handsim-task-1): show the applied task, run it, export it for OpenSim.
    #[command(subcommand)]
    Task(task::TaskCommand),
    /// Optimisation studies of a task: many seeded runs in parallel, checkpointed, resumable,
    /// sharded; `study merge` combines shards.
    Study(study::StudyArgs),
    /// SVG figures of study folders (grip by posture, digit shares, activations, pinch
    /// components, convergence).
    Plot(plot::PlotArgs),
}

#[derive(Subcommand, Debug)]
enum BenchCommand {
    /// Path lengths, lengthening speeds and moment arms at one posture (vs OpenSim's time).
    Paths(bench::PathsArgs),
    /// A forward setup run by handsim (and OpenSim with --compare-opensim): steps, CPU time,
    /// ratio.
    Forward(bench_forward::ForwardArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Inspect {
            model,
            json,
            allow_unsupported,
        } => inspect::run(&model, json, allow_unsupported),
        Command::Analyze(args) => analyze::run(&args),
        Command::InverseDynamics(args) => inverse_dynamics::run(&args),
        Command::StaticOpt(args) => static_opt::run(&args),
        Command::Forward(args) => forward::run(&args),
        Command::Check { dir, json } => check::run(&dir, json),
        Command::Bench(BenchCommand::Paths(args)) => bench::run_paths(&args),
        Command::Bench(BenchCommand::Forward(args)) => bench_forward::run_forward(&args),
        Command::Task(command) => task::run(&command),
        Command::Study(args) => study::run(&args),
        Command::Plot(args) => plot::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
