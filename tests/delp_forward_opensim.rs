//! Delp1990Muscle_Deprecated forward dynamics vs OpenSim 4.6's Manager on handsim's own
//! `tests/reference/delp_forward/delp_slider.osim` (a 0.5 kg block on a vertical slider held by
//! three Delp muscles — class defaults, every curve stated in the wrapper form, pennated —;
//! reference: `tools/oracle/delp_forward.py` → `tests/reference/delp_forward/delp_slider.json`,
//! setup `delp_slider.setup.json`).
//!
//! The checks of `muscle_forward_opensim` (`support::muscle_forward_check`): every state
//! derivative (nine muscle states: activation, fibre length and the fibre-velocity state of the
//! fibre mass) at every OpenSim state to 1e-9 relative, and handsim's own run (all states from
//! 0 → SIMM's `computeIsometricForce` at activation 0 → RK-Merson at 1e-5) within 1e-4 of each
//! state's range, step counts within 10 %. No muscle outputs: OpenSim 4.6 throws for every
//! getter of this class that needs `MuscleLengthInfo`.

mod support {
    pub mod muscle_forward_check;
}

use handsim::dynamics::ForwardSetup;
use handsim::forces::ForceSetOptions;
use serde_json::Value;
use support::muscle_forward_check::check_variant;

#[test]
fn slider_delp_equations_and_trajectory_match_opensim() {
    let dir = handsim_testdata::repo_root().join("tests/reference/delp_forward");
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("delp_slider.json")).unwrap())
            .unwrap();
    let setup = ForwardSetup::from_file(dir.join("delp_slider.setup.json")).unwrap();
    // the model is our own file next to the setup
    let osim = handsim::osim::read(setup.model_path(&dir), &Default::default())
        .unwrap()
        .model;
    let run = setup
        .prepare_model(osim, &ForceSetOptions::default())
        .unwrap();
    assert_eq!(run.forces.muscles().len(), 3);
    check_variant("delp_slider", &reference["variants"]["file"], &run);
}
