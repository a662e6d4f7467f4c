//! The values of a task's free controls for one export (or one run): one value for all, or a
//! name → value table (the `controls.json` the CLI reads), checked against the task's free
//! controls.

use std::collections::BTreeMap;

use crate::apply::AppliedTask;
use crate::controls::ControlValue;
use crate::error::{ErrorKind, TaskError};
use crate::suggest::suggest;

/// How the free controls get their values.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlValues {
    /// Every free control at this value.
    All(f64),
    /// Control name → value; every free control must be named, and only free controls.
    Named(BTreeMap<String, f64>),
}

impl ControlValues {
    /// Parses a controls JSON text: an object of control name → number. `origin` names the
    /// text in errors (e.g. the file).
    ///
    /// # Errors
    /// [`ErrorKind::Syntax`] for text that is not such an object.
    pub fn from_json(text: &str, origin: &str) -> Result<ControlValues, TaskError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            TaskError::bare(
                ErrorKind::Syntax,
                format!("{origin}: not JSON ({e}); expected an object of control name → value"),
            )
        })?;
        let serde_json::Value::Object(map) = value else {
            return Err(TaskError::bare(
                ErrorKind::Syntax,
                format!("{origin}: expected a JSON object of control name → value"),
            ));
        };
        let mut out = BTreeMap::new();
        for (name, v) in map {
            let x = v.as_f64().ok_or_else(|| {
                TaskError::bare(
                    ErrorKind::Syntax,
                    format!("{origin}: control {name:?}: {v} is not a number"),
                )
            })?;
            out.insert(name, x);
        }
        Ok(ControlValues::Named(out))
    }

    /// The free controls' values in the task's parameter order (`[parameters] controls`).
    ///
    /// # Errors
    /// [`ErrorKind::UnknownName`] for a name that is no free control (a fixed control is named as
    /// such), [`ErrorKind::InvalidValue`] for a missing free control or a value that is not finite
    /// or outside `[lower, upper]`; each message lists the free controls.
    pub fn free_values(&self, task: &AppliedTask) -> Result<Vec<f64>, TaskError> {
        let free: Vec<&str> = task
            .parameters
            .controls
            .iter()
            .map(|&i| task.controls.controls[i].name.as_str())
            .collect();
        let listed = || format!("the free controls are: {}", free.join(", "));
        let values: Vec<f64> = match self {
            ControlValues::All(v) => vec![*v; free.len()],
            ControlValues::Named(map) => {
                for name in map.keys() {
                    if free.contains(&name.as_str()) {
                        continue;
                    }
                    let fixed = task.controls.index(name).is_some_and(|i| {
                        matches!(task.controls.controls[i].value, ControlValue::Fixed(_))
                    });
                    let why = if fixed {
                        " (it is fixed by the task's fix_controls)".to_string()
                    } else {
                        suggest(name, free.iter().copied())
                    };
                    return Err(TaskError::bare(
                        ErrorKind::UnknownName,
                        format!(
                            "controls: {name:?} is not a free control{why}; {}",
                            listed()
                        ),
                    ));
                }
                let missing: Vec<&str> = free
                    .iter()
                    .copied()
                    .filter(|n| !map.contains_key(*n))
                    .collect();
                if !missing.is_empty() {
                    return Err(TaskError::bare(
                        ErrorKind::InvalidValue,
                        format!(
                            "controls: no value for free control(s) {}; {}",
                            missing.join(", "),
                            listed()
                        ),
                    ));
                }
                free.iter().map(|n| map[*n]).collect()
            }
        };
        let (lo, hi) = (task.parameters.lower, task.parameters.upper);
        for (name, &v) in free.iter().zip(&values) {
            if !v.is_finite() || v < lo || v > hi {
                return Err(TaskError::bare(
                    ErrorKind::InvalidValue,
                    format!(
                        "controls: {name} = {v} is outside the task's bounds [{lo}, {hi}]; {}",
                        listed()
                    ),
                ));
            }
        }
        Ok(values)
    }
}
