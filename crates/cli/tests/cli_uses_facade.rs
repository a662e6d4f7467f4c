//! The CLI's `forward`, `analyze`, `inverse-dynamics`, `static-opt`, `task`, `study` and `plot`
//! commands go through the facade (`handsim::Simulator`, `ForwardRun`, `Trajectory`, the task
//! runner), not the internals it covers: their sources name none of the simulator's internal
//! entry points. (`bench paths` keeps `State` for its timed loop; `inspect` describes models
//! that may not build; `bench forward` times the integrator.)

use std::path::Path;

/// Internal entry points the facade covers; none may appear in the facade-based commands.
const INTERNALS: &[&str] = &[
    "handsim::dynamics",
    "handsim::forces",
    "Model::build",
    "State::new",
    "handsim_osim::read",
    "prepare_with",
    "ForceSet::build",
    "states_table",
    "forces_table",
];

#[test]
fn forward_and_analyze_use_only_the_facade() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut found = Vec::new();
    for file in [
        "forward.rs",
        "analyze.rs",
        "inverse_dynamics.rs",
        "static_opt.rs",
        "task.rs",
        "study.rs",
        "plot.rs",
    ] {
        let text = std::fs::read_to_string(src.join(file)).unwrap();
        for (n, line) in text.lines().enumerate() {
            for needle in INTERNALS {
                if line.contains(needle) {
                    found.push(format!("src/{file}:{}: {needle}: {}", n + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "the CLI calls internals the facade covers:\n{}",
        found.join("\n")
    );
}

#[test]
fn bench_paths_opens_models_through_the_facade() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/bench.rs");
    let text = std::fs::read_to_string(src).unwrap();
    for needle in ["Model::build", "handsim_osim::read"] {
        assert!(!text.contains(needle), "bench.rs uses {needle}");
    }
    assert!(text.contains("Simulator::"), "bench.rs opens no Simulator");
}
