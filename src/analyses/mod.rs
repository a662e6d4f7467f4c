//! OpenSim's AnalyzeTool with a coordinates file, for the analyses that are pure kinematics:
//! `MuscleAnalysis` (muscle-tendon lengths and moment arms) and `BodyKinematics` (body
//! mass-centre positions and orientations), written in OpenSim's own file layout so the two
//! can be diffed.
//!
//! ```no_run
//! use std::sync::Arc;
//! use handsim::analyses::{analyze, AnalyzeOptions, CoordinateMotion, MotionOptions};
//!
//! let osim = handsim::osim::read("model.osim", &Default::default())?.model;
//! let model = Arc::new(handsim::Model::build(&osim)?);
//! let motion = CoordinateMotion::read(&osim, "motion.mot".as_ref(), &MotionOptions::default())?;
//! let results = analyze(&osim, &model, &motion, &AnalyzeOptions::default())?;
//! results.write("results".as_ref(), 8)?; // OpenSim's default output precision
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The inverse analyses on the same motions — OpenSim's InverseDynamicsTool and its
//! StaticOptimization analysis — are reached through the facade
//! ([`crate::Simulator::inverse_dynamics`], [`crate::Simulator::static_optimization`]); their
//! options and results are re-exported here.
//!
//! Modules: `coordinate_motion` (columns → q, degrees, GCV-spline speeds), `lowpass`
//! (OpenSim's padding + IIR filter), `analyze_tool` (the per-frame loop), `opensim_tracking`
//! (AnalyzeTool's frame-to-frame assembly), `muscle_analysis`, `body_kinematics`,
//! `inverse_dynamics` (InverseDynamicsTool), `static_optimization` (StaticOptimization),
//! `reserve_actuators` (reserves from a force-set file). Results are [`handsim_storage::Table`]s, written in OpenSim's legacy
//! `Storage` text layout by [`handsim_storage::write_legacy`].

pub(crate) mod analyze_tool;
pub(crate) mod body_kinematics;
pub(crate) mod coordinate_motion;
mod error;
pub(crate) mod inverse_dynamics;
pub(crate) mod lowpass;
pub(crate) mod muscle_analysis;
pub(crate) mod opensim_tracking;
mod reserve_actuators;
pub(crate) mod static_optimization;

pub use analyze_tool::{analyze, AnalyzeOptions, AnalyzeResults, AssemblyMode};
pub use coordinate_motion::{CoordinateMotion, MissingColumns, MotionOptions, MotionReport};
pub use error::{AnalysisError, Result};
pub use inverse_dynamics::{InverseDynamicsOptions, InverseDynamicsResults};
pub use muscle_analysis::Selection;
pub use static_optimization::{
    InfeasibleFrame, MissingForce, ReserveActuator, StaticOptimizationOptions,
    StaticOptimizationResults,
};
