//! Delp1990Muscle_Deprecated conformance against OpenSim 4.6
//! (tests/reference/muscle_delp/delp1990.json, written by tools/oracle/delp_muscle.py).
//!
//! * Class defaults: every property and the four default curve tables, exact.
//! * States (a synthetic slider model: class defaults, every property and curve stated, curves in
//!   the 4.x named form — which OpenSim does not read for this class, so they are its defaults —
//!   and pennated; postures × activation × fibre length × fibre velocity × excitation): the
//!   tendon force and the three state derivatives within `1e-9·|x| + 1e-12` (closed form: in
//!   practice bit-identical). OpenSim 4.6 can report nothing else for this class: every getter
//!   needing `MuscleLengthInfo` throws "calcActiveForce() NOT IMPLEMENTED" (checked too).
//! * Initial fibre length (`computeIsometricForce`, first guess `L − l_s`): fibre length and
//!   tendon force, same tolerance.

use handsim_functions::Function;
use handsim_muscle::{Delp1990Muscle, Delp1990Parameters, MuscleInput};
use handsim_testdata::num_at as num;
use serde_json::Value;
use std::collections::BTreeMap;

const REL: f64 = 1e-9;
const ABS: f64 = 1e-12;

fn reference() -> Value {
    handsim_testdata::reference_json("muscle_delp/delp1990.json", "delp_muscle.py")
}

fn stated(v: &Value) -> Option<Function> {
    v["stated"].as_bool().unwrap().then(|| {
        Function::simm_spline(
            handsim_testdata::nums(&v["x"]),
            handsim_testdata::nums(&v["y"]),
        )
        .unwrap()
    })
}

fn params(v: &Value) -> Delp1990Parameters {
    Delp1990Parameters {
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
        mass: num(v, "mass"),
        tendon_force_length_curve: stated(&v["tendon_force_length_curve"]),
        active_force_length_curve: stated(&v["active_force_length_curve"]),
        passive_force_length_curve: stated(&v["passive_force_length_curve"]),
        force_velocity_curve: stated(&v["force_velocity_curve"]),
    }
}

fn check(
    worst: &mut BTreeMap<&'static str, f64>,
    what: &'static str,
    ours: f64,
    theirs: f64,
    ctx: &dyn Fn() -> String,
) {
    let err = (ours - theirs).abs();
    assert!(
        err <= REL * theirs.abs() + ABS,
        "{what}: ours {ours:e} OpenSim {theirs:e} (error {err:e}) at {}",
        ctx()
    );
    let rel = if err == 0.0 { 0.0 } else { err / theirs.abs() };
    let e = worst.entry(what).or_insert(0.0);
    *e = e.max(rel);
}

fn muscles(model: &Value) -> BTreeMap<String, Delp1990Muscle> {
    model["params"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(n, p)| (n.clone(), Delp1990Muscle::new(params(p)).unwrap()))
        .collect()
}

#[test]
fn class_defaults_match_opensim() {
    let r = reference();
    let d = &r["class_defaults"];
    // a fresh object's old-style curve properties do not report "default": compare the numbers
    // here and the curve tables below
    let p = Delp1990Parameters {
        tendon_force_length_curve: None,
        active_force_length_curve: None,
        passive_force_length_curve: None,
        force_velocity_curve: None,
        ..params(d)
    };
    assert_eq!(p, Delp1990Parameters::default());
    use handsim_muscle::delp1990_curves as dc;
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
        (
            "force_velocity_curve",
            &dc::FORCE_VELOCITY_X[..],
            &dc::FORCE_VELOCITY_Y[..],
        ),
    ] {
        assert_eq!(handsim_testdata::nums(&d[key]["x"]), x, "{key} x");
        assert_eq!(handsim_testdata::nums(&d[key]["y"]), y, "{key} y");
    }
}

#[test]
fn states_match_opensim() {
    let r = reference();
    let model = &r["models"][0];
    let ms = muscles(model);
    // OpenSim reads curves only in the wrapper form for this (old-style property) class
    assert_eq!(
        model["params"]["custom"]["force_velocity_curve"]["stated"],
        true
    );
    assert_eq!(
        model["params"]["named"]["force_velocity_curve"]["stated"],
        false
    );
    let mut worst = BTreeMap::new();
    let states = model["states"].as_array().unwrap();
    for rec in states {
        let name = rec["muscle"].as_str().unwrap();
        assert!(rec["length_info"]
            .as_str()
            .unwrap()
            .contains("NOT IMPLEMENTED"));
        let input = MuscleInput {
            path_length: num(rec, "path_length"),
            lengthening_speed: num(rec, "lengthening_speed"),
            activation: num(rec, "activation_state"),
            fiber_length: num(rec, "fiber_length_state"),
            excitation: num(rec, "excitation"),
        };
        let v = num(rec, "fiber_velocity_state");
        let e = ms[name].evaluate(&input, v).unwrap();
        let ctx = || format!("{name} {input:?} v = {v}");
        let w = &mut worst;
        check(
            w,
            "actuation",
            e.evaluation.dynamics.tendon_force,
            num(rec, "actuation"),
            &ctx,
        );
        check(
            w,
            "activation_derivative",
            e.evaluation.activation_derivative,
            num(rec, "activation_derivative"),
            &ctx,
        );
        check(
            w,
            "fiber_length_derivative",
            e.evaluation.fiber_length_derivative,
            num(rec, "fiber_length_derivative"),
            &ctx,
        );
        check(
            w,
            "fiber_velocity_derivative",
            e.fiber_velocity_derivative,
            num(rec, "fiber_velocity_derivative"),
            &ctx,
        );
    }
    println!(
        "{} states; worst relative error per quantity:",
        states.len()
    );
    for (k, v) in &worst {
        println!("  {k:28} {v:.3e}");
    }
    assert!(states.len() > 500);
}

#[test]
fn initial_fiber_length_matches_opensim() {
    let r = reference();
    let model = &r["models"][0];
    let ms = muscles(model);
    let mut worst = BTreeMap::new();
    for rec in model["equilibrium"].as_array().unwrap() {
        let name = rec["muscle"].as_str().unwrap();
        let (a, l) = (num(rec, "activation_state"), num(rec, "path_length"));
        let eq = ms[name].isometric_force(a, l);
        let ctx = || format!("{name} a = {a} L = {l}: {eq:?}");
        check(
            &mut worst,
            "fiber_length",
            eq.fiber_length,
            num(rec, "fiber_length"),
            &ctx,
        );
        let e = ms[name]
            .evaluate(
                &MuscleInput {
                    path_length: l,
                    lengthening_speed: num(rec, "lengthening_speed"),
                    activation: a,
                    fiber_length: eq.fiber_length,
                    excitation: 0.0,
                },
                0.0,
            )
            .unwrap();
        check(
            &mut worst,
            "tendon_force",
            e.evaluation.dynamics.tendon_force,
            num(rec, "tendon_force"),
            &ctx,
        );
    }
    println!("computeIsometricForce: {worst:?}");
}
