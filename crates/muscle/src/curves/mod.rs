//! Millard's muscle curves, each a chain of quintic Bézier corners built once from the OpenSim
//! properties; evaluation allocates nothing.

pub mod active_force_length;
pub mod fiber_force_length;
pub mod force_velocity;
pub mod force_velocity_inverse;
pub mod quintic_bezier;
pub mod tendon_force_length;

pub use active_force_length::{ActiveForceLengthCurve, ActiveForceLengthParameters};
pub use fiber_force_length::{FiberForceLengthCurve, FiberForceLengthParameters};
pub use force_velocity::{ForceVelocityCurve, ForceVelocityParameters};
pub use force_velocity_inverse::ForceVelocityInverseCurve;
pub use quintic_bezier::{CurveSample, QuinticBezierSegment, SmoothSegmentedCurve};
pub use tendon_force_length::{TendonForceLengthCurve, TendonForceLengthParameters};
