//! [`TaskResult`]: one run of a task — status, objective and its terms, outputs at every row,
//! wrist drift, the controls used, the trajectory — and its `report.json` (schema
//! `handsim.task/1`).

use std::path::PathBuf;

use serde_json::json;

use super::objective::time_mean;
use super::outputs::OutputSeries;
use crate::facade::Trajectory;

/// The schema tag of `report.json`.
pub const REPORT_SCHEMA: &str = "handsim.task/1";

/// One run of a task.
#[derive(Clone, Debug)]
pub struct TaskResult {
    /// Task name.
    pub task: String,
    /// The task file.
    pub task_file: PathBuf,
    /// The base model file.
    pub model: PathBuf,
    /// `complete`, or `failed: <why, at which time>`.
    pub status: String,
    /// The objective the optimiser minimises (sum of `terms`;
    /// [`super::FAILED_RUN_OBJECTIVE`] for a failed run).
    pub objective: f64,
    /// Each objective term's value, in the task's order.
    pub terms: Vec<f64>,
    /// The recorded times (s).
    pub times: Vec<f64>,
    /// The outputs at every recorded time (empty for a failed run).
    pub outputs: Vec<OutputSeries>,
    /// max |q − q0| (degrees) of the coordinates the posture terms name (else `flexion` and
    /// `deviation`), by name.
    pub wrist_drift_deg: Vec<(String, f64)>,
    /// The weld grip definition: `(output, column)` of the component the objective's first
    /// `mean` term on a `weld_reaction` output names, else that output's first component.
    pub grip_weld: Option<(String, String)>,
    /// Every control (free and fixed) and the value it had.
    pub controls: Vec<(String, f64)>,
    /// Wall time of the whole run, outputs included (s).
    pub wall_time_s: f64,
    /// The forward run (partial if it failed).
    pub trajectory: Trajectory,
}

impl TaskResult {
    /// Whether the run reached its final time.
    pub fn is_complete(&self) -> bool {
        self.status == "complete"
    }

    /// The output named `name`.
    pub fn output(&self, name: &str) -> Option<&OutputSeries> {
        self.outputs.iter().find(|o| o.name == name)
    }

    /// Time average of column `column` of output `output` (N), if both exist.
    pub fn mean(&self, output: &str, column: &str) -> Option<f64> {
        let c = self.output(output)?.column(column)?;
        Some(time_mean(&self.times, c))
    }

    /// Mean grip force (N) by the two definitions: the weld component
    /// ([`TaskResult::grip_weld`]), and the first `contact_normal` output's total.
    pub fn grip_force_mean(&self) -> (Option<f64>, Option<f64>) {
        let weld = self.grip_weld.as_ref().and_then(|(o, c)| self.mean(o, c));
        let contact = self
            .outputs
            .iter()
            .find(|o| o.kind == "contact_normal")
            .and_then(|o| o.columns.first())
            .map(|c| time_mean(&self.times, &c.1));
        (weld, contact)
    }

    /// Each group's share of the first `contact_normal` output's mean total (percent).
    pub fn digit_share_percent(&self) -> Vec<(String, f64)> {
        let Some(o) = self.outputs.iter().find(|o| o.kind == "contact_normal") else {
            return Vec::new();
        };
        let total = o
            .columns
            .first()
            .map_or(f64::NAN, |c| time_mean(&self.times, &c.1));
        o.groups
            .iter()
            .filter_map(|g| o.column(g).map(|c| (g.clone(), c)))
            .map(|(g, c)| (g, 100.0 * time_mean(&self.times, c) / total))
            .collect()
    }

    /// `report.json`, schema `handsim.task/1`.
    pub fn report_json(&self) -> serde_json::Value {
        let (weld, contact) = self.grip_force_mean();
        let shares: serde_json::Map<String, serde_json::Value> = self
            .digit_share_percent()
            .into_iter()
            .map(|(k, v)| (k, finite(v)))
            .collect();
        let drift: serde_json::Map<String, serde_json::Value> = self
            .wrist_drift_deg
            .iter()
            .map(|(k, v)| (k.clone(), finite(*v)))
            .collect();
        let controls: serde_json::Map<String, serde_json::Value> = self
            .controls
            .iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect();
        let means: serde_json::Map<String, serde_json::Value> = self
            .outputs
            .iter()
            .flat_map(|o| {
                o.columns.iter().map(move |c| {
                    (
                        format!("{}.{}", o.name, c.0),
                        finite(time_mean(&self.times, &c.1)),
                    )
                })
            })
            .collect();
        let stats = self.trajectory.stats();
        json!({
            "schema": REPORT_SCHEMA,
            "task": self.task,
            "task_file": self.task_file.display().to_string(),
            "model": self.model.display().to_string(),
            "status": self.status,
            "objective": finite(self.objective),
            "objective_terms": self.terms.iter().map(|t| finite(*t)).collect::<Vec<_>>(),
            "grip_force_mean_N": { "weld": weld.map(finite), "contact": contact.map(finite) },
            "digit_share_percent": shares,
            "wrist_drift_deg": drift,
            "output_means": means,
            "controls": controls,
            "simulated_time_s": stats.simulated_time - self.trajectory.setup().initial_time,
            "wall_time_s": self.wall_time_s,
            "integration_wall_time_s": stats.wall_time,
            "steps": stats.steps,
            "rows": self.times.len(),
        })
    }
}

/// A number, or `null` if it is not finite (JSON has no NaN).
fn finite(v: f64) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}
