//! `handsim static-opt` equals OpenSim 4.6's StaticOptimization run through its AnalyzeTool on
//! the same motion: arm26 (six Thelen muscles) with `use_muscle_physiology` on and off and with
//! reserve CoordinateActuators appended from a force-set file and with the shoulder locked
//! (assembled at its default, no row of the problem), and ARMS (43 Millard muscles, 11
//! reserves of 0.1 N·m, bushings, CoordinateLimitForces, three couplers) on the hand-opening
//! motion. References: tests/reference/static_optimization/ from
//! tools/oracle/static_optimization.py (`arms`: the expensive part), 17 decimals.
//!
//! Tolerances: activations (controls) within 1e-3 absolute; forces within 1e-3 of the
//! actuator's force per unit control F (the same bound as the activations', in newtons); F
//! itself (force ÷ control: the muscle's rigid-tendon active capacity, or the reserve's optimal
//! force) within 1e-9 relative; the other columns of the force file (bushings, limit forces)
//! within 1e-6 of their column's largest value; handsim's objective Σx² not above OpenSim's by
//! more than 1e-5 relative (IPOPT's relaxed bounds, below). The `*_tight` references run OpenSim
//! with `optimizer_convergence_criterion` 1e-10; those at OpenSim's default 1e-4 are held to
//! 2e-3 (arm26) and 1e-2 (ARMS). Frame 0 of ARMS: handsim's first assembly ends ~1e-7 m from
//! OpenSim's (`src/analyses/opensim_tracking.rs`), so F and the force file are held to 1e-4 and
//! 1e-3 there.
//!
//! Where OpenSim's optimiser limits the comparison (behaviour 61): its IPOPT stops at the
//! criterion from x = 0 and, being an interior-point method, leaves controls that belong on a
//! bound inside it (arm26: BRA at 0.01043, BICshort at 0.01101 without physiology, where the
//! optimum is the bound 0.01; ARMS: ECU at 0.0170); it solves with the bounds relaxed by 1e-8 and
//! puts the controls back on them, so at a tight criterion its objective comes out ~5e-7 below
//! the optimum. handsim solves the same convex problem to rounding: F, which involves no
//! optimiser, agrees to 1e-11, and with the criterion at 1e-10 the activations agree to 1e-7
//! (arm26) and 2.3e-5 (ARMS, at frame 0).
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
/// The non-actuator columns of the force file (they involve no optimiser).
const PASSIVE_TOLERANCE: f64 = 1e-6;
/// How far (relative) handsim's Σx² may exceed OpenSim's (IPOPT's relaxed bounds).
const OBJECTIVE_TOLERANCE: f64 = 1e-5;
/// Activation and force bound against OpenSim at its default IPOPT criterion 1e-4 (arm26).
const DEFAULT_CRITERION_TOLERANCE: f64 = 2e-3;
/// The same on ARMS, 54 controls: IPOPT stops up to 7e-3 from the optimum (ECU at frame 1:
/// 0.0170 where the optimum is its bound 0.01).
const ARMS_DEFAULT_CRITERION_TOLERANCE: f64 = 1e-2;
/// The non-actuator force-file columns at frame 0 (assembly; measured 1.0e-4 on ARMS).
const FIRST_FRAME_PASSIVE_TOLERANCE: f64 = 1e-3;
/// Force per unit control at frame 0 (assembly, see `check_runs`).
const FIRST_FRAME_CAPACITY_TOLERANCE: f64 = 1e-4;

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
    frames: std::ops::Range<usize>,
) -> ((f64, String), (f64, String)) {
    let (mut capacity, mut force) = ((0.0f64, String::new()), (0.0f64, String::new()));
    let force_column = |t: &Table, label: &str| {
        let j = t.labels().iter().position(|l| l == label);
        t.column(j.unwrap_or_else(|| panic!("no force column {label}")))
            .unwrap()
    };
    for (j, label) in reference.0.labels().iter().enumerate() {
        let (ao, fo) = (ours.0.column(j).unwrap(), force_column(ours.1, label));
        let (ar, fr) = (
            reference.0.column(j).unwrap(),
            force_column(reference.1, label),
        );
        for k in frames.clone().take_while(|&k| k < ar.len()) {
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

/// The force-file columns that are no actuator (bushings, limit forces, ...): worst difference
/// relative to the column's largest |value|.
fn passive_forces(
    ours: &Table,
    reference: &Table,
    actuators: &[String],
    first_frame: usize,
) -> (f64, String) {
    assert_eq!(ours.labels(), reference.labels(), "force file labels");
    let mut worst = (0.0f64, String::new());
    for (j, label) in reference.labels().iter().enumerate() {
        if actuators.contains(label) {
            continue;
        }
        let (o, r) = (ours.column(j).unwrap(), reference.column(j).unwrap());
        let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
        for (k, (a, b)) in o.iter().zip(&r).enumerate().skip(first_frame) {
            let d = (a - b).abs() / scale;
            if d > worst.0 || d.is_nan() {
                worst = (d, format!("{label} frame {k}: handsim {a}, OpenSim {b}"));
            }
        }
    }
    worst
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
    check_runs("static_optimization/info.json");
}

/// ARMS with the hand-opening motion and the 0.1 N·m reserves of the paper (43 Millard muscles,
/// 11 reserves; bushings, CoordinateLimitForces and three couplers acting), OpenSim at its
/// default criterion. Reference from `tools/oracle/static_optimization.py arms` (expensive).
#[test]
fn arms_hand_opening_matches_opensim_static_optimization() {
    check_runs("static_optimization/arms_info.json");
}

fn check_runs(info_file: &str) {
    let info = reference_json(info_file, "static_optimization.py");
    let dir = reference_dir("static_optimization");
    for run in info["runs"].as_array().unwrap() {
        let name = run["name"].as_str().unwrap();
        // `file#lock=coordinate`: the oracle locked that coordinate in a scratch copy
        let (file, edit) = run["model"]
            .as_str()
            .unwrap()
            .split_once('#')
            .unwrap_or((run["model"].as_str().unwrap(), ""));
        let Some(model) = shared_model(file) else {
            return;
        };
        let mut sim = Simulator::from_file(&model).unwrap();
        if let Some(coordinate) = edit.strip_prefix("lock=") {
            sim = sim
                .with_edits(|m| {
                    let c = m.coordinates.iter_mut().find(|c| c.name == coordinate);
                    c.expect("the locked coordinate").locked = true;
                })
                .unwrap();
        }
        let mut motion_options = MotionOptions::default();
        let lowpass = run["lowpass_cutoff_frequency"].as_f64().unwrap_or(-1.0);
        motion_options.lowpass_hz = (lowpass >= 0.0).then_some(lowpass);
        let motion = sim
            .read_motion(
                repo_root().join(run["motion"].as_str().unwrap()),
                &motion_options,
            )
            .unwrap();
        let mut options = StaticOptimizationOptions::default();
        options.name = Some(name.to_string());
        options.use_muscle_physiology = run["use_muscle_physiology"].as_bool().unwrap();
        options.use_model_force_set = run["use_model_force_set"].as_bool().unwrap_or(true);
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
        // frame 0: handsim's first assembly (a long jump from the default posture) ends ~1e-7 m
        // from OpenSim's on ARMS (see `src/analyses/opensim_tracking.rs`), which moves the
        // capacities by ~1e-5 there; every later frame tracks OpenSim's to rounding
        let both = |frames| {
            capacities(
                (&ours.activations, &ours.forces),
                (&ref_activations, &ref_forces),
                frames,
            )
        };
        let (capacity, force) = both(1..usize::MAX);
        let (first_capacity, first_force) = both(0..1);
        let force = if first_force.0 > force.0 {
            first_force
        } else {
            force
        };
        // handsim's optimum is not worse than IPOPT's. IPOPT solves with the bounds relaxed by
        // its bound_relax_factor (1e-8) and then puts the controls back on them, so at a tight
        // criterion its objective can come out below the true optimum by ~1e-6 relative
        // (measured 5.9e-7 with criterion 1e-10); at the default 1e-4 handsim's is lower.
        let excess = objectives(&ours.activations)
            .iter()
            .zip(objectives(&ref_activations))
            .map(|(h, o)| (h - o) / o)
            .fold(f64::NEG_INFINITY, f64::max);
        let acts = ours.activations.labels();
        let passive = passive_forces(&ours.forces, &ref_forces, acts, 1);
        let first = passive_forces(&ours.forces, &ref_forces, acts, 0);
        let n = ours.frame_seconds.len() as f64;
        eprintln!(
            "{name}: other forces of the force file worst (column-relative) {:.3e} at {} after \
             the first frame, {:.3e} at {} with it",
            passive.0, passive.1, first.0, first.1
        );
        assert!(
            first.0 <= FIRST_FRAME_PASSIVE_TOLERANCE,
            "{name}: force file at frame 0 {:e} at {}",
            first.0,
            first.1
        );
        assert!(
            passive.0 <= PASSIVE_TOLERANCE,
            "{name}: force file {:e} at {}",
            passive.0,
            passive.1
        );
        eprintln!(
            "{name}: activations worst {:.3e} at {}; force per unit control worst relative \
             {:.3e} at {} (frame 0: {:.3e} at {}); forces worst (relative to F) {:.3e} at {}; objective handsim − \
             OpenSim ≤ {:.3e} relative; handsim {:.3} ms per frame optimisation, {:.3} ms per \
             frame in all",
            activation.0,
            activation.1,
            capacity.0,
            capacity.1,
            first_capacity.0,
            first_capacity.1,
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
        } else if name.starts_with("arms") {
            ARMS_DEFAULT_CRITERION_TOLERANCE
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
            first_capacity.0 <= FIRST_FRAME_CAPACITY_TOLERANCE,
            "{name}: force per unit control at frame 0 {:e} at {}",
            first_capacity.0,
            first_capacity.1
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

/// `use_model_force_set = false` (OpenSim 4.6 crashes there, so no OpenSim reference): the
/// muscles give way to `<coord>_actuator` CoordinateActuators of optimal force 1, the reserves
/// (optimal force 10) stay, and with Σx² the optimum shares each required generalized force τ
/// as x = τ/101 and x_reserve = 10τ/101. τ then equals OpenSim's inverse dynamics of the same
/// motion up to the two tools' accelerations (InverseDynamicsTool differentiates the spline of q
/// twice, StaticOptimization the spline of its derivative once, which differ most near the ends):
/// within 1e-3 relative three frames or more from the ends, 1e-2 at them.
#[test]
fn without_the_model_force_set_coordinate_actuators_share_the_inverse_dynamics_forces() {
    let Some(model) = shared_model("opensim-models/arm26.osim") else {
        return;
    };
    let sim = Simulator::from_file(&model).unwrap();
    let motion = sim
        .read_motion(
            reference_dir("inverse_dynamics").join("arm26_motion.mot"),
            &MotionOptions::default(),
        )
        .unwrap();
    let mut options = StaticOptimizationOptions::default();
    options.use_model_force_set = false;
    options.reserves = ReserveActuator::read_force_set(
        &reference_dir("static_optimization").join("arm26_reserves.xml"),
    )
    .unwrap();
    let r = sim.static_optimization(&motion, &options).unwrap();
    assert_eq!(
        r.activations.labels(),
        [
            "r_shoulder_elev_actuator",
            "r_elbow_flex_actuator",
            "shoulder_reserve",
            "elbow_reserve"
        ]
    );
    let id =
        handsim_storage::read_file(reference_dir("inverse_dynamics").join("arm26_id.sto")).unwrap();
    let (mut worst, mut interior): (f64, f64) = (0.0, 0.0);
    for c in 0..2 {
        let (x, reserve, tau) = (
            r.activations.column(c).unwrap(),
            r.activations.column(c + 2).unwrap(),
            id.column(c).unwrap(),
        );
        let scale = tau.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..tau.len() {
            assert!((10.0 * x[k] - reserve[k]).abs() <= 1e-9 * reserve[k].abs().max(1e-9));
            let d = (x[k] + 10.0 * reserve[k] - tau[k]).abs() / scale;
            worst = worst.max(d);
            if (3..tau.len() - 3).contains(&k) {
                interior = interior.max(d);
            }
        }
    }
    eprintln!(
        "static optimisation vs inverse dynamics: worst {worst:.3e} (column-relative), \
         {interior:.3e} three frames or more from the ends"
    );
    assert!(interior <= 1e-3, "{interior:e}");
    assert!(worst <= 1e-2, "{worst:e}");
}
