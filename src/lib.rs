//! handsim: an OpenSim-compatible simulator for musculoskeletal models of the hand and wrist.
//!
//! The `.osim` reader lives in [`handsim_osim`], OpenSim's functions in [`handsim_functions`];
//! this crate builds the multibody system through Simbody and runs simulations.
#![warn(missing_docs)]

pub mod analyses;
pub mod dynamics;
pub mod forces;
pub mod model;
pub mod simbody;

pub use model::{BuildError, Model, State, StateError};

pub use handsim_functions as functions;
pub use handsim_muscle as muscle;
pub use handsim_osim as osim;

#[cfg(test)]
mod tests {
    #[test]
    fn simbody_links_and_reports_its_version() {
        let v = super::simbody::simbody_version();
        assert!(v.starts_with("3."), "unexpected Simbody version {v}");
    }
}
