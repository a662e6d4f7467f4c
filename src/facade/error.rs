//! [`Error`]: the one error type of the facade. Every variant says where the problem is (file,
//! line and element for a model file; the model and the name for an unknown coordinate or
//! muscle; the time and the likely culprit for a failed run) and wraps the error of the crate
//! that found it, so `source()` reaches the original.

use std::path::PathBuf;

use super::trajectory::Trajectory;

/// Everything that can go wrong behind the facade. `Display` gives the located message;
/// nothing behind the facade panics on bad input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The `.osim` file could not be read or is invalid (`file:line:col: element: message`).
    #[error(transparent)]
    Read(#[from] handsim_osim::OsimError),
    /// The model was read but its multibody system could not be built.
    #[error("{model}: cannot build the model: {source}")]
    Build {
        /// The model file (or label).
        model: String,
        /// The element at fault.
        source: crate::model::BuildError,
    },
    /// The model's forces cannot be simulated (unsupported or invalid force elements).
    #[error("{model}: {message}")]
    Forces {
        /// The model file (or label).
        model: String,
        /// What is wrong, naming each force concerned.
        message: String,
    },
    /// A name given by the caller (coordinate, muscle, actuator, output) is not in the model.
    #[error("{model}: no {what} named {name:?}; known: {known}")]
    UnknownName {
        /// `coordinate`, `muscle`, `actuator`, `joint`, `constraint`, `output`, ...
        what: &'static str,
        /// The name as given.
        name: String,
        /// The model file (or label).
        model: String,
        /// The names that exist (shortened if long).
        known: String,
    },
    /// A forward setup (file or builder) is invalid or does not fit its model.
    #[error(transparent)]
    Setup(#[from] crate::dynamics::SetupError),
    /// An input file (controls, motion) or value given to the facade is unusable; the message
    /// names the file or option.
    #[error("{0}")]
    Input(String),
    /// Posing the model failed (assembly, path evaluation, moment arm).
    #[error("{model}: {source}")]
    State {
        /// The model file (or label).
        model: String,
        /// What failed.
        source: crate::model::StateError,
    },
    /// An analysis (AnalyzeTool, MuscleAnalysis, BodyKinematics) failed.
    #[error(transparent)]
    Analysis(#[from] crate::analyses::AnalysisError),
    /// A forward run failed; the trajectory up to the last good step is kept.
    #[error(transparent)]
    Simulation(Box<SimulationFailure>),
    /// A task file could not be loaded or applied (located: `file:line:column: key: message`).
    #[error(transparent)]
    Task(#[from] handsim_tasks::TaskError),
    /// Writing an output file failed.
    #[error("writing {}: {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

impl Error {
    /// The trajectory a failed forward run reached before failing (`None` for other errors).
    pub fn partial(&self) -> Option<&Trajectory> {
        match self {
            Error::Simulation(f) => Some(&f.partial),
            _ => None,
        }
    }
}

/// A forward run that failed: when, why, the likely culprit and the trajectory up to the last
/// good step (marked partial; its writers say so in the files they write).
#[derive(Debug, thiserror::Error)]
#[error("forward simulation failed at t = {time} s: {message}")]
pub struct SimulationFailure {
    /// Simulated time reached (s).
    pub time: f64,
    /// What failed, with the likely culprit and hints (e.g. a prescribed-motion kink).
    pub message: String,
    /// The state that blew up or the likely cause, if one stands out.
    pub culprit: Option<String>,
    /// The trajectory up to the last good step.
    pub partial: Trajectory,
}

/// Result alias of the facade.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Up to `max` names for an error message, then "... (N more)".
pub(crate) fn known_names<'a>(names: impl Iterator<Item = &'a str>, max: usize) -> String {
    let all: Vec<&str> = names.collect();
    let mut s = all.iter().take(max).copied().collect::<Vec<_>>().join(", ");
    if all.len() > max {
        s.push_str(&format!(", ... ({} more)", all.len() - max));
    }
    if s.is_empty() {
        s.push_str("(none)");
    }
    s
}
