//! Every function inside the real models (ARMS hand–wrist, MoBL-ARMS 4.1) against OpenSim 4.6:
//! CustomJoint transform axes, CoordinateCouplerConstraint functions, FunctionBasedBushingForce
//! and ligament curves, MovingPathPoint location functions (recorded by
//! `tools/oracle/functions.py` into `tests/reference/functions/<model>.json`; the models
//! themselves are not needed).
//!
//! Tolerance: scaled error ≤ 1e-12 (see `common`).

mod common;

use common::*;

fn check_model(file: &str, min_functions: usize) {
    let Some(doc) = load(file) else {
        return;
    };
    let functions = doc["functions"].as_array().expect("functions");
    assert!(
        functions.len() >= min_functions,
        "{file}: only {} functions recorded",
        functions.len()
    );
    let mut reports = Vec::new();
    for rec in functions {
        let owner = rec["owner"].as_str().unwrap();
        let desc = &rec["function"];
        let f = build(desc).unwrap_or_else(|e| panic!("{file}: {owner}: {e}"));
        reports.push(compare(owner, desc, rec["samples"].as_array().unwrap(), &f));
    }
    let failures = print_reports(file, &reports);
    assert_eq!(
        failures, 0,
        "{file}: {failures} functions differ from OpenSim"
    );
}

#[test]
fn arms_hand_wrist_functions_match_opensim() {
    // 174 Constant + 24 LinearFunction + 27 SimmSpline (3 of them coupler constraints)
    check_model("Hand_Wrist_Model_for_development.json", 225);
}

#[test]
fn mobl_arms_functions_match_opensim() {
    // 46 Constant + 24 LinearFunction + 38 PiecewiseLinearFunction + 50 SimmSpline
    check_model("MOBL_ARMS_41.json", 158);
}
