//! Thread safety of forward dynamics: one shared `Model` + `ForceSet`, one `Forward` per thread;
//! N simulations in parallel give bit-identical results to the same simulations run one after
//! another (different excitations per run, so a mix-up between threads would show).

use std::sync::Arc;

use handsim::dynamics::{
    ConstantControls, Forward, ForwardOptions, ForwardResult, ForwardSetup, InitialState,
};

fn runs() -> Option<(handsim::dynamics::PreparedRun, Vec<Vec<f64>>)> {
    let Some(models) = handsim_testdata::shared_models() else {
        eprintln!("SKIP: ../shared/models not found (set HANDSIM_SHARED_MODELS); test not run");
        return None;
    };
    let setup = ForwardSetup::from_file(
        handsim_testdata::repo_root().join("tests/reference/muscle_forward/tug_of_war.setup.json"),
    )
    .unwrap();
    let run = setup.prepare(&models).unwrap();
    let controls = (0..6)
        .map(|k| vec![0.1 + 0.15 * k as f64, 0.9 - 0.12 * k as f64])
        .collect();
    Some((run, controls))
}

fn simulate(
    initial: &InitialState,
    options: &ForwardOptions,
    forward: &Forward,
    c: &[f64],
) -> ForwardResult {
    forward
        .run(
            initial,
            &ConstantControls::new(c.to_vec()),
            options,
            &mut |_| {},
        )
        .unwrap()
}

/// One thread per control vector, each with its own `Forward` on the shared model and forces.
fn in_parallel(run: &handsim::dynamics::PreparedRun, controls: &[Vec<f64>]) -> Vec<ForwardResult> {
    let (model, forces) = (Arc::clone(&run.model), Arc::clone(&run.forces));
    std::thread::scope(|s| {
        let handles: Vec<_> = controls
            .iter()
            .map(|c| {
                let (model, forces) = (Arc::clone(&model), Arc::clone(&forces));
                let (initial, options) = (&run.initial, &run.options);
                s.spawn(move || {
                    let forward = Forward::new(model, forces).unwrap();
                    simulate(initial, options, &forward, c)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

#[test]
fn parallel_forward_runs_are_bit_identical_to_sequential_ones() {
    let Some((run, controls)) = runs() else {
        return;
    };
    let sequential: Vec<ForwardResult> = controls
        .iter()
        .map(|c| simulate(&run.initial, &run.options, &run.forward, c))
        .collect();
    let parallel = in_parallel(&run, &controls);
    for (k, (a, b)) in sequential.iter().zip(&parallel).enumerate() {
        assert_eq!(a.rows, b.rows, "run {k}: parallel differs from sequential");
        assert_eq!(a.stats.steps, b.stats.steps);
    }
    // The runs really differ from each other.
    assert_ne!(sequential[0].rows.last(), sequential[5].rows.last());
    eprintln!(
        "{} runs × {} threads: bit-identical ({} steps in run 0)",
        controls.len(),
        controls.len(),
        sequential[0].stats.steps
    );
}

/// The same on ARMS (couplers, locks, bushings, 43 muscles): 3 short runs of the active setup with
/// different excitation levels, in parallel and one after another, bit-identical.
#[test]
fn parallel_arms_runs_are_bit_identical_to_sequential_ones() {
    let Some(models) = handsim_testdata::shared_models() else {
        eprintln!("SKIP: ../shared/models not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    };
    let mut setup = ForwardSetup::from_file(
        handsim_testdata::repo_root().join("tests/reference/forward/active_short.setup.json"),
    )
    .unwrap();
    setup.final_time = 0.002;
    let run = setup.prepare(&models).unwrap();
    let base = run.controls.values().to_vec();
    let controls: Vec<Vec<f64>> = [1.0, 0.5, 2.0]
        .iter()
        .map(|s| base.iter().map(|c| (c * s).min(1.0)).collect())
        .collect();
    let sequential: Vec<ForwardResult> = controls
        .iter()
        .map(|c| simulate(&run.initial, &run.options, &run.forward, c))
        .collect();
    let parallel = in_parallel(&run, &controls);
    for (k, (a, b)) in sequential.iter().zip(&parallel).enumerate() {
        assert_eq!(
            a.rows, b.rows,
            "ARMS run {k}: parallel differs from sequential"
        );
    }
    assert_ne!(sequential[0].rows.last(), sequential[1].rows.last());
    eprintln!(
        "ARMS: 3 runs × 3 threads bit-identical ({} steps in run 0)",
        sequential[0].stats.steps
    );
}
