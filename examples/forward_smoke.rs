//! Smoke run: ARMS, muscles only, zero excitation, 0.02 s.
use handsim::dynamics::{ConstantControls, Forward, ForwardOptions};
use handsim::forces::{ForceSet, ForceSetOptions};
use std::sync::Arc;
fn main() {
    let path = std::env::args().nth(1).expect("model path");
    let tf: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.02);
    let osim = handsim::osim::read(&path, &Default::default())
        .unwrap()
        .model;
    let model = Arc::new(handsim::Model::build(&osim).unwrap());
    let forces = Arc::new(
        ForceSet::build(
            &osim,
            &model,
            &ForceSetOptions {
                allow_unsupported: true,
            },
        )
        .unwrap(),
    );
    eprintln!("skipped {:?}", forces.skipped().len());
    let mut st = handsim::State::new(model.clone()).unwrap();
    st.assemble().unwrap();
    let f = Forward::new(model.clone(), forces.clone()).unwrap();
    let controls = ConstantControls::new(vec![0.0; forces.num_controls()]);
    let init = f
        .initial_state(&mut st, 0.0, None, true, &controls)
        .unwrap();
    let opts = ForwardOptions {
        final_time: tf,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    match f.run(&init, &controls, &opts, &mut |_| {}) {
        Ok(r) => eprintln!(
            "ok rows {} stats {:?} wall {:?}",
            r.rows.len(),
            r.stats,
            t0.elapsed()
        ),
        Err(e) => {
            eprintln!("err {e}; rows {}", e.partial.rows.len());
            dump(&e.partial, forces.state_names());
            eprintln!("{:?}", &forces.state_names()[..6]);
        }
    }
}
#[allow(dead_code)]
fn dump(r: &handsim::dynamics::ForwardResult, names: &[String]) {
    for row in r.rows.iter().take(3).chain(r.rows.iter().rev().take(2)) {
        eprintln!("t={} z[0..6]={:?}", row.time, &row.z[..6]);
        eprintln!("   q={:?}", &row.q);
        let _ = names;
    }
}
