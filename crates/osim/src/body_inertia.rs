//! The inertia OpenSim 4.6 gives a body (`Body::getInertia`), and what handsim gives it.
//!
//! OpenSim reads `mass` and the Vec6 `inertia` (`Ixx Iyy Izz Ixy Ixz Iyz` about the mass centre)
//! and then (behaviour 64):
//! * a massless body (`|m| ≤ SignificantReal`) with an inertia of norm above SignificantReal gets
//!   **zero** inertia, with the warning "Body 'b' is massless but nonzero inertia provided.
//!   Inertia reset to zero.";
//! * otherwise it builds `SimTK::Inertia(moments, products)` in a try block; if Simbody throws
//!   (an inertia no rigid body can have: NaN, a negative moment, moments violating the triangle
//!   inequality such as `8.5 50 8.5`, a product above half a moment) it warns "Body b has invalid
//!   inertia" and uses a **sphere** with `|(Ixx, Iyy, Izz)|/√3` on the diagonal.
//!
//! Simbody only checks in builds without NDEBUG. The OpenSim 4.6 release wheel's Simbody does not,
//! so there the unphysical inertia is simulated as written, silently. The Simbody handsim links
//! (Debian's) does check — inside its own `realizeTopology`, out of reach of the caller — so
//! handsim cannot simulate such an inertia; it takes OpenSim's own fallback, the sphere, and the
//! reader warns with the body's name, line and both values. A departure from the release OpenSim
//! (same as a debug-built OpenSim), documented in behaviour 64.

use handsim_functions::SIGNIFICANT_REAL;

/// Whether OpenSim resets this body's inertia to zero: `|m| ≤ SignificantReal` and
/// `|I| > SignificantReal` (Euclidean norm of the Vec6).
pub fn massless_with_inertia(mass: f64, inertia: &[f64; 6]) -> bool {
    let norm = inertia.iter().map(|x| x * x).sum::<f64>().sqrt();
    mass.abs() <= SIGNIFICANT_REAL && norm > SIGNIFICANT_REAL
}

/// The sphere OpenSim's `Body::getInertia` falls back to when Simbody refuses `inertia`:
/// `|(Ixx, Iyy, Izz)|/√3` on the diagonal, no products.
pub fn sphere_inertia(inertia: &[f64; 6]) -> [f64; 6] {
    let [ixx, iyy, izz, ..] = *inertia;
    let diag = (ixx * ixx + iyy * iyy + izz * izz).sqrt() / 3.0f64.sqrt();
    [diag, diag, diag, 0.0, 0.0, 0.0]
}

/// The inertia (kg·m², about the mass centre) handsim simulates for `mass` and the file's
/// `inertia`: zero for a massless body ([`massless_with_inertia`], and also for `m = 0` with an
/// inertia below SignificantReal, a difference of at most 2e-14 kg·m²), OpenSim's sphere
/// ([`sphere_inertia`]) when Simbody's check refuses it ([`inertia_problem`]), else as given.
pub fn opensim_inertia(mass: f64, inertia: &[f64; 6]) -> [f64; 6] {
    if massless_with_inertia(mass, inertia) || mass == 0.0 {
        [0.0; 6]
    } else if inertia_problem(inertia).is_some() {
        sphere_inertia(inertia)
    } else {
        *inertia
    }
}

/// What Simbody's inertia check (`Inertia::errChk`, compiled only without NDEBUG) finds wrong
/// with `inertia`, in its order and with its tolerance `slop = max(Ixx + Iyy + Izz, 1)·√ε`;
/// `None` for a physical inertia.
pub fn inertia_problem(inertia: &[f64; 6]) -> Option<String> {
    let [ixx, iyy, izz, ixy, ixz, iyz] = *inertia;
    if inertia.iter().any(|x| x.is_nan()) {
        return Some("it contains a NaN".into());
    }
    if !(ixx >= -SIGNIFICANT_REAL && iyy >= -SIGNIFICANT_REAL && izz >= -SIGNIFICANT_REAL) {
        return Some(format!(
            "its diagonal ({ixx}, {iyy}, {izz}) has a negative moment"
        ));
    }
    let slop = (ixx + iyy + izz).max(1.0) * f64::EPSILON.sqrt();
    if !(ixx + iyy + slop >= izz && ixx + izz + slop >= iyy && iyy + izz + slop >= ixx) {
        return Some(format!(
            "its diagonal ({ixx}, {iyy}, {izz}) violates the triangle inequality (each moment \
             must be at most the sum of the other two)"
        ));
    }
    if !(ixx + slop >= (2.0 * iyz).abs()
        && iyy + slop >= (2.0 * ixz).abs()
        && izz + slop >= (2.0 * ixy).abs())
    {
        return Some(format!(
            "a product of inertia ({ixy}, {ixz}, {iyz}) is too large to be physical"
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_issue_example_is_a_triangle_violation_and_becomes_a_sphere() {
        let i = [8.5, 50.0, 8.5, 0.0, 0.0, 0.0];
        assert!(inertia_problem(&i).unwrap().contains("triangle inequality"));
        let d = (8.5f64 * 8.5 + 50.0 * 50.0 + 8.5 * 8.5).sqrt() / 3.0f64.sqrt();
        assert_eq!(opensim_inertia(2.0, &i), [d, d, d, 0.0, 0.0, 0.0]);
        let ok = [1.0, 2.0, 2.5, 0.1, 0.0, 0.0];
        assert_eq!(opensim_inertia(2.0, &ok), ok);
    }

    #[test]
    fn massless_bodies_lose_their_inertia() {
        let i = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
        assert!(massless_with_inertia(0.0, &i));
        assert!(massless_with_inertia(1e-15, &i));
        assert!(!massless_with_inertia(1e-3, &i));
        assert_eq!(opensim_inertia(0.0, &i), [0.0; 6]);
        assert!(!massless_with_inertia(0.0, &[0.0; 6]));
    }

    #[test]
    fn physical_inertias_pass() {
        assert_eq!(inertia_problem(&[1.0, 2.0, 2.5, 0.1, 0.0, 0.0]), None);
        assert!(inertia_problem(&[-1.0, 2.0, 2.5, 0.0, 0.0, 0.0]).is_some());
        assert!(inertia_problem(&[1.0, 1.0, 1.0, 0.0, 0.0, 0.9]).is_some());
    }
}
