//! `handsim bench forward`: a forward setup run by handsim and (optionally) by OpenSim
//! (`tools/bench/opensim_forward.py`) on the same machine, same setup, same integrator and
//! accuracy; prints steps, times and the ratio.
//!
//! Times are CPU time of the integrating thread (handsim: `/proc/thread-self/schedstat`;
//! OpenSim: the script's `process_time`), so a busy machine distorts the ratio less than wall
//! time would; wall times are printed too. Model building, assembly and muscle equilibration
//! are excluded on both sides (OpenSim: the script times `Manager::integrate` only).

use std::path::PathBuf;
use std::time::Instant;

use handsim::dynamics::ForwardSetup;

/// Arguments of `handsim bench forward`.
#[derive(clap::Args, Debug)]
pub struct ForwardArgs {
    /// The `handsim-forward-setup-1` file.
    #[arg(long)]
    pub setup: PathBuf,
    /// Override the setup's final time (s), for a shorter piece of the same run.
    #[arg(long)]
    pub final_time: Option<f64>,
    /// Where the setup's model is found (default: $HANDSIM_SHARED_MODELS or ../shared/models).
    #[arg(long)]
    pub models_dir: Option<PathBuf>,
    /// Record the forces at every step too (as `handsim forward` does for forces.sto).
    #[arg(long)]
    pub record_forces: bool,
    /// Also run the OpenSim script and print the ratio.
    #[arg(long)]
    pub compare_opensim: bool,
    /// The OpenSim script (default `tools/bench/opensim_forward.py`).
    #[arg(long)]
    pub opensim_script: Option<PathBuf>,
    /// Print one JSON line instead of text.
    #[arg(long)]
    pub json: bool,
}

/// CPU time (s) of the calling thread, if the kernel reports it.
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Runs `handsim bench forward`.
pub fn run_forward(args: &ForwardArgs) -> Result<(), String> {
    let mut setup = ForwardSetup::from_file(&args.setup).map_err(|e| e.to_string())?;
    if let Some(t) = args.final_time {
        setup.final_time = t;
    }
    let dir = args
        .models_dir
        .clone()
        .or_else(|| std::env::var_os("HANDSIM_SHARED_MODELS").map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("../shared/models"));
    let prepared = setup.prepare(&dir).map_err(|e| e.to_string())?;
    let mut options = prepared.options.clone();
    options.record_forces = args.record_forces;
    let cpu0 = thread_cpu_seconds();
    let wall0 = Instant::now();
    let result = prepared
        .forward
        .run(&prepared.initial, &prepared.controls, &options, &mut |_| {})
        .map_err(|e| e.to_string())?;
    let wall = wall0.elapsed().as_secs_f64();
    let cpu = match (cpu0, thread_cpu_seconds()) {
        (Some(a), Some(b)) => b - a,
        _ => wall,
    };
    let opensim = if args.compare_opensim {
        Some(run_opensim(args, setup.final_time)?)
    } else {
        None
    };
    let os_cpu = opensim.as_ref().and_then(|v| v["cpu_time_s"].as_f64());
    let simulated = result.stats.simulated_time - setup.initial_time;
    if args.json {
        println!(
            "{}",
            serde_json::json!({
                "tool": "handsim",
                "setup": args.setup.display().to_string(),
                "simulated_time_s": simulated,
                "steps": result.stats.steps,
                "attempts": result.stats.attempts,
                "cpu_time_s": cpu,
                "wall_time_s": wall,
                "record_forces": args.record_forces,
                "opensim": opensim,
                "speedup_vs_opensim_cpu": os_cpu.map(|o| o / cpu),
            })
        );
    } else {
        println!(
            "setup {} ({simulated} s simulated, {}, accuracy {})",
            args.setup.display(),
            setup.integrator,
            setup.accuracy
        );
        println!(
            "handsim: {} steps ({} attempts), {:.3} s CPU ({:.1} µs/step), {:.3} s wall",
            result.stats.steps,
            result.stats.attempts,
            cpu,
            cpu / result.stats.steps.max(1) as f64 * 1e6,
            wall
        );
        if let Some(o) = &opensim {
            let steps = o["steps_taken"].as_f64().unwrap_or(f64::NAN);
            let oc = os_cpu.unwrap_or(f64::NAN);
            println!(
                "opensim: {} steps ({} attempts), {:.3} s CPU ({:.1} µs/step), {:.3} s wall",
                o["steps_taken"],
                o["steps_attempted"],
                oc,
                oc / steps * 1e6,
                o["wall_time_s"].as_f64().unwrap_or(f64::NAN)
            );
            println!(
                "ratio:   handsim is {:.1}× faster than OpenSim (CPU time)",
                oc / cpu
            );
        }
    }
    Ok(())
}

fn run_opensim(args: &ForwardArgs, final_time: f64) -> Result<serde_json::Value, String> {
    let script =
        crate::opensim_script::script_path(args.opensim_script.as_ref(), "opensim_forward.py");
    crate::opensim_script::run_json(
        &script,
        &[
            args.setup.clone().into_os_string(),
            "--final-time".into(),
            final_time.to_string().into(),
        ],
    )
}
