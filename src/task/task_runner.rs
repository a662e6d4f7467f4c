//! [`TaskRunner`]: a task file loaded, applied to its base model and built into a
//! [`Simulator`] once; each [`TaskRunner::run`] is one forward run at a vector of free control
//! values, from shared immutable data (`Send + Sync`, no model rebuild per evaluation), giving a
//! [`TaskResult`] with the task's outputs and objective.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use handsim_tasks::{
    apply_task, load_task, AppliedTask, ApplyOptions, ControlValue, OutputKind, Term,
};

use super::objective::{drift_coordinates, max_drift_deg, term_values, FAILED_RUN_OBJECTIVE};
use super::outputs::{evaluate, plan_outputs, OutputPlan};
use super::report::TaskResult;
use super::task_kinematics::SimulatorKinematics;
use crate::facade::{Error, InitialActivation, OpenOptions, Result, Simulator};

/// How [`TaskRunner::open`] applies and builds a task.
#[derive(Clone, Debug, Default)]
pub struct TaskOptions {
    /// Folder the task's generated meshes (skins, dynamometer) are written to.
    pub mesh_folder: PathBuf,
    /// How the edited model is built.
    pub open: OpenOptions,
}

impl TaskOptions {
    /// Default options writing meshes to `mesh_folder`.
    pub fn new(mesh_folder: impl Into<PathBuf>) -> TaskOptions {
        TaskOptions {
            mesh_folder: mesh_folder.into(),
            open: OpenOptions::default(),
        }
    }
}

/// Per-run settings beyond the task's `[simulation]`.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Final time (s) instead of the task's (e.g. a short check run).
    pub final_time: Option<f64>,
    /// Stop (as a failed run) after this many accepted steps.
    pub max_steps: Option<u64>,
    /// Stop (as a failed run) after this much wall time.
    pub max_wall_time: Option<Duration>,
}

/// A task ready to run at any control values, from any number of threads.
///
/// ```no_run
/// use handsim::task::{RunOptions, TaskOptions, TaskRunner};
/// let runner = TaskRunner::open("tasks/arms-grip.toml", &TaskOptions::new("out/meshes"))?;
/// let values = vec![0.5; runner.free_controls().len()];
/// let result = runner.run(&values, &RunOptions::default())?;
/// println!("{}: objective {}", result.status, result.objective);
/// # Ok::<(), handsim::Error>(())
/// ```
#[derive(Debug)]
pub struct TaskRunner {
    task_file: PathBuf,
    applied: AppliedTask,
    model_path: PathBuf,
    sim: Simulator,
    plans: Vec<OutputPlan>,
}

impl TaskRunner {
    /// Loads and applies `task_file` (the simulator answering its kinematic questions), builds
    /// the edited model once and resolves the outputs.
    pub fn open(task_file: impl AsRef<Path>, options: &TaskOptions) -> Result<TaskRunner> {
        let task_file = task_file.as_ref().to_path_buf();
        let task = load_task(&task_file)?;
        let kinematics = SimulatorKinematics {
            options: options.open.clone(),
        };
        let applied = apply_task(
            &task,
            &ApplyOptions {
                mesh_folder: options.mesh_folder.clone(),
                kinematics: Some(&kinematics),
            },
        )?;
        let label = format!("{} (task {})", task.model_path.display(), applied.name);
        let sim = Simulator::from_osim(applied.model.clone(), label, &options.open)?;
        let plans = plan_outputs(&sim, &applied)?;
        Ok(TaskRunner {
            task_file,
            model_path: task.model_path.clone(),
            applied,
            sim,
            plans,
        })
    }

    /// The applied task (edited model, controls, outputs, objective, edit report).
    pub fn applied(&self) -> &AppliedTask {
        &self.applied
    }
    /// The simulator of the edited model.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
    /// The task file.
    pub fn task_file(&self) -> &Path {
        &self.task_file
    }
    /// The base model file.
    pub fn model_path(&self) -> &Path {
        &self.model_path
    }

    /// Names of the free controls, in the order of the optimiser's vector.
    pub fn free_controls(&self) -> Vec<&str> {
        self.applied
            .parameters
            .controls
            .iter()
            .map(|&i| self.applied.controls.controls[i].name.as_str())
            .collect()
    }

    /// The fixed controls and their values.
    pub fn fixed_controls(&self) -> Vec<(&str, f64)> {
        self.applied
            .controls
            .controls
            .iter()
            .filter_map(|c| match c.value {
                ControlValue::Fixed(v) => Some((c.name.as_str(), v)),
                _ => None,
            })
            .collect()
    }

    /// The free-control vector from values by name: every free control must be given, and
    /// only those (an unknown or fixed name is an error listing the free controls).
    pub fn free_values(&self, by_name: &BTreeMap<String, f64>) -> Result<Vec<f64>> {
        let free = self.free_controls();
        let list = free.join(", ");
        for name in by_name.keys() {
            if !free.contains(&name.as_str()) {
                let why = if self.fixed_controls().iter().any(|(n, _)| n == name) {
                    "is fixed by the task"
                } else {
                    "is not a control of the task"
                };
                return Err(Error::Input(format!(
                    "control {name:?} {why}; the free controls are: {list}"
                )));
            }
        }
        let missing: Vec<&str> = free
            .iter()
            .copied()
            .filter(|n| !by_name.contains_key(*n))
            .collect();
        if !missing.is_empty() {
            return Err(Error::Input(format!(
                "no value for the free control(s) {}; the free controls are: {list}",
                missing.join(", ")
            )));
        }
        Ok(free.iter().map(|n| by_name[*n]).collect())
    }

    /// One forward run at the free controls `free_values` (in [`TaskRunner::free_controls`]
    /// order): every muscle driven at its control's constant value, starting at that
    /// activation when the task says so, integrated as `[simulation]` says, forces and
    /// reactions recorded; then the outputs and the objective. A failed integration is not an
    /// error: its result has `status` `failed: …` and [`FAILED_RUN_OBJECTIVE`].
    pub fn run(&self, free_values: &[f64], options: &RunOptions) -> Result<TaskResult> {
        let start = Instant::now();
        let free = self.free_controls();
        if free_values.len() != free.len() {
            return Err(Error::Input(format!(
                "{} control values given; the task has {} free controls ({})",
                free_values.len(),
                free.len(),
                free.join(", ")
            )));
        }
        if let Some(k) = free_values.iter().position(|v| !v.is_finite()) {
            return Err(Error::Input(format!(
                "control {:?}: value {} is not finite",
                free[k], free_values[k]
            )));
        }
        let a = &self.applied;
        let s = &a.simulation;
        let osim = self.sim.osim();
        let mut run = self
            .sim
            .forward()
            .description(&format!("task {}", a.name))
            .integrator(&s.integrator)
            .accuracy(s.accuracy)
            .initial_time(s.initial_time)
            .final_time(options.final_time.unwrap_or(s.final_time))
            .record_forces(true)
            .record_reactions(true);
        for (f, v) in a
            .controls
            .muscle_controls(&a.parameters.controls, free_values)
        {
            run = run.excitation(&osim.forces[f].name, v);
        }
        if a.controls.default_activation_from_controls {
            run = run.initial_activation(InitialActivation::Excitation);
        }
        if let Some(n) = options.max_steps {
            run = run.max_steps(n);
        }
        if let Some(t) = options.max_wall_time {
            run = run.max_wall_time(t);
        }
        let (trajectory, failure) = match run.run() {
            Ok(t) => (t, None),
            Err(Error::Simulation(f)) => {
                let message = f.to_string();
                (f.partial, Some(message))
            }
            Err(e) => return Err(e),
        };
        // A partial trajectory has no reaction loads: its outputs are left empty.
        let outputs = match (&failure, evaluate(&self.sim, a, &self.plans, &trajectory)) {
            (_, Ok(o)) => o,
            (None, Err(e)) => return Err(e),
            (Some(_), Err(_)) => Vec::new(),
        };
        let times = trajectory.times();
        let coordinate = |c: usize| {
            let name = &osim.coordinates.get(c)?.name;
            trajectory.coordinate(name).ok()
        };
        let terms = term_values(&a.objective, &times, &outputs, &coordinate);
        let sum: f64 = terms.iter().sum();
        let (status, objective) = match failure {
            Some(m) => (format!("failed: {m}"), FAILED_RUN_OBJECTIVE),
            None if !sum.is_finite() => (
                format!("failed: objective is {sum} (a term is not finite: {terms:?})"),
                FAILED_RUN_OBJECTIVE,
            ),
            None => ("complete".to_string(), sum),
        };
        let mut drift = drift_coordinates(&a.objective);
        if drift.is_empty() {
            drift = ["flexion", "deviation"]
                .iter()
                .filter_map(|n| osim.coordinate_index(n))
                .map(|c| (c, osim.coordinates[c].default_value))
                .collect();
        }
        let wrist_drift_deg = drift
            .iter()
            .map(|&(c, q0)| {
                let v = coordinate(c).unwrap_or_default();
                (osim.coordinates[c].name.clone(), max_drift_deg(&v, q0))
            })
            .collect();
        let controls = a
            .controls
            .controls
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                let v = match c.value {
                    ControlValue::Fixed(v) => v,
                    ControlValue::Free => {
                        free_values[a.parameters.controls.iter().position(|&k| k == i)?]
                    }
                    ControlValue::Unassigned => return None,
                };
                Some((c.name.clone(), v))
            })
            .collect();
        Ok(TaskResult {
            grip_weld: self.grip_weld(),
            task: a.name.clone(),
            task_file: self.task_file.clone(),
            model: self.model_path.clone(),
            status,
            objective,
            terms,
            times,
            outputs,
            wrist_drift_deg,
            controls,
            wall_time_s: start.elapsed().as_secs_f64(),
            trajectory,
        })
    }
}

impl TaskRunner {
    /// `(output, component)` of the weld grip definition (see [`TaskResult::grip_weld`]).
    fn grip_weld(&self) -> Option<(String, String)> {
        let outs = &self.applied.outputs;
        let is_weld = |k: usize| {
            outs.get(k)
                .is_some_and(|o| matches!(o.kind, OutputKind::WeldReaction { .. }))
        };
        let named = self.applied.objective.iter().find_map(|t| match t {
            Term::Mean { output, .. } if is_weld(output.output) => {
                Some((output.output, output.component))
            }
            _ => None,
        });
        let (o, c) = named.or_else(|| (0..outs.len()).find(|&k| is_weld(k)).map(|k| (k, 0)))?;
        let comp = outs[o].components.get(c)?;
        Some((outs[o].name.clone(), comp.0.clone()))
    }
}

#[cfg(test)]
mod tests {
    fn send_sync<T: Send + Sync>() {}

    #[test]
    fn task_runner_is_send_sync() {
        send_sync::<super::TaskRunner>();
    }
}
