//! OpenSim's `GeometryPath` computed from body poses and velocities: path points (fixed,
//! conditional, moving), wrap objects (cylinder, sphere, ellipsoid, torus), length, lengthening
//! speed and the forces a tension puts on the bodies. No XML, no Simbody: inputs are nalgebra
//! values.
#![warn(missing_docs)]

pub mod wrap;
