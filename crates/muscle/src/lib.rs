//! OpenSim 4.6's `Millard2012EquilibriumMuscle`, `Thelen2003Muscle` and `Schutte1993Muscle_Deprecated`,
//! reproduced number for number.
//!
//! The crate knows curves, pennation, equilibrium, fibre velocity and activation — not bodies,
//! paths, XML or Simbody. It takes numbers (a [`Millard2012Parameters`], the path length and
//! lengthening speed, the activation and fibre-length states, the excitation) and gives numbers
//! ([`MuscleEvaluation`]: fibre length and velocity, forces, the tendon force the path carries,
//! state derivatives). SI units: m, m/s, N, rad, s.
//!
//! | concept | module |
//! |---|---|
//! | quintic Bézier corners and segmented curves | [`curves::quintic_bezier`] |
//! | active force–length, force–velocity (+ inverse), passive fibre and tendon force–length | [`curves`] |
//! | fixed-width pennation | [`pennation`] |
//! | first-order activation dynamics | [`activation`] |
//! | parameters, fix-ups, per-evaluation quantities | [`millard2012`] |
//! | static fibre equilibrium (`computeInitialFiberEquilibrium`) | [`equilibrium`] |
//! | Thelen2003Muscle: parameters and evaluation, curves, force–velocity, equilibrium | [`thelen2003`], [`thelen2003_curves`], [`thelen2003_force_velocity`], [`thelen2003_equilibrium`] |
//! | Schutte1993Muscle_Deprecated: parameters and evaluation, default curves, fibre velocity | [`schutte1993`], [`schutte1993_curves`], [`schutte1993_force_velocity`] |
//! | Delp1990Muscle_Deprecated (three states: fibre mass): parameters and evaluation, default force–velocity curve | [`delp1990`], [`delp1990_curves`] |
//! | the deprecated muscles' pennation and initial fibre length (`computeIsometricForce`) | [`deprecated_pennation`], [`deprecated_isometric_force`] |
//!
//! Construction validates every parameter as OpenSim does and returns a [`MuscleError`]
//! instead of throwing; evaluation never panics and allocates nothing.
//!
//! ```
//! use handsim_muscle::{equilibrium, Millard2012Muscle, Millard2012Parameters, MuscleInput};
//! let m = Millard2012Muscle::new(Millard2012Parameters::default())?;
//! // damped model: fal minimum forced to 0 at finalize (behaviour 7)
//! assert_eq!(m.active_force_length_curve().parameters().minimum_value, 0.0);
//! let eq = equilibrium::compute_initial_fiber_equilibrium(&m, 0.5, 0.3)?;
//! let lce = eq.fiber_length().unwrap();
//! let out = m.evaluate(&MuscleInput {
//!     path_length: 0.3, lengthening_speed: 0.0, activation: 0.5, fiber_length: lce, excitation: 0.5,
//! })?;
//! // at equilibrium the fibre force along the tendon equals the tendon force
//! assert!((out.dynamics.fiber_force_along_tendon - out.dynamics.tendon_force).abs() < 1e-4);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
// Parameter checks are written `!(condition)` on purpose, like OpenSim's `SimTK_ERRCHK(condition)`:
// a NaN fails the condition and is rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::manual_range_contains)]

pub mod activation;
pub mod curves;
pub mod delp1990;
pub mod delp1990_curves;
pub mod deprecated_isometric_force;
pub mod deprecated_pennation;
pub mod equilibrium;
mod error;
pub mod millard2012;
pub mod pennation;
pub mod schutte1993;
pub mod schutte1993_curves;
pub mod schutte1993_force_velocity;
pub mod thelen2003;
pub mod thelen2003_curves;
pub mod thelen2003_equilibrium;
pub mod thelen2003_force_velocity;

pub use activation::FirstOrderActivation;
pub use delp1990::{Delp1990Evaluation, Delp1990Muscle, Delp1990Parameters};
pub use equilibrium::{compute_initial_fiber_equilibrium, Equilibrium, EquilibriumState};
pub use error::{EquilibriumError, MuscleError};
pub use millard2012::{
    DynamicsInfo, LengthInfo, Millard2012Muscle, Millard2012Parameters, Millard2012Variant,
    MuscleEvaluation, MuscleInput, VelocityInfo,
};
pub use pennation::FixedWidthPennation;
pub use schutte1993::{Schutte1993Muscle, Schutte1993Parameters};
pub use thelen2003::{Thelen2003Muscle, Thelen2003Parameters};

/// SimTK's `SignificantReal` = ε^(7/8) ≈ 2.0e-14 (defined in handsim-functions; re-exported
/// here for the muscle's users).
pub use handsim_functions::SIGNIFICANT_REAL;

#[cfg(test)]
mod tests {
    // The design needs an immutable, shareable model: muscles must be Send + Sync.
    #[test]
    fn muscle_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<crate::Millard2012Muscle>();
        check::<crate::MuscleError>();
        check::<crate::EquilibriumError>();
    }
}
