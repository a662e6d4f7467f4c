//! `handsim static-opt` equals OpenSim 4.6's StaticOptimization run through its AnalyzeTool on
//! the same motion: arm26 (six Thelen muscles) with `use_muscle_physiology` on and off, and
//! with reserve CoordinateActuators appended from a force-set file. References:
//! tests/reference/static_optimization/ from tools/oracle/static_optimization.py (17 decimals).
//!
//! Tolerances: activations (controls) within 1e-3 absolute; forces within 1e-3 of the
//! actuator's force per unit control F (the same bound as the activations', in newtons); F
//! itself (force ÷ control, the muscle's rigid-tendon active capacity or the reserve's optimal
//! force) within 1e-9 relative; and handsim's objective Σx² not above OpenSim's (by more than 1e-5 relative, IPOPT's
//! relaxed bounds). The
//! `*_tight` references run OpenSim with `optimizer_convergence_criterion` 1e-10; those at
//! OpenSim's default 1e-4 are held to 2e-3 (see below).
//!
//! Where OpenSim's optimiser limits the comparison: its IPOPT stops at
//! `optimizer_convergence_criterion` 1e-4 from x = 0 and, being an interior-point method, leaves
//! controls that belong on a bound slightly inside it (BRA at 0.01043 where the optimum is its
//! lower bound 0.01, BICshort at 0.011006 without muscle physiology: 1.006e-3 off); handsim
//! solves the same convex problem to rounding. So at the default criterion activations and
//! forces differ by IPOPT's stopping point, while F, which involves no optimiser, agrees to
//! rounding, and handsim's objective is the lower one; with the criterion at 1e-10 the
//! activations agree far inside 1e-3.
//!
//! Also: a motion the muscles cannot produce is reported frame by frame with the coordinate,
//! time and missing generalized force, and the run ends.

use handsim::analyses::{MotionOptions, ReserveActuator, StaticOptimizationOptions};
use handsim::Simulator;
use handsim_storage::Table;
use handsim_testdata::{reference_dir, reference_json, repo_root, shared_model};

const ACTIVATION_TOLERANCE: f64 = 1e-3;
const FORCE_TOLERANCE: f64 = 1e-3;
const CAPACITY_TOLERANCE: f64 = 1e-9;
/// How far (relative) handsim's Σx² may exceed OpenSim's (IPOPT's relaxed bounds).
const OBJECTIVE_TOLERANCE: f64 = 1e-5;
/// Activation and force bound against OpenSim at its default IPOPT criterion 1e-4.
const DEFAULT_CRITERION_TOLERANCE: f64 = 2e-3;

/// Worst |difference| of two tables with the same labels and frames, and where.
fn worst_difference(ours: &Table, reference: &Table) -> (f64, String) {
    assert_eq!(ours.labels(), reference.labels());
    assert_eq!(ours.num_rows(), reference.num_rows());
    let mut worst = (0.0f64, String::new());
    for (j, label) in reference.labels().iter().enumerate() {
        let r = reference.column(j).unwrap();
        let o = ours.column(j).unwrap();
        for (k, (a, b)) in o.iter().zip(&r).enumerate() {
            let d = (a - b).abs();
            if d > worst.0 || d.is_nan() {
                worst = (d, format!("{label} frame {k}: handsim {a}, OpenSim {b}"));
            }
        }
    }
    worst
}

/// Per actuator column and frame, the force per unit control F = force / control on each side
/// (the muscle's rigid-tendon active capacity, or a reserve's optimal force): the model part
/// of the comparison, independent of where either optimiser stopped. Returns the worst
/// relative difference of F and the worst force difference relative to OpenSim's F.
fn capacities(
    ours: (&Table, &Table),
    reference: (&Table, &Table),
) -> ((f64, String), (f64, String)) {
    let (mut capacity, mut force) = ((0.0f64, String::new()), (0.0f64, String::new()));
    for (j, label) in reference.0.labels().iter().enumerate() {
        let (ao, fo) = (ours.0.column(j).unwrap(), ours.1.column(j).unwrap());
        let (ar, fr) = (
            reference.0.column(j).unwrap(),
            reference.1.column(j).unwrap(),
        );
        for k in 0..ar.len() {
            let (ch, cr) = (fo[k] / ao[k], fr[k] / ar[k]);
            let dc = (ch - cr).abs() / cr.abs().max(1e-12);
            if dc > capacity.0 || dc.is_nan() {
                capacity = (
                    dc,
                    format!("{label} frame {k}: handsim {ch} N, OpenSim {cr} N"),
                );
            }
            let df = (fo[k] - fr[k]).abs() / cr.abs().max(1e-12);
            if df > force.0 || df.is_nan() {
                force = (
                    df,
                    format!(
                        "{label} frame {k}: handsim {} N, OpenSim {} N",
                        fo[k], fr[k]
                    ),
                );
            }
        }
    }
    (capacity, force)
}

/// Σ|x|² per frame.
fn objectives(activations: &Table) -> Vec<f64> {
    activations
        .rows()
        .map(|(_, x)| x.iter().map(|v| v * v).sum())
        .collect()
}

#[test]
fn arm26_matches_opensim_static_optimization() {
    let info = reference_json("static_optimization/info.json", "static_optimization.py");
    let dir = reference_dir("static_optimization");
    for run in info["runs"].as_array().unwrap() {
        let name = run["name"].as_str().unwrap();
        let Some(model) = shared_model(run["model"].as_str().unwrap()) else {
            return;
        };
        let sim = Simulator::from_file(&model).unwrap();
        let motion = sim
            .read_motion(
                repo_root().join(run["motion"].as_str().unwrap()),
                &MotionOptions::default(),
            )
            .unwrap();
        let mut options = StaticOptimizationOptions::default();
        options.name = Some(name.to_string());
        options.use_muscle_physiology = run["use_muscle_physiology"].as_bool().unwrap();
        if let Some(file) = run["reserves"].as_str() {
            options.reserves = ReserveActuator::read_force_set(&dir.join(file)).unwrap();
        }
        let started = std::time::Instant::now();
        let ours = sim.static_optimization(&motion, &options).unwrap();
        let seconds = started.elapsed().as_secs_f64();
        assert!(ours.infeasible.is_empty(), "{name}: {:?}", ours.infeasible);
        let files = ours.files();
        let read = |f: &str| handsim_storage::read_file(dir.join(f)).unwrap();
        let (ref_activations, ref_forces) = (read(&files[0].0), read(&files[1].0));
        let activation = worst_difference(&ours.activations, &ref_activations);
        let (capacity, force) = capacities(
            (&ours.activations, &ours.forces),
            (&ref_activations, &ref_forces),
        );
        // handsim's optimum is not worse than IPOPT's. IPOPT solves with the bounds relaxed by
        // its bound_relax_factor (1e-8) and then puts the controls back on them, so at a tight
        // criterion its objective can come out below the true optimum by ~1e-6 relative
        // (measured 5.9e-7 with criterion 1e-10); at the default 1e-4 handsim's is lower.
        let excess = objectives(&ours.activations)
            .iter()
            .zip(objectives(&ref_activations))
            .map(|(h, o)| (h - o) / o)
            .fold(f64::NEG_INFINITY, f64::max);
        let n = ours.frame_seconds.len() as f64;
        eprintln!(
            "{name}: activations worst {:.3e} at {}; force per unit control worst relative \
             {:.3e} at {}; forces worst (relative to F) {:.3e} at {}; objective handsim − \
             OpenSim ≤ {:.3e} relative; handsim {:.3} ms per frame optimisation, {:.3} ms per \
             frame in all",
            activation.0,
            activation.1,
            capacity.0,
            capacity.1,
            force.0,
            force.1,
            excess,
            1e3 * ours.frame_seconds.iter().sum::<f64>() / n,
            1e3 * seconds / n
        );
        // At OpenSim's default criterion IPOPT may stop up to ~1e-3 inside a bound (measured
        // 1.006e-3 for BICshort at frame 38 without physiology): there the bound is 2e-3.
        let criterion = run["optimizer_convergence_criterion"].as_f64().unwrap();
        let tolerance = if criterion <= 1e-6 {
            ACTIVATION_TOLERANCE
        } else {
            DEFAULT_CRITERION_TOLERANCE
        };
        assert!(
            activation.0 <= tolerance,
            "{name}: activation {:e} at {}",
            activation.0,
            activation.1
        );
        assert!(
            capacity.0 <= CAPACITY_TOLERANCE,
            "{name}: force per unit control {:e} at {}",
            capacity.0,
            capacity.1
        );
        assert!(
            force.0 <= tolerance.max(FORCE_TOLERANCE),
            "{name}: force {:e} at {}",
            force.0,
            force.1
        );
        assert!(
            excess <= OBJECTIVE_TOLERANCE,
            "{name}: handsim's objective exceeds OpenSim's by {excess:e}"
        );
    }
}

#[test]
fn a_motion_the_muscles_cannot_produce_is_reported_by_coordinate_and_time() {
    let Some(model) = shared_model("opensim-models/arm26.osim") else {
        return;
    };
    // elbow flexion 40 ± 30 deg at 8 Hz: ~2000 rad/s², far beyond arm26's muscles
    let file = std::env::temp_dir().join(format!("handsim_so_fast_{}.mot", std::process::id()));
    let mut text = String::from(
        "fast\nversion=1\nnRows=21\nnColumns=3\ninDegrees=yes\nendheader\n\
         time\tr_shoulder_elev\tr_elbow_flex\n",
    );
    for k in 0..21 {
        let t = 0.01 * k as f64;
        let elbow = 40.0 + 30.0 * (2.0 * std::f64::consts::PI * 8.0 * t).sin();
        text.push_str(&format!("{t}\t10\t{elbow}\n"));
    }
    std::fs::write(&file, text).unwrap();
    let sim = Simulator::from_file(&model).unwrap();
    let motion = sim.read_motion(&file, &MotionOptions::default()).unwrap();
    std::fs::remove_file(&file).ok();
    let results = sim
        .static_optimization(&motion, &StaticOptimizationOptions::default())
        .unwrap();
    assert_eq!(
        results.activations.num_rows(),
        21,
        "every frame is recorded"
    );
    assert!(!results.infeasible.is_empty());
    for f in &results.infeasible {
        assert!(!f.missing.is_empty());
        assert!(f
            .missing
            .iter()
            .all(|m| m.coordinate == "r_elbow_flex" || m.coordinate == "r_shoulder_elev"));
        let text = f.to_string();
        assert!(text.contains("misses") && text.contains(&format!("t = {}", f.time)));
    }
    eprintln!("{}", results.infeasible[0]);
}
