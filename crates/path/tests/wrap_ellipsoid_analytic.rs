//! Analytic checks of `wrap_ellipsoid`, independent of OpenSim.
//!
//! * A sphere-shaped ellipsoid: the wrap lies on the great circle through p1, p2 and the
//!   centre; its length is two tangent lines √(|p|² − R²) plus the arc R·θ, with
//!   θ = ∠(p1, p2) − acos(R/|p1|) − acos(R/|p2|).
//! * A true ellipsoid with the path in a symmetry plane: tangent points from the polar line
//!   x·Pₓ/a² + z·P_z/c² = 1, arc length by quadrature.
//! * Clear, short-segment, collinear and inside cases give `NoWrap` / `InsideRadius`.
//!
//! Error budget (stated per test): the surface length is OpenSim's polyline of
//! N = ⌊chord/1 mm⌋ segments (≤ 499) through points at equal angles seen from the ray origin,
//! so it falls short of the smooth arc by about Σ κ²·h³/24 ≈ (arc)·(h/R)²/24 (h = segment
//! length); the tangent points only satisfy OpenSim's stopping test Σe² ≤ 1e-8 (scaled units),
//! which moves the total length by well under 1e-9 m here.

use handsim_path::wrap::ellipsoid::{check_dimensions, wrap_ellipsoid, wrap_ellipsoid_with_points};
use handsim_path::wrap::{Quadrant, WrapMethod, WrapOutcome, WrapResult};
use nalgebra::Vector3;

const METHODS: [WrapMethod; 3] = [WrapMethod::Hybrid, WrapMethod::Midpoint, WrapMethod::Axial];

fn mandatory(o: WrapOutcome, what: &str) -> WrapResult {
    match o {
        WrapOutcome::Mandatory(r) => r,
        other => panic!("{what}: expected Mandatory, got {other:?}"),
    }
}

/// Total path length and its smooth-arc counterpart for a sphere of radius `rad`, taking the
/// arc the way through the tangent points found.
fn sphere_expectation(rad: f64, p1: &Vector3<f64>, p2: &Vector3<f64>, long_way: bool) -> f64 {
    let ang = p1.angle(p2);
    let ang = if long_way {
        2.0 * std::f64::consts::PI - ang
    } else {
        ang
    };
    let t1 = (p1.norm_squared() - rad * rad).sqrt();
    let t2 = (p2.norm_squared() - rad * rad).sqrt();
    let theta = ang - (rad / p1.norm()).acos() - (rad / p2.norm()).acos();
    t1 + t2 + rad * theta
}

/// Polyline shortfall bound: arc·(h/R)²/24 with h the segment length, plus 1e-9 m.
fn polyline_bound(arc: f64, rad: f64, chord: f64) -> f64 {
    let n = ((chord / 0.001) as usize).clamp(1, 499) as f64;
    let h = arc / n;
    arc * (h / rad).powi(2) / 24.0 * 1.5 + 1e-9
}

#[test]
fn sphere_matches_great_circle() {
    let rad = 0.02;
    let dims = Vector3::new(rad, rad, rad);
    // Chords through the sphere at several offsets and orientations (deterministic).
    let mut worst: f64 = 0.0;
    let mut worst_poly: f64 = 0.0;
    for k in 0..40 {
        let t = k as f64;
        let dir = Vector3::new((0.7 * t).cos(), (0.7 * t).sin(), 0.3 * (1.3 * t).sin()).normalize();
        let off = Vector3::new(-(0.7 * t).sin(), (0.7 * t).cos(), 0.0).normalize()
            * (rad * 0.9 * ((k % 10) as f64) / 10.0);
        let p1 = off - dir * (2.5 * rad + 0.001 * t);
        let p2 = off + dir * (3.0 * rad + 0.0005 * t);
        for m in METHODS {
            let r = mandatory(
                wrap_ellipsoid(&dims, Quadrant::All, m, &p1, &p2),
                &format!("chord {k} {m:?}"),
            );
            // Tangency and on-surface, to OpenSim's solve tolerance.
            for (p, q) in [(&p1, &r.r1), (&p2, &r.r2)] {
                assert!((q.norm() - rad).abs() < 1e-6, "chord {k}: off surface");
                let c = (p - q).normalize().dot(&q.normalize());
                assert!(c.abs() < 1e-3, "chord {k} {m:?}: not tangent, cos = {c}");
            }
            let total = (p1 - r.r1).norm() + r.surface_length + (r.r2 - p2).norm();
            let expect = sphere_expectation(rad, &p1, &p2, false);
            let arc = expect - (p1 - r.r1).norm() - (p2 - r.r2).norm();
            let bound = polyline_bound(arc, rad, (r.r1 - r.r2).norm());
            let err = expect - total;
            assert!(
                err > -1e-9 && err < bound,
                "chord {k} {m:?}: length {total} vs great circle {expect} (err {err:.3e}, bound {bound:.3e})"
            );
            worst = worst.max(err.abs());
            // The polyline itself: N equal chords of the arc θ (rays from the centre),
            // N = ⌊2R·sin(θ/2)/1 mm⌋ ≤ 499.
            let theta = arc / rad;
            let n = ((2.0 * rad * (theta / 2.0).sin() / 0.001) as usize).clamp(1, 499) as f64;
            let poly = expect - arc + n * 2.0 * rad * (theta / (2.0 * n)).sin();
            worst_poly = worst_poly.max((poly - total).abs());
        }
    }
    println!("sphere: worst |L − L_great_circle| = {worst:.3e} m (polyline discretisation)");
    println!("sphere: worst |L − L_exact_polyline| = {worst_poly:.3e} m (tangent solve tolerance)");
    // The tangent solve stops at Σe² ≤ 1e-8 (scaled), i.e. residuals up to 1e-4·(a+b+c)/3
    // = 2e-6 m here, which leaves r1, r2 up to ~1e-6 m off the exact tangent points and moves
    // the length by up to ~1e-7 m.
    assert!(worst_poly < 2e-7, "polyline mismatch {worst_poly:.3e} m");
}

#[test]
fn sphere_quadrant_takes_the_active_side() {
    let rad = 0.02;
    let dims = Vector3::new(rad, rad, rad);
    // The chord crosses at x = −0.3R, so the short way is over −x; +x forces the long way.
    let p1 = Vector3::new(-0.3 * rad, -3.0 * rad, 0.0);
    let p2 = Vector3::new(-0.3 * rad, 3.0 * rad, 0.0);
    for m in METHODS {
        for (q, over_plus_x) in [
            (Quadrant::All, false),
            (Quadrant::Negative(0), false),
            (Quadrant::Positive(0), true),
        ] {
            let r = mandatory(
                wrap_ellipsoid(&dims, q, m, &p1, &p2),
                &format!("{m:?} {q:?}"),
            );
            assert_eq!(
                r.r1.x > 0.0,
                over_plus_x,
                "{m:?} {q:?}: r1 on the wrong side"
            );
            assert_eq!(
                r.r2.x > 0.0,
                over_plus_x,
                "{m:?} {q:?}: r2 on the wrong side"
            );
            let total = (p1 - r.r1).norm() + r.surface_length + (r.r2 - p2).norm();
            // Angle between p1 and p2 measured through +x is the "long way" here.
            let expect = sphere_expectation(rad, &p1, &p2, over_plus_x);
            let arc = expect - (p1 - r.r1).norm() - (p2 - r.r2).norm();
            let bound = polyline_bound(arc, rad, (r.r1 - r.r2).norm());
            let err = expect - total;
            assert!(
                err > -1e-9 && err < bound,
                "{m:?} {q:?}: {total} vs {expect} (err {err:.3e}, bound {bound:.3e})"
            );
        }
    }
}

/// Arc length of the ellipse (a cos u, c sin u) from u0 to u1 (Simpson, 20000 panels).
fn ellipse_arc(a: f64, c: f64, u0: f64, u1: f64) -> f64 {
    let n = 20000;
    let h = (u1 - u0) / n as f64;
    let f = |u: f64| ((a * u.sin()).powi(2) + (c * u.cos()).powi(2)).sqrt();
    let mut s = f(u0) + f(u1);
    for i in 1..n {
        s += f(u0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Tangent point parameter u on the ellipse (a cos u, c sin u) from an outside point (px, pz),
/// the one with the larger (`upper`) or smaller z.
fn ellipse_tangent(a: f64, c: f64, px: f64, pz: f64, upper: bool) -> f64 {
    // Polar line: cos u·px/a + sin u·pz/c = 1 ⇒ R cos(u − φ) = 1.
    let (xa, zc) = (px / a, pz / c);
    let rr = xa.hypot(zc);
    let phi = zc.atan2(xa);
    let d = (1.0 / rr).acos();
    let (u1, u2) = (phi + d, phi - d);
    let z = |u: f64| c * u.sin();
    if (z(u1) > z(u2)) == upper {
        u1
    } else {
        u2
    }
}

#[test]
fn ellipse_cross_section_matches_quadrature() {
    // Path in the symmetry plane y = 0 of an elongated ellipsoid (ARMS-like dimensions),
    // chord through the body (|h| < c), wrapping over the top (h ≥ 0) or the bottom.
    let (a, b, c) = (0.025, 0.013, 0.012);
    let dims = Vector3::new(a, b, c);
    for (k, (px, h)) in [(0.05, 0.006), (0.04, 0.0), (0.07, 0.009), (0.035, -0.004)]
        .into_iter()
        .enumerate()
    {
        let p1 = Vector3::new(-px, 0.0, h);
        let p2 = Vector3::new(px, 0.0, h);
        // The chord midpoint (0, 0, h) projects to the top (h ≥ 0) or the bottom.
        let upper = h >= 0.0;
        let u1 = ellipse_tangent(a, c, p1.x, p1.z, upper);
        let u2 = ellipse_tangent(a, c, p2.x, p2.z, upper);
        let t1 = Vector3::new(a * u1.cos(), 0.0, c * u1.sin());
        let t2 = Vector3::new(a * u2.cos(), 0.0, c * u2.sin());
        let arc = ellipse_arc(a, c, u2.min(u1), u2.max(u1));
        let expect = (p1 - t1).norm() + arc + (p2 - t2).norm();
        // Over the top: the Frans/fan choices may pick a different plane for a chord along
        // x (the ellipse is not a sphere), so only the midpoint method is analytic here.
        let r = mandatory(
            wrap_ellipsoid(&dims, Quadrant::All, WrapMethod::Midpoint, &p1, &p2),
            &format!("ellipse {k}"),
        );
        assert!(
            r.r1.y.abs() < 1e-12 && r.r2.y.abs() < 1e-12,
            "left the plane y = 0"
        );
        let ep = (r.r1 - t1).norm().max((r.r2 - t2).norm());
        assert!(ep < 1e-6, "ellipse {k}: tangent points off by {ep:.3e} m");
        let total = (p1 - r.r1).norm() + r.surface_length + (r.r2 - p2).norm();
        // Curvature radius ≥ c²/a on this ellipse.
        let bound = polyline_bound(arc, c * c / a, (r.r1 - r.r2).norm());
        let err = expect - total;
        println!("ellipse {k}: L = {total:.9} m, analytic {expect:.9} m, err {err:.3e} (bound {bound:.3e})");
        assert!(
            err > -1e-8 && err < bound,
            "ellipse {k}: err {err:.3e} bound {bound:.3e}"
        );
    }
}

#[test]
fn no_wrap_cases() {
    let dims = Vector3::new(0.03, 0.02, 0.05);
    for m in METHODS {
        // Line passes beside the ellipsoid.
        let o = wrap_ellipsoid(
            &dims,
            Quadrant::All,
            m,
            &Vector3::new(0.06, 0.05, 0.0),
            &Vector3::new(0.06, -0.05, 0.01),
        );
        assert_eq!(o, WrapOutcome::NoWrap, "{m:?}: clear line");
        // The infinite line hits, the segment stops short.
        let o = wrap_ellipsoid(
            &dims,
            Quadrant::Positive(2),
            m,
            &Vector3::new(0.06, 0.0, 0.0),
            &Vector3::new(0.1, 0.001, 0.0),
        );
        assert_eq!(o, WrapOutcome::NoWrap, "{m:?}: short segment");
        // Both points on one ray from the centre.
        let o = wrap_ellipsoid(
            &dims,
            Quadrant::All,
            m,
            &Vector3::new(0.0, 0.0, 0.06),
            &Vector3::new(0.0, 0.0, 0.09),
        );
        assert_eq!(o, WrapOutcome::NoWrap, "{m:?}: collinear");
        // An end point inside.
        for q in [Quadrant::All, Quadrant::Negative(1)] {
            let o = wrap_ellipsoid(
                &dims,
                q,
                m,
                &Vector3::new(0.01, 0.005, -0.02),
                &Vector3::new(0.1, 0.0, 0.0),
            );
            assert_eq!(o, WrapOutcome::InsideRadius, "{m:?} {q:?}: inside");
        }
    }
    // Bad dimensions: refused by the checker and never a wrap (no panic).
    let bad = Vector3::new(0.01, 0.0, 0.02);
    assert!(check_dimensions(&bad).is_err());
    assert!(check_dimensions(&dims).is_ok());
    let o = wrap_ellipsoid(
        &bad,
        Quadrant::All,
        WrapMethod::Hybrid,
        &Vector3::new(-0.1, 0.0, 0.0),
        &Vector3::new(0.1, 0.0, 0.0),
    );
    assert_eq!(o, WrapOutcome::NoWrap);
}

#[test]
fn surface_points_lie_on_the_surface_and_sum_to_the_length() {
    let dims = Vector3::new(0.015, 0.015, 0.1);
    let p1 = Vector3::new(-0.04, 0.004, -0.03);
    let p2 = Vector3::new(0.035, -0.006, 0.05);
    for m in METHODS {
        for q in [Quadrant::All, Quadrant::Positive(0), Quadrant::Negative(1)] {
            let plain = mandatory(wrap_ellipsoid(&dims, q, m, &p1, &p2), "plain");
            let full = mandatory(wrap_ellipsoid_with_points(&dims, q, m, &p1, &p2), "full");
            assert!(plain.surface_points.is_empty());
            assert_eq!(plain.r1, full.r1);
            assert_eq!(plain.r2, full.r2);
            assert_eq!(plain.surface_length, full.surface_length);
            let pts = &full.surface_points;
            let n = ((full.r1 - full.r2).norm() / 0.001) as usize;
            assert_eq!(pts.len(), n.min(499) + 1, "{m:?} {q:?}: point count");
            assert!((pts[0] - full.r1).norm() < 1e-15 && (pts[n] - full.r2).norm() < 1e-15);
            let mut sum = 0.0;
            for w in pts.windows(2) {
                sum += (w[1] - w[0]).norm();
            }
            assert!(
                (sum - full.surface_length).abs() < 1e-12,
                "{m:?} {q:?}: sum"
            );
            for p in &pts[1..n] {
                let e = (p.x / dims.x).powi(2) + (p.y / dims.y).powi(2) + (p.z / dims.z).powi(2);
                assert!(
                    (e - 1.0).abs() < 1e-9,
                    "{m:?} {q:?}: interior point off surface"
                );
            }
        }
    }
}
