//! `handsim analyze` with a locked coordinate that the motion file moves equals OpenSim 4.6's
//! AnalyzeTool: the coordinate stays at its lock value (behaviour 62), so every muscle length
//! matches. arm26 with `r_shoulder_elev` locked at 0 while the motion moves it 5–15°; reference
//! `tests/reference/static_optimization/arm26_so_locked_MuscleAnalysis_Length.sto` from
//! tools/oracle/static_optimization.py (the same AnalyzeTool run as the static optimisation).
//!
//! Tolerance 1e-12 m (arm26 has no constraint set: both sides pose the frames exactly). Posed
//! from the file instead, the lengths of the shoulder-crossing muscles differ by centimetres.

use handsim::analyses::{AnalyzeOptions, MotionOptions};
use handsim::Simulator;
use handsim_testdata::{reference_dir, shared_model};

#[test]
fn a_locked_coordinate_ignores_its_motion_column() {
    let Some(model) = shared_model("opensim-models/arm26.osim") else {
        return;
    };
    let sim = Simulator::from_file(&model)
        .unwrap()
        .with_edits(|m| {
            let c = m
                .coordinates
                .iter_mut()
                .find(|c| c.name == "r_shoulder_elev");
            c.unwrap().locked = true;
        })
        .unwrap();
    let motion = sim
        .read_motion(
            reference_dir("inverse_dynamics").join("arm26_motion.mot"),
            &MotionOptions::default(),
        )
        .unwrap();
    let mut options = AnalyzeOptions::default();
    options.moment_arms = false;
    options.body_kinematics = false;
    let ours = sim.analyze(&motion, &options).unwrap().length;
    let reference = handsim_storage::read_file(
        reference_dir("static_optimization").join("arm26_so_locked_MuscleAnalysis_Length.sto"),
    )
    .unwrap();
    assert_eq!(ours.labels(), reference.labels());
    assert_eq!(ours.num_rows(), reference.num_rows());
    let mut worst = (0.0f64, String::new());
    for (j, label) in reference.labels().iter().enumerate() {
        let (o, r) = (ours.column(j).unwrap(), reference.column(j).unwrap());
        for (k, (a, b)) in o.iter().zip(&r).enumerate() {
            if (a - b).abs() > worst.0 {
                worst = (
                    (a - b).abs(),
                    format!("{label} frame {k}: {a} vs OpenSim {b}"),
                );
            }
        }
    }
    eprintln!("worst length difference {:.3e} m at {}", worst.0, worst.1);
    assert!(worst.0 <= 1e-12, "{:e} m at {}", worst.0, worst.1);
}
