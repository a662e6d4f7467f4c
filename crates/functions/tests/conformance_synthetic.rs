//! Synthetic cases of every function type against OpenSim 4.6
//! (`tests/reference/functions/synthetic.json`, written by `tools/oracle/functions.py`).
//!
//! Tolerance: scaled error ≤ 1e-12 (see `common`): the implementations follow OpenSim's and
//! Simbody's order of operations, so anything above a few ulps means an algorithmic difference.

mod common;

use common::*;

#[test]
fn synthetic_cases_match_opensim() {
    let Some(doc) = load("synthetic.json") else {
        return;
    };
    let cases = doc["cases"].as_array().expect("cases");
    assert!(cases.len() >= 40, "expected the full synthetic set");
    let mut reports = Vec::new();
    let mut rejected = Vec::new();
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let desc = &case["function"];
        let samples = case["samples"].as_array().unwrap();
        match build(desc) {
            Ok(f) => reports.push(compare(name, desc, samples, &f)),
            Err(e) => {
                // we reject only what OpenSim cannot evaluate: every sample must be NaN there
                let all_nan = samples.iter().all(|s| num(&s["value"]).is_nan());
                assert!(
                    all_nan,
                    "{name}: rejected ({e}) although OpenSim evaluates it to numbers"
                );
                println!("rejected as intended: {name}: {e}");
                rejected.push(name.to_string());
            }
        }
    }
    let failures = print_reports("synthetic", &reports);
    assert_eq!(rejected, vec!["simm_n1_opensim_nan".to_string()]);
    assert_eq!(
        failures, 0,
        "{failures} synthetic cases differ from OpenSim"
    );
}
