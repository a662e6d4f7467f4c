//! `handsim inverse-dynamics` equals OpenSim 4.6's InverseDynamicsTool (Muscles excluded) on
//! arm26 (with and without the 6 Hz low-pass filter, whose padded frames the tool also
//! reports) and on ARMS with the hand-opening motion (couplers ignored, dependent coordinates
//! at their default values, bushings, CoordinateLimitForces and gravity acting). References:
//! tests/reference/inverse_dynamics/ from tools/oracle/inverse_dynamics.py (17 decimals).
//!
//! Tolerance: every generalized force within 1e-6 of the largest |value| of its column (the
//! issue's 1e-6 relative). Both sides evaluate the same GCV splines and Simbody's
//! `calcResidualForceIgnoringConstraints`; the differences are rounding.

use handsim::analyses::InverseDynamicsOptions;
use handsim::Simulator;
use handsim_storage::Table;
use handsim_testdata::{reference_dir, repo_root, shared_model};

const TOLERANCE: f64 = 1e-6;

/// Runs the tool on `motion` and compares with the reference `file`; returns the worst
/// column-relative difference.
fn check(model: &str, motion: &std::path::Path, file: &str, lowpass: Option<f64>) -> f64 {
    let Some(path) = shared_model(model) else {
        return 0.0;
    };
    let sim = Simulator::from_file(&path).unwrap();
    let mut options = InverseDynamicsOptions::default();
    options.lowpass_hz = lowpass;
    let started = std::time::Instant::now();
    let ours = sim.inverse_dynamics(motion, &options).unwrap();
    let seconds = started.elapsed().as_secs_f64();
    let reference: Table =
        handsim_storage::read_file(reference_dir("inverse_dynamics").join(file)).unwrap();
    let ours = &ours.forces;
    assert_eq!(ours.labels(), reference.labels(), "{file}: labels");
    assert_eq!(ours.num_rows(), reference.num_rows(), "{file}: frames");
    let mut worst = (0.0f64, String::new());
    for (j, label) in reference.labels().iter().enumerate() {
        let r = reference.column(j).unwrap();
        let o = ours.column(j).unwrap();
        let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
        for (k, (a, b)) in o.iter().zip(&r).enumerate() {
            let rel = (a - b).abs() / scale;
            if rel > worst.0 || rel.is_nan() {
                worst = (
                    rel,
                    format!("{label} frame {k}: handsim {a}, OpenSim {b} (column max {scale})"),
                );
            }
        }
    }
    for (k, (a, b)) in ours.times().iter().zip(reference.times()).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12,
            "{file}: time of frame {k}: {a} vs {b}"
        );
    }
    eprintln!(
        "{file}: worst column-relative difference {:.3e} at {}; handsim {:.3} ms per frame",
        worst.0,
        worst.1,
        1e3 * seconds / ours.num_rows() as f64
    );
    assert!(worst.0 <= TOLERANCE, "{file}: {:e} at {}", worst.0, worst.1);
    worst.0
}

#[test]
fn arm26_matches_opensim_inverse_dynamics_tool() {
    let motion = reference_dir("inverse_dynamics").join("arm26_motion.mot");
    check("opensim-models/arm26.osim", &motion, "arm26_id.sto", None);
}

#[test]
fn arm26_lowpass_matches_opensim_inverse_dynamics_tool_padded_frames_included() {
    let motion = reference_dir("inverse_dynamics").join("arm26_motion.mot");
    check(
        "opensim-models/arm26.osim",
        &motion,
        "arm26_id_lowpass.sto",
        Some(6.0),
    );
}

#[test]
fn arms_hand_opening_matches_opensim_inverse_dynamics_tool() {
    let motion = repo_root().join("tools/motions/hand_opening.mot");
    check(
        "arms/Hand_Wrist_Model_for_development.osim",
        &motion,
        "arms_id.sto",
        None,
    );
}
