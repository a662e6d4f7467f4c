//! The pennation angle of OpenSim's deprecated muscles (`ActivationFiberLengthMuscle_Deprecated::
//! calcPennation`, used by `Schutte1993Muscle_Deprecated` and `Delp1990Muscle_Deprecated`).
//!
//! Constant muscle width `w = l_opt sin φ_opt`: `φ = asin(w/lᶜᴱ)`, with OpenSim's guards — a fibre
//! shorter than machine ε, a NaN or non-positive ratio give 0, a ratio ≥ 1 gives π/2. Unlike
//! [`crate::pennation::FixedWidthPennation`] there is no maximum angle and no minimum fibre length.

/// `φ(lᶜᴱ)` (rad) for fibre length `fiber_length`, optimal fibre length `optimal_fiber_length`
/// (any unit, the same for both: the muscles call it with normalized lengths, `l_opt = 1`, and
/// with metres) and pennation angle at optimal length `pennation_angle_at_optimal` (rad).
pub fn calc_pennation(
    fiber_length: f64,
    optimal_fiber_length: f64,
    pennation_angle_at_optimal: f64,
) -> f64 {
    if fiber_length < f64::EPSILON {
        return 0.0;
    }
    let value = optimal_fiber_length * pennation_angle_at_optimal.sin() / fiber_length;
    if value.is_nan() || value <= 0.0 {
        0.0
    } else if value >= 1.0 {
        std::f64::consts::PI / 2.0
    } else {
        value.asin()
    }
}

#[cfg(test)]
mod tests {
    use super::calc_pennation;

    #[test]
    fn guards() {
        assert_eq!(calc_pennation(0.0, 0.1, 0.3), 0.0);
        assert_eq!(calc_pennation(0.1, 0.1, 0.0), 0.0);
        assert_eq!(calc_pennation(0.01, 0.1, 1.0), std::f64::consts::PI / 2.0);
        assert_eq!(calc_pennation(f64::NAN, 0.1, 0.3), 0.0);
        assert!((calc_pennation(0.1, 0.1, 0.3) - 0.3).abs() < 1e-15);
    }
}
