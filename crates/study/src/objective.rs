//! What a study optimises: a bounded objective over named parameters that also reports metrics.
//!
//! The study engine knows nothing of hands: task files (grip, pinch) implement
//! [`StudyObjective`] as the `handsim` crate's `task::TaskObjective`. An evaluation returns the value to minimise, named scalar
//! metrics (for the summary statistics and `runs.csv`) and a free-form report (the best run's
//! report becomes `summary.json`'s `best`).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Identifies the task a study optimises, so that a resumed study can refuse another task.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaskId {
    /// Human-readable name, e.g. `grip`.
    pub name: String,
    /// A hash of everything that defines the task (model, task file), e.g. hex SHA-256.
    pub hash: String,
}

/// The result of one objective evaluation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The value the optimiser minimises (finite).
    pub objective: f64,
    /// Named scalar results, e.g. `force_N`, `digit_share_percent.index`,
    /// `wrist_drift_deg.flexion` (finite). A dot nests the name in `summary.json`.
    pub metrics: BTreeMap<String, f64>,
    /// The per-evaluation report (what `report.json` of a single simulation holds).
    pub report: serde_json::Value,
}

/// A bounded objective over named parameters. `Sync`: runs evaluate it from many threads at once.
pub trait StudyObjective: Sync {
    /// The objective's error.
    type Error: std::error::Error + Send + Sync + 'static;

    /// The task this objective stands for (recorded in `study.json`).
    fn task(&self) -> TaskId;

    /// One name per parameter, e.g. muscle names when the parameters are activations.
    fn parameter_names(&self) -> &[String];

    /// Lower and upper bounds, one finite pair per parameter (random starts are uniform in them).
    fn bounds(&self) -> (&[f64], &[f64]);

    /// Evaluate the point `x` (one entry per parameter, inside the bounds). Must be a function
    /// of `x` alone: resume and thread-count independence rely on it.
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Self::Error>;
}
