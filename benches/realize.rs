//! `cargo bench --bench realize`: cost of one kinematic realization of the shared models
//! (ARMS, MoBL) with CustomJoints built as native Pin/Universal mobilizers (the default) and
//! all-FunctionBased (OpenSim's way, `BuildOptions { native_mobilizers: false }`).
//!
//! Two measurements per build:
//! * `simbody`: set q and u on the Simbody state, realize Stage::Velocity, read every body
//!   transform and velocity (the multibody part of `State::realize`);
//! * `State::realize`: the same through `handsim::State`, which also converts poses and
//!   evaluates every path (length, wrapping).
//!
//! Plain timing (no criterion): a warm-up, then fixed batches, best batch reported. q alternates
//! between two postures 1e-6 rad apart so nothing is reused between evaluations.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use handsim::model::native_mobilizer::BuildOptions;
use handsim::simbody::{Stage, System};
use handsim_testdata::shared_models_dir as models_dir;

/// Best-of-batches time per call (s).
fn time_per_call(mut f: impl FnMut(usize)) -> f64 {
    for r in 0..200 {
        f(r);
    }
    let (batches, per_batch) = (7, 2000);
    let mut best = f64::INFINITY;
    for b in 0..batches {
        let start = Instant::now();
        for r in 0..per_batch {
            f(b * per_batch + r);
        }
        best = best.min(start.elapsed().as_secs_f64() / per_batch as f64);
    }
    best
}

fn bench_build(label: &str, osim: &handsim::osim::Model, native: bool) {
    let model = Arc::new(
        handsim::Model::build_with(
            osim,
            &BuildOptions {
                native_mobilizers: native,
            },
        )
        .expect("build"),
    );
    let nfb = model
        .description()
        .bodies
        .iter()
        .filter(|b| {
            matches!(
                b.mobilizer,
                handsim::simbody::Mobilizer::FunctionBased { .. }
            )
        })
        .count();
    // A mid-range posture with nonzero speeds, in system layout.
    let sys = System::build(model.description()).expect("system");
    let mut st = sys.default_state().expect("state");
    let (mut q, mut u) = (vec![0.0; model.nq()], vec![0.0; model.nu()]);
    st.q(&mut q).expect("q");
    for c in model.coordinates() {
        q[c.q_index] = 0.5 * (c.range[0] + c.range[1]);
        u[c.u_index] = 0.1;
    }
    let first = model.coordinates()[0].q_index;
    let q0 = q[first];
    let nb = sys.num_bodies();
    let (mut xf, mut vel) = (vec![0.0; 12 * nb], vec![0.0; 6 * nb]);
    let mut sink = 0.0;
    let simbody = time_per_call(|r| {
        q[first] = q0 + 1e-6 * ((r % 2) as f64);
        st.set_q(&q).expect("set q");
        st.set_u(&u).expect("set u");
        sys.realize(&mut st, Stage::Velocity).expect("realize");
        sys.body_transforms(&st, &mut xf).expect("transforms");
        sys.body_velocities(&st, &mut vel).expect("velocities");
        sink += xf[9] + vel[0];
    });

    let mut hs = handsim::State::new(Arc::clone(&model)).expect("state");
    let cq: Vec<f64> = model
        .coordinates()
        .iter()
        .map(|c| 0.5 * (c.range[0] + c.range[1]))
        .collect();
    hs.set_all_q(&cq).expect("q");
    hs.set_all_u(&vec![0.1; cq.len()]).expect("u");
    let full = time_per_call(|r| {
        hs.set_q(0, cq[0] + 1e-6 * ((r % 2) as f64));
        hs.realize().expect("realize");
        sink += hs.path_length(0);
    });
    println!(
        "{label} {}: {nfb} FunctionBased of {nb} bodies: simbody set q,u + realize Velocity + \
         read {:.1} µs; State::realize (with {} paths) {:.1} µs (checksum {sink:.3e})",
        if native { "native   " } else { "FB-only  " },
        simbody * 1e6,
        model.paths().len(),
        full * 1e6
    );
}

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
    bench_build(label, &osim, false);
    bench_build(label, &osim, true);
}

fn main() {
    let dir = models_dir();
    bench(
        "ARMS",
        dir.join("arms/Hand_Wrist_Model_for_development.osim"),
    );
    bench("MoBL", dir.join("mobl/MOBL_ARMS_41.osim"));
}
