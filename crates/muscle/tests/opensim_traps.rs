//! Regression tests for the Millard traps of opensim-semantics.md §10 (7, 8, 9), with analytic
//! expectations (the OpenSim numbers behind them are in millard_vs_opensim.rs).

use handsim_muscle::{
    compute_initial_fiber_equilibrium, Millard2012Muscle, Millard2012Parameters,
    Millard2012Variant, MuscleInput,
};

/// Trap 7: the damped default muscle evaluates fal with minimum 0 and FV with flat ends, not
/// the class defaults (0.1 and the file's slopes). Exact: constants outside the Bézier domain.
#[test]
fn trap_7_damped_muscle_uses_fixed_up_curves() {
    let m = Millard2012Muscle::new(Millard2012Parameters::default()).unwrap();
    assert_eq!(m.variant(), Millard2012Variant::Damped);
    assert_eq!(m.active_force_length_curve().value(0.2), 0.0);
    assert_eq!(m.active_force_length_curve().value(2.5), 0.0);
    let (v, s) = m.force_velocity_curve().value_and_derivative(-1.5);
    assert_eq!((v, s), (0.0, 0.0));
    // the private inverse keeps half the near-vmax slopes: 1/0.125 = 8 below fv = 0
    let inv = m.force_velocity_inverse_curve();
    assert_eq!(inv.parameters().concentric_slope_at_vmax, 0.125);
    assert_eq!(inv.parameters().eccentric_slope_at_vmax, 0.075);
    assert_eq!(inv.sample(-0.1).d1, 8.0);
    // classic Hill raises them instead
    let c = Millard2012Muscle::new(Millard2012Parameters {
        fiber_damping: 0.0,
        ..Default::default()
    })
    .unwrap();
    assert_eq!(c.variant(), Millard2012Variant::ClassicHill);
    assert_eq!(c.active_force_length_curve().value(0.2), 0.1);
    assert_eq!(c.force_velocity_curve().sample(-1.5).d1, 0.125);
}

/// Trap 8: default_fiber_length is 0.1 m whatever l_opt is, and the initial state is that
/// value clamped to l_min — not an equilibrium.
#[test]
fn trap_8_default_fiber_length_is_not_equilibrium() {
    let p = Millard2012Parameters {
        optimal_fiber_length: 0.05,
        tendon_slack_length: 0.2,
        ..Default::default()
    };
    let m = Millard2012Muscle::new(p).unwrap();
    assert_eq!(m.initial_fiber_length(), 0.1);
    let eq = compute_initial_fiber_equilibrium(&m, 0.5, 0.25).unwrap();
    let lce = eq.fiber_length().unwrap();
    assert!(
        (lce - 0.1).abs() > 1e-3,
        "equilibrium {lce} should differ from 0.1"
    );
    // the raw activation may lie below a_min; forces use the clamped value
    let input = MuscleInput {
        path_length: 0.25,
        lengthening_speed: 0.0,
        activation: -0.3,
        fiber_length: lce,
        excitation: 0.0,
    };
    let e = m.evaluate(&input).unwrap();
    assert_eq!(e.dynamics.activation, 0.01);
}

/// Trap 9: the force on the path is the tendon force — F_iso·fse for a compliant tendon even
/// out of equilibrium, F_m·cos φ clipped at 0 for a rigid one. Tolerance 1e-12 relative
/// (same expression, different grouping).
#[test]
fn trap_9_path_force_is_tendon_force() {
    let m = Millard2012Muscle::new(Millard2012Parameters::default()).unwrap();
    let input = MuscleInput {
        path_length: 0.31,
        lengthening_speed: 0.05,
        activation: 0.7,
        fiber_length: 0.1,
        excitation: 0.7,
    };
    let e = m.evaluate(&input).unwrap();
    let fse = m
        .tendon_force_length_curve()
        .value(e.length.tendon_length / 0.2);
    assert!((e.dynamics.tendon_force - 1000.0 * fse).abs() <= 1e-12 * e.dynamics.tendon_force);
    // the damped velocity solve makes the fibre balance the tendon
    assert!((e.dynamics.fiber_force_along_tendon - e.dynamics.tendon_force).abs() < 1e-6);
    // rigid tendon, fast shortening with damping: fibre force would be negative ⇒ 0
    let r = Millard2012Muscle::new(Millard2012Parameters {
        ignore_tendon_compliance: true,
        fiber_damping: 0.5,
        ..Default::default()
    })
    .unwrap();
    let e = r
        .evaluate(&MuscleInput {
            path_length: 0.3,
            lengthening_speed: -0.9,
            activation: 0.01,
            fiber_length: f64::NAN,
            excitation: 0.0,
        })
        .unwrap();
    assert_eq!(e.dynamics.fiber_force, 0.0);
    assert_eq!(e.dynamics.tendon_force, 0.0);
    assert!(e.dynamics.passive_fiber_damping_force < 0.0);
}
