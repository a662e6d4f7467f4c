//! handsim: an OpenSim-compatible simulator for musculoskeletal models of the hand and wrist.
//! It reads OpenSim `.osim` models unchanged, builds their multibody system through Simbody 3.7,
//! and computes what OpenSim 4.6 computes — kinematics, muscle paths and moment arms,
//! MuscleAnalysis, forward dynamics with Millard muscles — checked against OpenSim itself.
//!
//! # A forward run in ten lines
//!
//! A [`Simulator`] is a model read and built once (`Send + Sync`; clones are cheap and share it);
//! [`Simulator::forward`] sets up a run by name and [`ForwardRun::run`] gives a [`Trajectory`]
//! whose columns are read by name and written as OpenSim's `.sto` files. On ARMS (the same code
//! is `examples/forward_in_ten_lines.rs` and the README's example, which CI runs):
//!
//! ```no_run
#![doc = include_str!("../examples/forward_in_ten_lines.rs")]
//! ```
//!
//! Moment arms at a posture ([`Posture`]), AnalyzeTool's MuscleAnalysis and BodyKinematics
//! ([`Simulator::analyze`]) and parameter sweeps in threads go through the same handle; see
//! `examples/`. Every error is one [`Error`] with a located message; bad input never panics.
//!
//! # Crates and modules
//!
//! | where | what |
//! |---|---|
//! | [`facade`] (re-exported here) | the front door: [`Simulator`], [`ForwardRun`], [`Trajectory`], [`Posture`], [`Error`] |
//! | [`osim`] (`handsim-osim`) | the `.osim` reader: typed, validated model with located errors |
//! | [`functions`] (`handsim-functions`) | OpenSim's functions (splines, piecewise linear, ...) |
//! | [`muscle`] (`handsim-muscle`) | Millard2012EquilibriumMuscle, equal to OpenSim 4.6 |
//! | `handsim-path` | GeometryPath: path points, wrapping, lengths, speeds |
//! | `handsim-storage` | `.sto`/`.mot` tables, atomic writing |
//! | [`model`] | the simulator model ([`Model`], immutable) and per-use [`State`] |
//! | [`forces`] | the ForceSet: muscles, passive and coordinate forces, actuators, ligaments |
//! | [`dynamics`] | forward dynamics: runs, controls, setups, reaction loads, reports |
//! | [`analyses`] | AnalyzeTool: MuscleAnalysis, BodyKinematics, motions |
//! | [`task`] | task files run end to end: [`task::TaskRunner`], outputs, objective, `report.json` |
//! | [`grasp`] | penetration of contact surfaces at a posture; the initial grasp solver |
//! | [`simbody`] | the safe face of the Simbody shim (no FFI types escape it) |
#![warn(missing_docs)]

pub mod analyses;
pub mod dynamics;
pub mod facade;
pub mod forces;
pub mod grasp;
pub mod model;
pub mod simbody;
pub mod task;

pub use facade::{
    shared_models_dir, Error, ForwardRun, InitialActivation, MuscleOutput, OpenOptions, Posture,
    ReadyRun, Result, SimulationFailure, Simulator, Trajectory,
};
pub use model::{BuildError, Model, State, StateError};

pub use handsim_functions as functions;
pub use handsim_muscle as muscle;
pub use handsim_osim as osim;

/// The README's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

#[cfg(test)]
mod tests {
    #[test]
    fn simbody_links_and_reports_its_version() {
        let v = super::simbody::simbody_version();
        assert!(v.starts_with("3."), "unexpected Simbody version {v}");
    }
}
