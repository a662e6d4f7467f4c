//! `cargo bench -p handsim-muscle --bench millard`: time per call of the muscle's hot paths —
//! one curve value, one full evaluation (length, damped velocity solve, forces, derivatives) and
//! one static equilibrium — for a pennated default muscle. Plain timing (no criterion): a
//! warm-up, then fixed batches with inputs varied per call, reporting the best batch.

use handsim_muscle::{
    compute_initial_fiber_equilibrium, Millard2012Muscle, Millard2012Parameters, MuscleInput,
};
use std::hint::black_box;
use std::time::Instant;

fn best_of(label: &str, n: usize, mut f: impl FnMut(usize) -> f64) {
    let mut acc = 0.0;
    for i in 0..n / 10 {
        acc += f(i);
    }
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for i in 0..n {
            acc += f(i);
        }
        best = best.min(t.elapsed().as_secs_f64() / n as f64);
    }
    black_box(acc);
    println!("{label:<40} {:>9.1} ns", best * 1e9);
}

fn main() {
    let m = Millard2012Muscle::new(Millard2012Parameters {
        pennation_angle_at_optimal: 0.2,
        ..Default::default()
    })
    .expect("default muscle");
    let fal = m.active_force_length_curve();
    best_of("active force-length value", 1_000_000, |i| {
        fal.value(black_box(0.5 + (i % 1000) as f64 * 1e-3))
    });
    let fv = m.force_velocity_curve();
    best_of("force-velocity value and slope", 1_000_000, |i| {
        fv.value_and_derivative(black_box(-0.9 + (i % 1000) as f64 * 1.8e-3))
            .1
    });
    best_of("evaluate (damped, compliant)", 200_000, |i| {
        let input = MuscleInput {
            path_length: 0.3,
            lengthening_speed: 0.01 * ((i % 7) as f64 - 3.0),
            activation: 0.5,
            fiber_length: 0.09 + (i % 100) as f64 * 1e-4,
            excitation: 0.6,
        };
        m.evaluate(black_box(&input))
            .map_or(0.0, |e| e.dynamics.tendon_force)
    });
    best_of("static equilibrium", 20_000, |i| {
        compute_initial_fiber_equilibrium(&m, 0.5, black_box(0.28 + (i % 10) as f64 * 0.002))
            .ok()
            .and_then(|e| e.fiber_length())
            .unwrap_or(0.0)
    });
}
