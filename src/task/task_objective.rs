//! [`TaskObjective`]: a task as the objective of an optimisation study (`handsim study`): the
//! parameters are the task's free controls with its `[parameters]` bounds, an evaluation is one
//! [`TaskRunner::run`], and its metrics are the task's forces, digit shares and wrist drift.
//!
//! Metrics of an evaluation (only finite values are given: a failed run has no forces):
//!
//! | metric | value |
//! |---|---|
//! | `force_N` | the force the objective maximises: the time mean of the first `mean` term's output, signed so that the optimiser's direction is positive (grip: the weld definition, the authors') |
//! | `force_contact_N` | the first `contact_normal` output's mean total (grip: the paper's definition) |
//! | `<output>_force_N.<component>` | every component of every `weld_reaction` and `constraint_force` output, mean, signed as reported (pinch: `pinch_force_N.palmar`, …) |
//! | `digit_share_percent.<group>` | each group's share of the first contact output (grip: index, middle, ring, little) |
//! | `wrist_drift_deg.<coordinate>` | max \|q − q0\| (degrees) of the posture coordinates (grip: flexion, deviation) |
//! | `status_failed` | 1 when the run failed (penalty objective), else 0 |
//!
//! The report is the run's `report.json` without its wall times: an evaluation must be a function
//! of the controls alone, so that a resumed or sharded study equals an uninterrupted one.

use std::collections::BTreeMap;

use handsim_optim::{AnnealingSettings, CmaesSettings};
use handsim_study::{Evaluation, OptimizerChoice, StudyObjective, TaskId};
use handsim_tasks::{load_task, Optimizer, OptimizerPlan, Term};

use super::objective::{time_mean, FAILED_RUN_OBJECTIVE};
use super::report::TaskResult;
use super::sha256::Sha256;
use super::task_runner::{RunOptions, TaskRunner};
use crate::facade::{Error, Result};

/// The report keys dropped from a study's evaluations (they vary from run to run).
const WALL_TIME_KEYS: [&str; 2] = ["wall_time_s", "integration_wall_time_s"];

/// A task ready to be optimised by `handsim_study::run_study`; `Sync`, evaluated from many
/// threads at once.
///
/// ```no_run
/// use handsim::task::{TaskObjective, TaskOptions, TaskRunner};
/// let runner = TaskRunner::open("tasks/arms-grip.toml", &TaskOptions::new("out/meshes"))?;
/// let objective = TaskObjective::new(runner)?;
/// println!("task {} hash {}", objective.task_id().name, objective.task_id().hash);
/// # Ok::<(), handsim::Error>(())
/// ```
#[derive(Debug)]
pub struct TaskObjective {
    runner: TaskRunner,
    id: TaskId,
    names: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl TaskObjective {
    /// The study objective of an opened task. Reads the task files (the extended ones too) and
    /// the base model again for the task's hash ([`TaskObjective::task_hash`]).
    pub fn new(runner: TaskRunner) -> Result<TaskObjective> {
        let task = load_task(runner.task_file())?;
        let texts: Vec<&str> = task.files.iter().map(|f| f.text.as_str()).collect();
        let model = std::fs::read(&task.model_path).map_err(|e| {
            Error::Input(format!(
                "{}: cannot read the task's model for its hash: {e}",
                task.model_path.display()
            ))
        })?;
        let id = TaskId {
            name: runner.applied().name.clone(),
            hash: TaskObjective::task_hash(&texts, &model),
        };
        let names: Vec<String> = runner
            .free_controls()
            .into_iter()
            .map(str::to_string)
            .collect();
        let p = &runner.applied().parameters;
        let (lower, upper) = (vec![p.lower; names.len()], vec![p.upper; names.len()]);
        Ok(TaskObjective {
            runner,
            id,
            names,
            lower,
            upper,
        })
    }

    /// The hash that identifies a task in `study.json`: SHA-256, as 64 hex digits, of every task
    /// file's text (the extended files first, as loaded) and then the base model file's bytes, each
    /// framed as `<tag>\n<length in bytes>\n<content>` with tag `task` or `model`, so that moving
    /// bytes from one file to the next changes the hash. Generated meshes are not hashed: the task
    /// files define them.
    pub fn task_hash(task_texts: &[&str], model: &[u8]) -> String {
        let mut h = Sha256::new();
        let mut frame = |tag: &str, bytes: &[u8]| {
            h.update(format!("{tag}\n{}\n", bytes.len()).as_bytes());
            h.update(bytes);
        };
        for t in task_texts {
            frame("task", t.as_bytes());
        }
        frame("model", model);
        h.hex()
    }

    /// The task's runner.
    pub fn runner(&self) -> &TaskRunner {
        &self.runner
    }

    /// The task's name and hash.
    pub fn task_id(&self) -> &TaskId {
        &self.id
    }

    /// The task's `[optimizer]`, if it has one.
    pub fn optimizer_plan(&self) -> Option<&OptimizerPlan> {
        self.runner.applied().optimizer.as_ref()
    }

    /// The optimiser of a study of this task: `requested` (`sa` or `cmaes`), else the task's
    /// `[optimizer]` method, else simulated annealing. The task's settings are used when its
    /// method is the one chosen; otherwise that optimiser's defaults (McFarland et al. 2023's
    /// for simulated annealing, Hansen's for CMA-ES).
    pub fn optimizer(&self, requested: Option<&str>) -> Result<OptimizerChoice> {
        let task = self.optimizer_plan().map(|p| &p.method);
        Ok(match (requested, task) {
            (None | Some("sa"), Some(Optimizer::SimulatedAnnealing(s))) => {
                OptimizerChoice::Sa(s.clone())
            }
            (None | Some("cmaes"), Some(Optimizer::Cmaes(s))) => OptimizerChoice::Cmaes(s.clone()),
            (None | Some("sa"), _) => OptimizerChoice::Sa(AnnealingSettings::mcfarland2023()),
            (Some("cmaes"), _) => OptimizerChoice::Cmaes(CmaesSettings::default()),
            (Some(other), _) => {
                return Err(Error::Input(format!(
                    "optimizer {other:?}: expected sa or cmaes"
                )))
            }
        })
    }

    /// The task's `[optimizer] runs` (1 without an `[optimizer]`).
    pub fn default_runs(&self) -> u64 {
        self.optimizer_plan().map_or(1, |p| u64::from(p.runs))
    }

    /// The task's `[optimizer] seed` (1 without an `[optimizer]`).
    pub fn default_seed(&self) -> u64 {
        self.optimizer_plan().map_or(1, |p| p.seed)
    }

    /// The metrics of one run (see the module documentation), finite values only.
    pub fn metrics(&self, result: &TaskResult) -> BTreeMap<String, f64> {
        let mut m = BTreeMap::new();
        let mut put = |name: String, v: f64| {
            if v.is_finite() {
                m.insert(name, v);
            }
        };
        if let Some(f) = main_force(&self.runner.applied().objective, result) {
            put("force_N".into(), f);
        }
        if let (_, Some(c)) = result.grip_force_mean() {
            put("force_contact_N".into(), c);
        }
        for o in &result.outputs {
            if o.kind == "weld_reaction" || o.kind == "constraint_force" {
                for (c, v) in &o.columns {
                    put(
                        format!("{}_force_N.{c}", o.name),
                        time_mean(&result.times, v),
                    );
                }
            }
        }
        for (g, p) in result.digit_share_percent() {
            put(format!("digit_share_percent.{g}"), p);
        }
        for (c, d) in &result.wrist_drift_deg {
            put(format!("wrist_drift_deg.{c}"), *d);
        }
        put(
            "status_failed".into(),
            if result.is_complete() { 0.0 } else { 1.0 },
        );
        m
    }
}

/// The force the objective maximises: the mean of the first `mean` term's output component,
/// negated when its weight is positive (a minimised positive-weight mean is a force that reads
/// negative, as the pinch's palmar push does).
fn main_force(terms: &[Term], result: &TaskResult) -> Option<f64> {
    terms.iter().find_map(|t| match t {
        Term::Mean { output, weight } => {
            let series = result.outputs.get(output.output)?;
            let values = &series.columns.get(output.component)?.1;
            let mean = time_mean(&result.times, values);
            Some(if *weight > 0.0 { -mean } else { mean })
        }
        _ => None,
    })
}

impl StudyObjective for TaskObjective {
    type Error = Error;

    fn task(&self) -> TaskId {
        self.id.clone()
    }

    fn parameter_names(&self) -> &[String] {
        &self.names
    }

    fn bounds(&self) -> (&[f64], &[f64]) {
        (&self.lower, &self.upper)
    }

    /// One run of the task at `x`. A run that fails — integration error, non-finite objective,
    /// or an error evaluating its outputs — is a finite penalty ([`FAILED_RUN_OBJECTIVE`]) with
    /// `status_failed` 1, not an error: the optimiser moves away from it and the study goes on.
    /// Only a wrong control vector (length, non-finite value) is an error.
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation> {
        let result = match self.runner.run(x, &RunOptions::default()) {
            Ok(r) => r,
            Err(e @ Error::Input(_)) => return Err(e),
            Err(e) => {
                let mut report = serde_json::Map::new();
                report.insert("task".into(), self.id.name.clone().into());
                report.insert("status".into(), format!("failed: {e}").into());
                report.insert("objective".into(), FAILED_RUN_OBJECTIVE.into());
                return Ok(Evaluation {
                    objective: FAILED_RUN_OBJECTIVE,
                    metrics: BTreeMap::from([("status_failed".to_string(), 1.0)]),
                    report: report.into(),
                });
            }
        };
        let mut report = result.report_json();
        if let Some(r) = report.as_object_mut() {
            for k in WALL_TIME_KEYS {
                r.remove(k);
            }
        }
        Ok(Evaluation {
            objective: result.objective,
            metrics: self.metrics(&result),
            report,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::TaskObjective;

    #[test]
    fn task_hash_frames_each_file() {
        let task_hash = TaskObjective::task_hash;
        let a = task_hash(&["ab", "c"], b"model");
        assert_eq!(a.len(), 64);
        assert_ne!(a, task_hash(&["a", "bc"], b"model"));
        assert_ne!(a, task_hash(&["ab", "c"], b"model2"));
        assert_eq!(a, task_hash(&["ab", "c"], b"model"));
    }
}
