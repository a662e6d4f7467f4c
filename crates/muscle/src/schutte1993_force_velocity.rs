//! The fibre velocity of `Schutte1993Muscle_Deprecated` (OpenSim 4.6 `calcFiberVelocity`, by Chris
//! Raasch and Lisa Schutte): the inverse of a Hill force–velocity relation with linear damping,
//! solved in closed form.
//!
//! Normalized units: forces over `F_iso`, velocities in `l_opt` per `time_scale`. With the
//! velocity-dependent force `F_v = fse/cos φ − fpe` (at least 0), `a·fal` the isometric active
//! force and damping `d`, constants `k_v = 0.15`, slope `k = 0.13`, `f_max = 1.4`:
//! * `F_v < −d`: `v = F_v/d`;
//! * `F_v < a·fal` (shortening): the smaller root of `v² + b v + c`, `c = k_v(F_v − a·fal)/d`,
//!   `b = −k_v(F_v/k_v + a·fal + d)/d`;
//! * otherwise (lengthening): the larger root, `c = −k k_v/(d(k_v + 1))·(F_v − a·fal)`,
//!   `b = −(F_v/d − f_max a·fal/d − k k_v/(k_v + 1))`.
//!
//! The operations are OpenSim's, in its order, so the result is the same to the last bit.

/// `k_v`: shape of the concentric branch.
pub const KV: f64 = 0.15;
/// Slope factor of the eccentric branch.
pub const SLOPE_K: f64 = 0.13;
/// Eccentric force asymptote `f_max` (times `a·fal`).
pub const FMAX: f64 = 1.4;

/// The normalized fibre velocity (l_opt per `time_scale`; positive = lengthening) for activation
/// `activation` (used as given), active force–length multiplier `active_force` (clamped at 0 by
/// the caller), velocity-dependent force `velocity_dependent_force` and damping `damping`.
pub fn fiber_velocity(
    activation: f64,
    active_force: f64,
    velocity_dependent_force: f64,
    damping: f64,
) -> f64 {
    let (a, fal, fv, d) = (activation, active_force, velocity_dependent_force, damping);
    if fv < -d {
        fv / d
    } else if fv < a * fal {
        let c = KV * (fv - a * fal) / d;
        let b = -KV * (fv / KV + a * fal + d) / d;
        (-b - (b * b - 4.0 * c).sqrt()) / 2.0
    } else {
        let c = -(SLOPE_K * KV / (d * (KV + 1.0))) * (fv - a * fal);
        let b = -(fv / d - FMAX * a * fal / d - SLOPE_K * KV / (KV + 1.0));
        (-b + (b * b - 4.0 * c).sqrt()) / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::fiber_velocity;

    #[test]
    fn isometric_force_gives_zero_velocity() {
        // F_v = a·fal: c = 0, the lengthening root is max(−b, 0) with b > 0 here → 0
        let v = fiber_velocity(0.5, 0.8, 0.4, 0.1);
        assert!(v.abs() < 1e-15, "{v}");
        // less force than isometric shortens, more lengthens
        assert!(fiber_velocity(0.5, 0.8, 0.2, 0.1) < 0.0);
        assert!(fiber_velocity(0.5, 0.8, 0.6, 0.1) > 0.0);
    }
}
