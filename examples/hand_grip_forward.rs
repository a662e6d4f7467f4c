//! The demo grip task (`tasks/hand-grip.toml`, our hand model) run forward through the facade:
//! apply the task, close the fingers onto the dynamometer (grasp solver), build the simulator,
//! run with the task's controls (free controls from the command line: flexors FDS, FDP at
//! `FLEX`, every other free control at `REST`; intrinsics fixed at 1 by the task), each muscle
//! starting at its control. Prints the wall time, the weld reaction and each segment's mean
//! contact force over the second half of the run.
//!
//! ```text
//! cargo run --release --example hand_grip_forward [-- FINAL_TIME [FLEX [REST]]]
//! ```

use std::time::Instant;

use handsim::{InitialActivation, Simulator};

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let parse = |a: Option<String>, d: f64| a.and_then(|s| s.parse().ok()).unwrap_or(d);
    let task_file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/hand-grip.toml");
    let task = handsim_tasks::load_task(&task_file)?;
    let final_time: Option<f64> = args.next().and_then(|s| s.parse().ok());
    let flex = parse(args.next(), 1.0);
    let rest = parse(args.next(), 0.0);
    let options = handsim_tasks::ApplyOptions {
        mesh_folder: std::env::temp_dir().join("handsim_hand_grip_meshes"),
        kinematics: None,
    };
    let start = Instant::now();
    let mut applied = handsim_tasks::apply_task(&task, &options)?;
    if let Some(report) = handsim::grasp::solve_grasp(&mut applied)? {
        print!("{}", report.table());
        report.check()?;
    }
    let grasp_s = start.elapsed().as_secs_f64();
    let final_time = final_time.unwrap_or(applied.simulation.final_time);
    let free: Vec<f64> = applied
        .parameters
        .controls
        .iter()
        .map(|&c| {
            let name = applied.controls.controls[c].name.as_str();
            if matches!(name, "FDS" | "FDP") {
                flex
            } else {
                rest
            }
        })
        .collect();
    let controls = applied
        .controls
        .muscle_controls(&applied.parameters.controls, &free);
    let sim = Simulator::from_osim(applied.model.clone(), "hand-grip", &Default::default())?;
    let build_s = start.elapsed().as_secs_f64() - grasp_s;
    let mut run = sim
        .forward()
        .final_time(final_time)
        .integrator(&applied.simulation.integrator)
        .accuracy(applied.simulation.accuracy)
        .initial_activation(InitialActivation::Excitation)
        .record_forces(true)
        .record_reactions(true);
    for &(f, v) in &controls {
        run = run.excitation(&applied.model.forces[f].name, v);
    }
    let t0 = Instant::now();
    let mut next_report = 0.0;
    run = run.progress(move |t| {
        if t >= next_report {
            eprintln!(
                "  t = {t:.4} s after {:.1} s wall",
                t0.elapsed().as_secs_f64()
            );
            next_report = t + final_time / 10.0;
        }
    });
    let result = run.run()?;
    let run_s = t0.elapsed().as_secs_f64();
    let times = result.times();
    let n = times.len();
    println!(
        "forward {final_time} s: {n} rows, {} steps, grasp {grasp_s:.2} s, build {build_s:.2} s, run {run_s:.2} s wall",
        result.stats().steps
    );
    let half = times
        .iter()
        .position(|&t| t >= 0.5 * final_time)
        .unwrap_or(0);
    let mean = |v: &[f64]| v[half..].iter().sum::<f64>() / (n - half) as f64;
    let weld: Vec<f64> = (0..n)
        .map(|r| {
            result
                .joint_reaction("dynamometer_weld", r)
                .map(|w| norm([w[3], w[4], w[5]]))
        })
        .collect::<Result<_, _>>()?;
    println!("weld reaction |F| mean (2nd half) {:.2} N", mean(&weld));
    for g in applied
        .model
        .contact_geometry
        .iter()
        .filter(|g| g.name.starts_with("skin_"))
    {
        let body = applied.model.frame_name(g.frame).to_string();
        let force = format!("grip_contact_{}", g.name);
        let xyz: Vec<Vec<f64>> = ["X", "Y", "Z"]
            .iter()
            .map(|a| result.force(&format!("{force}.{body}.force.{a}")))
            .collect::<Result<_, _>>()?;
        let mag: Vec<f64> = (0..n)
            .map(|r| norm([xyz[0][r], xyz[1][r], xyz[2][r]]))
            .collect();
        println!(
            "{:<26} |F| at t0 {:8.2} N, mean 2nd half {:8.2} N",
            g.name,
            mag[0],
            mean(&mag)
        );
    }
    for c in [
        "wrist_flexion",
        "wrist_deviation",
        "mcp3_flexion",
        "pip3_flexion",
        "dip3_flexion",
    ] {
        let q = result.coordinate(c)?;
        println!(
            "{c}: {:.2} -> {:.2} deg",
            q[0].to_degrees(),
            q[n - 1].to_degrees()
        );
    }
    Ok(())
}
