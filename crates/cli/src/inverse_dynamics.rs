//! `handsim inverse-dynamics`: OpenSim's InverseDynamicsTool on a coordinates file, written as
//! OpenSim writes it (`inverse_dynamics.sto`).

use std::path::PathBuf;

use handsim::analyses::InverseDynamicsOptions;
use handsim::{OpenOptions, Simulator};

/// Command-line arguments of `handsim inverse-dynamics`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The `.osim` model.
    #[arg(long)]
    pub model: PathBuf,
    /// Coordinates file (`.mot`/`.sto`); a coordinate without a column keeps its default value.
    #[arg(long)]
    pub coordinates: PathBuf,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Output file name (OpenSim's `output_gen_force_file`).
    #[arg(long, default_value = "inverse_dynamics.sto")]
    pub output_file: String,
    /// Forces to exclude (`forces_to_exclude`): `Muscles`, `Actuators`, `All` or force names,
    /// separated by spaces/commas; `none` excludes nothing.
    #[arg(long, default_value = "Muscles")]
    pub exclude: String,
    /// Low-pass cut-off frequency (Hz) for the coordinates, OpenSim's IIR filter after padding.
    #[arg(long, value_name = "HZ")]
    pub lowpass: Option<f64>,
    /// Start of `time_range` (s; default: the first frame, padding included).
    #[arg(long)]
    pub initial_time: Option<f64>,
    /// End of `time_range` (s; default: the last frame).
    #[arg(long)]
    pub final_time: Option<f64>,
    /// Decimals in the output file (OpenSim's default is 8).
    #[arg(long, default_value_t = 8)]
    pub precision: usize,
    /// Load models with unsupported component types (skipped) instead of failing.
    #[arg(long)]
    pub allow_unsupported: bool,
}

/// The names of a `--exclude` list (`none` = empty).
pub fn exclusion_list(text: &str) -> Vec<String> {
    let names: Vec<String> = text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(str::to_string)
        .collect();
    if names.len() == 1 && names[0].eq_ignore_ascii_case("none") {
        Vec::new()
    } else {
        names
    }
}

/// Runs `handsim inverse-dynamics`.
pub fn run(args: &Args) -> Result<(), String> {
    let options = OpenOptions::default().allow_unsupported_components(args.allow_unsupported);
    let sim = Simulator::open(&args.model, &options).map_err(|e| e.to_string())?;
    let mut id = InverseDynamicsOptions::default();
    id.forces_to_exclude = exclusion_list(&args.exclude);
    id.lowpass_hz = args.lowpass;
    id.initial_time = args.initial_time;
    id.final_time = args.final_time;
    id.output_file = args.output_file.clone();
    let start = std::time::Instant::now();
    let results = sim
        .inverse_dynamics(&args.coordinates, &id)
        .map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    for w in &results.warnings {
        eprintln!("note: {w}");
    }
    let written = results
        .write(&args.out, args.precision)
        .map_err(|e| e.to_string())?;
    println!(
        "inverse dynamics of {} frames of {} in {:.3} s ({} forces excluded); wrote {}",
        results.forces.num_rows(),
        args.coordinates.display(),
        seconds,
        results.excluded.len(),
        written.display()
    );
    Ok(())
}
