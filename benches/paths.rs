//! `cargo bench --bench paths`: handsim's full path evaluation at one posture — every muscle's
//! length and lengthening speed and its moment arm about every coordinate — on the shared
//! models (ARMS, MoBL), the work `handsim bench paths` compares with OpenSim
//! (`tools/bench/opensim_path_eval.py`). Plain timing (no criterion): a warm-up, then
//! fixed batches, reporting the best batch's time per evaluation. Each evaluation first moves
//! one coordinate by 1e-9 so nothing is reused from the previous posture.
//!
//! For the ratio to OpenSim in one run: `handsim bench paths --model M --compare-opensim`.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use handsim_testdata::shared_models_dir as models_dir;

fn bench(label: &str, path: PathBuf) {
    if !path.is_file() {
        eprintln!(
            "SKIPPED: {label}: {} not found (set HANDSIM_SHARED_MODELS)",
            path.display()
        );
        return;
    }
    let osim = handsim::osim::read(&path, &Default::default())
        .expect("model")
        .model;
    let model = Arc::new(handsim::Model::build(&osim).expect("build"));
    let muscles: Vec<usize> = osim
        .muscles()
        .filter_map(|(f, _)| model.path_index(osim.forces[f].name()))
        .collect();
    let mut st = handsim::State::new(Arc::clone(&model)).expect("state");
    let unlocked: Vec<usize> = (0..model.coordinates().len())
        .filter(|&i| !model.coordinates()[i].locked)
        .collect();
    for &i in &unlocked {
        let c = &model.coordinates()[i];
        st.set_q(i, 0.5 * (c.range[0] + c.range[1]));
        st.set_u(i, 0.1);
    }
    st.assemble().expect("assemble");
    let first = unlocked[0];
    let q0 = st.q()[first];
    let mut ma = vec![0.0; model.paths().len() * model.coordinates().len()];
    let mut sink = 0.0;
    let mut eval = |st: &mut handsim::State, r: usize| {
        st.set_q(first, q0 + 1e-9 * ((r % 2) as f64));
        st.realize().expect("realize");
        for &p in &muscles {
            sink += st.path_length(p) + st.lengthening_speed(p).expect("speed");
        }
        st.moment_arms(&mut ma).expect("moment arms");
        sink += ma.iter().sum::<f64>();
    };
    eval(&mut st, 1);
    let (batches, per_batch) = (5, 20);
    let mut best = f64::INFINITY;
    for b in 0..batches {
        let start = Instant::now();
        for r in 0..per_batch {
            eval(&mut st, b * per_batch + r);
        }
        best = best.min(start.elapsed().as_secs_f64() / per_batch as f64);
    }
    println!(
        "{label}: {} muscles × {} coordinates: {:.3} ms per evaluation (best of {batches} \
         batches of {per_batch}; checksum {sink:.6e})",
        muscles.len(),
        model.coordinates().len(),
        best * 1e3
    );
}

fn main() {
    let dir = models_dir();
    bench(
        "ARMS",
        dir.join("arms/Hand_Wrist_Model_for_development.osim"),
    );
    bench("MoBL", dir.join("mobl/MOBL_ARMS_41.osim"));
}
