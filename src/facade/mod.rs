//! The front door: a model read and built once ([`Simulator`]), forward runs set up by name
//! ([`ForwardRun`] → [`Trajectory`]), postures with path lengths and moment arms
//! ([`Posture`]), AnalyzeTool analyses, and one error type ([`Error`]).
//!
//! | concept | module |
//! |---|---|
//! | the model handle (opening it: `simulator_open`; names: `simulator_names`) | [`simulator`] |
//! | a forward run and its controls (the model's own PrescribedControllers: `model_controllers`) | [`forward_run`] |
//! | its results (by name: `trajectory_values`; OpenSim's `.sto` writers: `trajectory_files`) | [`trajectory`] |
//! | a posture: path lengths, moment arms | [`posture`] |
//! | AnalyzeTool (MuscleAnalysis, BodyKinematics) | [`analysis`] |
//! | InverseDynamicsTool, StaticOptimization | [`inverse`] |
//! | setups as JSON, failure hints | [`setup_json`] |
//! | the error type | [`error`] |

pub mod analysis;
pub mod error;
pub mod forward_run;
pub mod inverse;
mod model_controllers;
pub mod posture;
pub mod setup_json;
pub mod simulator;
mod simulator_names;
mod simulator_open;
pub mod trajectory;
mod trajectory_files;
mod trajectory_values;

pub use error::{Error, Result, SimulationFailure};
pub use forward_run::{ForwardRun, InitialActivation, ReadyRun};
pub use posture::Posture;
pub use simulator::{shared_models_dir, OpenOptions, Simulator};
pub use trajectory::{MuscleOutput, Trajectory};
