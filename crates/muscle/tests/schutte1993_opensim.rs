//! Schutte1993Muscle_Deprecated conformance against OpenSim 4.6
//! (tests/reference/muscle_schutte/schutte1993.json, written by tools/oracle/schutte_muscle.py).
//!
//! * Class defaults: every property and the three default curve tables, exact.
//! * States (a synthetic slider model with a class-default muscle — exponential passive curve —,
//!   a fully stated one and a pennated one reaching 90°, and, when the oracle found it, the 25
//!   muscles of OpenSim's wrist model; postures × speeds × activation × fibre-length states ×
//!   excitation): the states and the path length/speed OpenSim used are fed in; pennation,
//!   tendon length, fibre velocity, multipliers, forces and both state derivatives must satisfy
//!   `|ours − OpenSim| ≤ 1e-9·|OpenSim| + 1e-12` (SI units). The evaluation is closed-form, so
//!   the agreement is at rounding level (the worst error per quantity is printed).
//! * Initial fibre length (`computeEquilibrium` → `computeIsometricForce` at three activations
//!   per posture): fibre length and tendon force with the same tolerance — the secant/stiffness
//!   iteration is replicated step for step.

use handsim_functions::Function;
use handsim_muscle::{MuscleInput, Schutte1993Muscle, Schutte1993Parameters};
use handsim_testdata::num_at as num;
use serde_json::Value;
use std::collections::BTreeMap;

const REL: f64 = 1e-9;
const ABS: f64 = 1e-12;

fn reference() -> Value {
    handsim_testdata::reference_json("muscle_schutte/schutte1993.json", "schutte_muscle.py")
}

fn spline(v: &Value) -> Function {
    assert_eq!(v["type"], "SimmSpline");
    let xs = handsim_testdata::nums(&v["x"]);
    let ys = handsim_testdata::nums(&v["y"]);
    Function::simm_spline(xs, ys).unwrap()
}

/// A curve as the reader gives it: `None` when the file did not state it.
fn stated(v: &Value) -> Option<Function> {
    v["stated"].as_bool().unwrap().then(|| spline(v))
}

fn params(v: &Value) -> Schutte1993Parameters {
    Schutte1993Parameters {
        max_isometric_force: num(v, "max_isometric_force"),
        optimal_fiber_length: num(v, "optimal_fiber_length"),
        tendon_slack_length: num(v, "tendon_slack_length"),
        pennation_angle_at_optimal: num(v, "pennation_angle_at_optimal"),
        max_contraction_velocity: num(v, "max_contraction_velocity"),
        ignore_tendon_compliance: v["ignore_tendon_compliance"].as_bool().unwrap(),
        ignore_activation_dynamics: v["ignore_activation_dynamics"].as_bool().unwrap(),
        time_scale: num(v, "time_scale"),
        activation1: num(v, "activation1"),
        activation2: num(v, "activation2"),
        damping: num(v, "damping"),
        tendon_force_length_curve: stated(&v["tendon_force_length_curve"]),
        active_force_length_curve: stated(&v["active_force_length_curve"]),
        passive_force_length_curve: stated(&v["passive_force_length_curve"]),
        default_activation: 0.0,
        default_fiber_length: 0.0,
    }
}

/// Worst relative error per quantity, for the printout.
#[derive(Default)]
struct Worst(BTreeMap<&'static str, f64>);

impl Worst {
    fn check(&mut self, what: &'static str, ours: f64, theirs: f64, ctx: &dyn Fn() -> String) {
        let err = (ours - theirs).abs();
        assert!(
            err <= REL * theirs.abs() + ABS || (ours.is_nan() && theirs.is_nan()),
            "{what}: ours {ours:e} OpenSim {theirs:e} (error {err:e}) at {}",
            ctx()
        );
        let rel = if err == 0.0 || err.is_nan() {
            0.0
        } else {
            err / theirs.abs().max(f64::MIN_POSITIVE)
        };
        let e = self.0.entry(what).or_insert(0.0);
        *e = e.max(rel);
    }

    fn print(&self, title: &str) {
        println!("{title}: worst relative error per quantity (tolerance {REL:e}·|x| + {ABS:e})");
        for (k, v) in &self.0 {
            println!("  {k:32} {v:.3e}");
        }
    }
}

fn muscles(model: &Value) -> BTreeMap<String, Schutte1993Muscle> {
    model["params"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(name, p)| {
            let m = Schutte1993Muscle::new(params(p)).unwrap_or_else(|e| panic!("{name}: {e}"));
            (name.clone(), m)
        })
        .collect()
}

#[test]
fn class_defaults_match_opensim() {
    let r = reference();
    let d = &r["class_defaults"];
    let ours = Schutte1993Parameters::default();
    assert_eq!(params(d), ours);
    // the class's constructed curves are our default tables, point for point
    use handsim_muscle::schutte1993_curves as c;
    for (key, x, y) in [
        (
            "tendon_force_length_curve",
            &c::TENDON_X[..],
            &c::TENDON_Y[..],
        ),
        (
            "active_force_length_curve",
            &c::ACTIVE_X[..],
            &c::ACTIVE_Y[..],
        ),
        (
            "passive_force_length_curve",
            &c::PASSIVE_X[..],
            &c::PASSIVE_Y[..],
        ),
    ] {
        assert_eq!(handsim_testdata::nums(&d[key]["x"]), x, "{key} x");
        assert_eq!(handsim_testdata::nums(&d[key]["y"]), y, "{key} y");
    }
}

#[test]
fn the_synthetic_file_states_what_the_oracle_says() {
    // the stated flags drive the passive-curve quirk (behaviour 63): check the oracle saw them
    let r = reference();
    let synthetic = r["models"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["model"] == "synthetic")
        .expect("synthetic model");
    let p = &synthetic["params"];
    assert_eq!(p["defaults"]["passive_force_length_curve"]["stated"], false);
    assert_eq!(p["custom"]["passive_force_length_curve"]["stated"], true);
    let m = muscles(synthetic);
    assert!(m["defaults"].passive_is_exponential());
    assert!(!m["custom"].passive_is_exponential());
}

#[test]
fn states_match_opensim() {
    let r = reference();
    let mut total = 0;
    for model in r["models"].as_array().unwrap() {
        let label = model["model"].as_str().unwrap();
        let ms = muscles(model);
        let mut worst = Worst::default();
        for rec in model["states"].as_array().unwrap() {
            let name = rec["muscle"].as_str().unwrap();
            let m = &ms[name];
            let input = MuscleInput {
                path_length: num(rec, "path_length"),
                lengthening_speed: num(rec, "lengthening_speed"),
                activation: num(rec, "activation_state"),
                fiber_length: num(rec, "fiber_length_state"),
                excitation: num(rec, "excitation"),
            };
            let e = m.evaluate(&input).unwrap();
            let ctx = || format!("{label} {name} {input:?}");
            let mut c = |what: &'static str, ours: f64| {
                worst.check(what, ours, handsim_testdata::num(&rec[what]), &ctx)
            };
            c("activation", e.dynamics.activation);
            c("fiber_length", e.length.fiber_length);
            c("pennation_angle", e.length.pennation_angle);
            c("tendon_length", e.length.tendon_length);
            c("fiber_velocity", e.velocity.fiber_velocity);
            c("normalized_fiber_velocity", e.velocity.norm_fiber_velocity);
            c(
                "active_force_length_multiplier",
                e.length.active_force_length_multiplier,
            );
            c(
                "passive_force_multiplier",
                e.length.passive_force_multiplier,
            );
            c("active_fiber_force", e.dynamics.active_fiber_force);
            c("passive_fiber_force", e.dynamics.passive_fiber_force);
            c("tendon_force", e.dynamics.tendon_force);
            c("actuation", e.dynamics.tendon_force);
            c("activation_derivative", e.activation_derivative);
            c("fiber_length_derivative", e.fiber_length_derivative);
            total += 1;
        }
        worst.print(label);
    }
    assert!(total > 400, "only {total} states");
}

#[test]
fn initial_fiber_length_matches_opensim() {
    let r = reference();
    let mut worst = Worst::default();
    let mut iterations = 0;
    for model in r["models"].as_array().unwrap() {
        let label = model["model"].as_str().unwrap();
        let ms = muscles(model);
        for rec in model["equilibrium"].as_array().unwrap() {
            let name = rec["muscle"].as_str().unwrap();
            let (a, l) = (num(rec, "activation_state"), num(rec, "path_length"));
            let eq = ms[name].isometric_force(a, l);
            iterations = iterations.max(eq.iterations);
            let ctx = || format!("{label} {name} a = {a} L = {l}: {eq:?}");
            worst.check(
                "fiber_length",
                eq.fiber_length,
                num(rec, "fiber_length"),
                &ctx,
            );
            // the tendon force OpenSim reports is at the state it set (realized anew)
            let e = ms[name]
                .evaluate(&MuscleInput {
                    path_length: l,
                    lengthening_speed: num(rec, "lengthening_speed"),
                    activation: a,
                    fiber_length: eq.fiber_length,
                    excitation: 0.0,
                })
                .unwrap();
            worst.check(
                "tendon_force",
                e.dynamics.tendon_force,
                num(rec, "tendon_force"),
                &ctx,
            );
        }
    }
    worst.print("computeIsometricForce");
    println!("  most iterations: {iterations}");
}
