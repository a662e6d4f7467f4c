//! `handsim static-opt`: OpenSim's StaticOptimization (as AnalyzeTool runs it) on a
//! coordinates file, written as OpenSim writes it
//! (`<name>_StaticOptimization_activation.sto`, `<name>_StaticOptimization_force.sto`).

use std::path::PathBuf;

use handsim::analyses::{MotionOptions, ReserveActuator, StaticOptimizationOptions};
use handsim::{OpenOptions, Simulator};

/// Command-line arguments of `handsim static-opt`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The `.osim` model.
    #[arg(long)]
    pub model: PathBuf,
    /// Coordinates file (`.mot`/`.sto`), read as AnalyzeTool reads it.
    #[arg(long)]
    pub coordinates: PathBuf,
    /// Reserve actuators: an OpenSim force-set file of CoordinateActuators appended to the
    /// model (AnalyzeTool's `force_set_files`).
    #[arg(long)]
    pub reserves: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Output file prefix; default the model's name.
    #[arg(long)]
    pub name: Option<String>,
    /// `activation_exponent` p of the objective Σ|x|ᵖ.
    #[arg(long, default_value_t = 2.0)]
    pub activation_exponent: f64,
    /// Treat muscles as ideal force generators (max isometric force per unit activation)
    /// instead of OpenSim's `use_muscle_physiology`.
    #[arg(long)]
    pub ignore_muscle_physiology: bool,
    /// OpenSim's `use_model_force_set = false`: the muscles are replaced by one
    /// CoordinateActuator per free coordinate (`<coord>_actuator`, optimal force 1, unbounded).
    #[arg(long)]
    pub no_model_force_set: bool,
    /// Low-pass cut-off frequency (Hz) for the coordinates, OpenSim's IIR filter after padding.
    #[arg(long, value_name = "HZ")]
    pub lowpass: Option<f64>,
    /// First time to analyse (s), OpenSim's `initial_time`.
    #[arg(long)]
    pub initial_time: Option<f64>,
    /// Last time to analyse (s), OpenSim's `final_time`.
    #[arg(long)]
    pub final_time: Option<f64>,
    /// Decimals in the output files (OpenSim's `output_precision`; its default is 8).
    #[arg(long, default_value_t = 8)]
    pub precision: usize,
    /// Load models with unsupported component types (skipped) instead of failing.
    #[arg(long)]
    pub allow_unsupported: bool,
}

/// Runs `handsim static-opt`.
pub fn run(args: &Args) -> Result<(), String> {
    let options = OpenOptions::default().allow_unsupported_components(args.allow_unsupported);
    let sim = Simulator::open(&args.model, &options).map_err(|e| e.to_string())?;
    let mut motion_options = MotionOptions::default();
    motion_options.lowpass_hz = args.lowpass;
    motion_options.initial_time = args.initial_time;
    motion_options.final_time = args.final_time;
    let motion = sim
        .read_motion(&args.coordinates, &motion_options)
        .map_err(|e| e.to_string())?;
    let mut so = StaticOptimizationOptions::default();
    so.name = args.name.clone();
    so.activation_exponent = args.activation_exponent;
    so.use_muscle_physiology = !args.ignore_muscle_physiology;
    so.use_model_force_set = !args.no_model_force_set;
    if let Some(file) = &args.reserves {
        so.reserves = ReserveActuator::read_force_set(file).map_err(|e| e.to_string())?;
    }
    let start = std::time::Instant::now();
    let results = sim
        .static_optimization(&motion, &so)
        .map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    for w in &results.warnings {
        eprintln!("warning: {w}");
    }
    for f in &results.infeasible {
        eprintln!("warning: {f}");
    }
    let written = results
        .write(&args.out, args.precision)
        .map_err(|e| e.to_string())?;
    let n = results.frame_seconds.len().max(1);
    let per_frame = results.frame_seconds.iter().sum::<f64>() / n as f64;
    println!(
        "static optimization of {} frames of {} in {:.3} s ({:.3} ms per frame optimisation, \
         {} infeasible frames); wrote {} files to {}",
        motion.num_frames(),
        args.coordinates.display(),
        seconds,
        1e3 * per_frame,
        results.infeasible.len(),
        written.len(),
        args.out.display()
    );
    for p in &written {
        println!("  {}", p.display());
    }
    Ok(())
}
