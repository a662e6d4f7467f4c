//! OpenSim's `GeometryPath` computed from body poses and velocities: path points (fixed,
//! conditional, moving), wrap objects (cylinder, sphere, ellipsoid, torus), length, lengthening
//! speed and the forces a tension puts on the bodies. No XML, no Simbody: inputs are nalgebra
//! values.
//!
//! Use: build a [`PathDefinition`] once (immutable, `Send + Sync`), make one
//! [`PathWorkspace`] per thread, then per configuration call
//! [`PathWorkspace::compute`] (path + length), and as needed
//! [`PathWorkspace::lengthening_speed`] and [`PathWorkspace::compute_forces`] with the same
//! poses. Bodies are numbered by the caller (e.g. 0 = ground); `poses[b]` maps body b's frame
//! to ground. Units: m, rad, s, N.
//!
//! The wrap algorithms are OpenSim 4.6's heuristics, reproduced step by step (see each
//! module); the places where OpenSim's answer is not the geometric optimum are kept on purpose
//! and documented.
#![warn(missing_docs)]

pub mod error;
pub mod forces;
pub mod geometry_path;
pub mod lengthening_speed;
pub mod point;
pub mod wrap;
pub mod wrap_iteration;

pub use error::PathError;
pub use forces::{GeneralizedForce, PointForce};
pub use geometry_path::{
    BodyVelocity, CurrentPoint, PathDefinition, PathWorkspace, PathWrap, PointOrigin,
};
pub use point::{ConstantLocation, LocationFunction, MovingCoordinate, PathPoint, SharedFunction};
pub use wrap::{Quadrant, WrapMethod, WrapObject, WrapOutcome, WrapResult, WrapSurface};
