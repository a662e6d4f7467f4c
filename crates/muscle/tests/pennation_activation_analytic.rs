//! Analytic checks of the fixed-width pennation and first-order activation models.

use handsim_muscle::{FirstOrderActivation, FixedWidthPennation};

/// φ = asin(h/l), lᵀ = L − l cos φ, and the analytic dφ/dl against a central difference
/// (step 1e-7 m: truncation ~1e-14, rounding ~1e-9 relative ⇒ tolerance 1e-7 relative).
#[test]
fn pennation_geometry() {
    let p = FixedWidthPennation::new(0.05, 0.3, 0.1f64.acos()).unwrap();
    let h = 0.05 * 0.3f64.sin();
    assert_eq!(p.height(), h);
    assert!((p.min_fiber_length() - h / 0.1f64.acos().sin()).abs() < 1e-18);
    for l in [0.03, 0.05, 0.08] {
        let phi = p.pennation_angle(l);
        assert!((phi - (h / l).asin()).abs() < 1e-15);
        let fd = (p.pennation_angle(l + 1e-7) - p.pennation_angle(l - 1e-7)) / 2e-7;
        let an = p.d_pennation_angle_d_fiber_length(l);
        assert!(
            (fd - an).abs() <= 1e-7 * an.abs(),
            "dphi/dl at {l}: {fd} vs {an}"
        );
        // fibre length back from path and tendon length
        let tl = p.tendon_length(phi.cos(), l, 0.3);
        assert!((p.fiber_length(0.3, tl) - l).abs() < 1e-15);
    }
    // below the minimum length the angle saturates at φ_max
    assert_eq!(p.pennation_angle(0.5 * p.min_fiber_length()), 0.1f64.acos());
    // no pennation at all
    let z = FixedWidthPennation::new(0.05, 0.0, 0.1f64.acos()).unwrap();
    assert_eq!(z.pennation_angle(0.01), 0.0);
    assert_eq!(z.pennation_angular_velocity(0.0, 0.05, 1.0), 0.0);
    assert!(FixedWidthPennation::new(0.0, 0.1, 1.0).is_err());
    assert!(FixedWidthPennation::new(0.05, 1.6, 1.0).is_err());
}

/// ȧ = (u − a)/τ with τ = τ_act(0.5 + 1.5a) rising, τ_deact/(0.5 + 1.5a) falling (exact
/// arithmetic on representable inputs ⇒ tolerance 1e-12 relative).
#[test]
fn activation_dynamics() {
    let m = FirstOrderActivation::new(0.01, 0.04, 0.01).unwrap();
    let rise = m.derivative(0.5, 1.0);
    assert!((rise - 0.5 / (0.01 * 1.25)).abs() <= 1e-12 * rise);
    let fall = m.derivative(0.5, 0.0);
    assert!((fall + 0.5 / (0.04 / 1.25)).abs() <= 1e-12 * fall.abs());
    // below a_min the state is clamped first
    assert_eq!(m.derivative(-1.0, 0.01), 0.0);
    assert_eq!(m.clamp(2.0), 1.0);
    assert!(FirstOrderActivation::new(0.0, 0.04, 0.01).is_err());
    assert!(FirstOrderActivation::new(0.01, 0.04, 1.0).is_err());
}
