//! Schutte1993Muscle_Deprecated forward dynamics vs OpenSim 4.6's Manager on handsim's own
//! `tests/reference/schutte_forward/schutte_slider.osim` (a 0.5 kg block on a vertical slider held
//! by three Schutte muscles: class defaults with the exponential passive curve, every curve
//! stated, pennated; reference: `tools/oracle/schutte_forward.py` →
//! `tests/reference/schutte_forward/schutte_slider.json`, setup `schutte_slider.setup.json`).
//!
//! The checks are those of `muscle_forward_opensim` (`support::muscle_forward_check`):
//! derivatives and muscle outputs at every OpenSim state to 1e-9 relative, and handsim's own
//! run (`initSystem` assembly → both muscle states 0 → SIMM's `computeIsometricForce` at
//! activation 0 → RK-Merson at 1e-5) within 1e-4 of each state's range, step counts within 10 %.
//!
//! OpenSim's wrist model (opensim-models `WristModel/wrist.osim`, 25 Schutte muscles) is not
//! usable here: all its bodies are massless and OpenSim's accelerations there are NaN; its
//! muscles are checked state by state in `crates/muscle/tests/schutte1993_opensim.rs`.

mod support {
    pub mod muscle_forward_check;
}

use handsim::dynamics::ForwardSetup;
use handsim::forces::ForceSetOptions;
use serde_json::Value;
use support::muscle_forward_check::check_variant;

#[test]
fn slider_schutte_equations_and_trajectory_match_opensim() {
    let dir = handsim_testdata::repo_root().join("tests/reference/schutte_forward");
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("schutte_slider.json")).unwrap())
            .unwrap();
    let setup = ForwardSetup::from_file(dir.join("schutte_slider.setup.json")).unwrap();
    // the model is our own file next to the setup
    let osim = handsim::osim::read(setup.model_path(&dir), &Default::default())
        .unwrap()
        .model;
    let run = setup
        .prepare_model(osim, &ForceSetOptions::default())
        .unwrap();
    assert_eq!(run.forces.muscles().len(), 3);
    check_variant("schutte_slider", &reference["variants"]["file"], &run);
}
