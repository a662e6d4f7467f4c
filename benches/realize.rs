//! `cargo bench --bench realize`: cost of one kinematic realization of the shared models
//! (ARMS, MoBL) with CustomJoints built as native Pin/Universal mobilizers (the default) and
//! all-FunctionBased (OpenSim's way, `BuildOptions { native_mobilizers: false }`).
//!
//! Three measurements per build:
//! * `simbody`: set q and u on the Simbody state, realize Stage::Velocity, read every body
//!   transform and velocity (the multibody part of `State::realize`);
//! * the same to Stage::Position only, transforms only (what path lengths need);
//! * `State::realize`: the same through `handsim::State`, which also converts poses and
//!   evaluates every path (length, wrapping).
//!
//! A third line, `floor`, is not the model: its remaining two-coordinate FunctionBased joints are
//! replaced by plain Universals, to show what native two-axis mobilizers could save.
//!
//! Plain timing (no criterion), in CPU time of the benchmark thread: a warm-up, then fixed
//! batches, best batch reported; the builds are measured alternately five times and each keeps
//! its best. q alternates between two postures 1e-6 rad apart so nothing is reused between
//! evaluations.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use handsim::functions::Function;
use handsim::model::native_mobilizer::BuildOptions;
use handsim::osim::JointKind;
use handsim::simbody::{Mobilizer, Stage, System};
use handsim_testdata::shared_models_dir as models_dir;

/// CPU time (s) of the calling thread (`/proc/thread-self/schedstat`), so that other processes
/// on a busy machine distort the numbers less than wall time would; wall time if unavailable.
fn thread_seconds(wall: Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or_else(|| wall.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

/// Best-of-batches thread CPU time per call (s).
fn time_per_call(mut f: impl FnMut(usize)) -> f64 {
    for r in 0..200 {
        f(r);
    }
    let origin = Instant::now();
    let (batches, per_batch) = (5, 500);
    let mut best = f64::INFINITY;
    for b in 0..batches {
        let start = thread_seconds(origin);
        for r in 0..per_batch {
            f(b * per_batch + r);
        }
        best = best.min((thread_seconds(origin) - start) / per_batch as f64);
    }
    best
}

/// The two timed loops of one build; `measure` runs each once and returns (simbody, full) in
/// seconds per call.
struct Timed {
    model: Arc<handsim::Model>,
    sys: System,
    st: handsim::simbody::State,
    q: Vec<f64>,
    u: Vec<f64>,
    hs: handsim::State,
    cq: Vec<f64>,
    sink: f64,
}

impl Timed {
    fn new(osim: &handsim::osim::Model, native: bool) -> Timed {
        let model = Arc::new(
            handsim::Model::build_with(
                osim,
                &BuildOptions {
                    native_mobilizers: native,
                },
            )
            .expect("build"),
        );
        // A mid-range posture with nonzero speeds, in system layout.
        let sys = System::build(model.description()).expect("system");
        let st = sys.default_state().expect("state");
        let (mut q, mut u) = (vec![0.0; model.nq()], vec![0.0; model.nu()]);
        st.q(&mut q).expect("q");
        for c in model.coordinates() {
            q[c.q_index] = 0.5 * (c.range[0] + c.range[1]);
            u[c.u_index] = 0.1;
        }
        let mut hs = handsim::State::new(Arc::clone(&model)).expect("state");
        let cq: Vec<f64> = model
            .coordinates()
            .iter()
            .map(|c| 0.5 * (c.range[0] + c.range[1]))
            .collect();
        hs.set_all_q(&cq).expect("q");
        hs.set_all_u(&vec![0.1; cq.len()]).expect("u");
        Timed {
            model,
            sys,
            st,
            q,
            u,
            hs,
            cq,
            sink: 0.0,
        }
    }

    fn function_based(&self) -> usize {
        self.model
            .description()
            .bodies
            .iter()
            .filter(|b| {
                matches!(
                    b.mobilizer,
                    handsim::simbody::Mobilizer::FunctionBased { .. }
                )
            })
            .count()
    }

    fn measure(&mut self) -> (f64, f64, f64) {
        let first = self.model.coordinates()[0].q_index;
        let q0 = self.q[first];
        let nb = self.sys.num_bodies();
        let (mut xf, mut vel) = (vec![0.0; 12 * nb], vec![0.0; 6 * nb]);
        let (sys, st, q, u, sink) = (
            &self.sys,
            &mut self.st,
            &mut self.q,
            &self.u,
            &mut self.sink,
        );
        let simbody = time_per_call(|r| {
            q[first] = q0 + 1e-6 * ((r % 2) as f64);
            st.set_q(q).expect("set q");
            st.set_u(u).expect("set u");
            sys.realize(st, Stage::Velocity).expect("realize");
            sys.body_transforms(st, &mut xf).expect("transforms");
            sys.body_velocities(st, &mut vel).expect("velocities");
            *sink += xf[9] + vel[0];
        });
        let position = time_per_call(|r| {
            q[first] = q0 + 1e-6 * ((r % 2) as f64);
            st.set_q(q).expect("set q");
            sys.realize(st, Stage::Position).expect("realize");
            sys.body_transforms(st, &mut xf).expect("transforms");
            *sink += xf[9];
        });
        let (hs, cq0) = (&mut self.hs, self.cq[0]);
        let full = time_per_call(|r| {
            hs.set_q(0, cq0 + 1e-6 * ((r % 2) as f64));
            hs.realize().expect("realize");
            *sink += hs.path_length(0);
        });
        (simbody, full, position)
    }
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
    // Alternate the builds and keep each one's best round, so load from other processes hits
    // them alike. The third is a cost floor, not the model: every CustomJoint left
    // FunctionBased with two coordinates becomes a Universal about its F frame's x and y
    // (different kinematics, same tree), i.e. what a native two-axis mobilizer could cost.
    let mut floor = osim.clone();
    let probe = handsim::Model::build(&osim).expect("build");
    for (d, b) in probe.description().bodies.iter().zip(probe.bodies()) {
        let j = &mut floor.joints[b.joint];
        if let (Mobilizer::FunctionBased { .. }, JointKind::Custom(st), [c0, c1]) =
            (&d.mobilizer, &mut j.kind, &j.coordinates[..])
        {
            for (k, ax) in st.axes.iter_mut().enumerate() {
                ax.axis = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]][k % 3];
                (ax.coordinates, ax.function) = match k {
                    0 => (vec![*c0], Function::linear(1.0, 0.0)),
                    1 => (vec![*c1], Function::linear(1.0, 0.0)),
                    _ => (vec![], Function::constant(0.0)),
                };
            }
        }
    }
    let mut builds = [
        Timed::new(&osim, false),
        Timed::new(&osim, true),
        Timed::new(&floor, true),
    ];
    let mut best = [(f64::INFINITY, f64::INFINITY, f64::INFINITY); 3];
    for _ in 0..5 {
        for (b, t) in builds.iter_mut().zip(best.iter_mut()) {
            let (s, f, p) = b.measure();
            *t = (t.0.min(s), t.1.min(f), t.2.min(p));
        }
    }
    for (k, (b, t)) in builds.iter().zip(best).enumerate() {
        println!(
            "{label} {}: {} FunctionBased of {} bodies: simbody set q,u + realize Velocity + \
             read {:.1} µs (set q + realize Position + read transforms {:.1} µs); \
             State::realize (with {} paths) {:.1} µs (checksum {:.3e})",
            ["FB-only", "native ", "floor  "][k],
            b.function_based(),
            b.sys.num_bodies(),
            t.0 * 1e6,
            t.2 * 1e6,
            b.model.paths().len(),
            t.1 * 1e6,
            b.sink
        );
    }
}

fn main() {
    let dir = models_dir();
    bench(
        "ARMS",
        dir.join("arms/Hand_Wrist_Model_for_development.osim"),
    );
    bench("MoBL", dir.join("mobl/MOBL_ARMS_41.osim"));
}
