//! OpenSim `ControlSet` XML controls files (`<ControlSet>` of `ControlLinear`, as CMC writes them
//! and ForwardTool's `controls_file` reads them), as a [`ControlSource`].
//!
//! A `ControlLinear` named `<actuator>.excitation` (or `<actuator>`) drives that actuator. Its
//! value at time t, as OpenSim's `ControlLinear::getControlValue` (checked against OpenSim 4.6 in
//! `tests/control_set_opensim.rs`):
//! * `use_steps` false: linear between nodes; outside the nodes linear extrapolation of the end
//!   segment when `extrapolate`, else the end value;
//! * `use_steps` true: a step function that takes the value of the *next* node (t in
//!   (tᵢ₋₁, tᵢ] → vᵢ), held at the end values outside the nodes.

use std::path::Path;

use handsim_osim::xml::{parse, Element};

use super::controls::ControlSource;
use crate::forces::ForceSet;

/// One `ControlLinear` curve.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlLinearCurve {
    /// Node times (s), strictly increasing.
    pub times: Vec<f64>,
    /// Node values.
    pub values: Vec<f64>,
    /// `use_steps`.
    pub use_steps: bool,
    /// `extrapolate`.
    pub extrapolate: bool,
}

impl ControlLinearCurve {
    /// The control value at time `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        let (x, y) = (&self.times, &self.values);
        let n = x.len();
        if n == 1 {
            return y[0];
        }
        if self.use_steps {
            if t <= x[0] {
                return y[0];
            }
            // First node at or after t.
            let k = x.partition_point(|&xi| xi < t);
            return y[k.min(n - 1)];
        }
        let seg = if t < x[0] {
            if !self.extrapolate {
                return y[0];
            }
            0
        } else if t > x[n - 1] {
            if !self.extrapolate {
                return y[n - 1];
            }
            n - 2
        } else {
            x.partition_point(|&xi| xi <= t).clamp(1, n - 1) - 1
        };
        let (x0, x1, y0, y1) = (x[seg], x[seg + 1], y[seg], y[seg + 1]);
        y0 + (y1 - y0) / (x1 - x0) * (t - x0)
    }
}

/// Controls from a ControlSet file: (actuator slot, curve) pairs. Controls naming no actuator of
/// the force set are an error (listed), as are malformed nodes.
#[derive(Clone, Debug)]
pub struct ControlSetControls {
    columns: Vec<(usize, ControlLinearCurve)>,
}

fn bool_child(e: &Element, tag: &str, default: bool) -> Result<bool, String> {
    match e.child_text(tag).map(str::trim) {
        None => Ok(default),
        Some("true") => Ok(true),
        Some("false") => Ok(false),
        Some(other) => Err(format!(
            "{}: <{tag}> must be true or false, not {other:?}",
            e.pos
        )),
    }
}

fn number_child(e: &Element, tag: &str) -> Result<f64, String> {
    let text = e
        .child_text(tag)
        .ok_or_else(|| format!("{}: <{}> has no <{tag}>", e.pos, e.name))?;
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{}: <{tag}> {text:?} is not a finite number", e.pos))
}

impl ControlSetControls {
    /// Reads `file` and matches its controls to the actuators of `forces`.
    pub fn from_file(file: &Path, forces: &ForceSet) -> Result<ControlSetControls, String> {
        let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        ControlSetControls::from_xml(&bytes, file, forces)
    }

    /// Parses ControlSet XML (`file` names it in errors).
    pub fn from_xml(
        bytes: &[u8],
        file: &Path,
        forces: &ForceSet,
    ) -> Result<ControlSetControls, String> {
        let label = file.display().to_string();
        let doc = parse(bytes, file).map_err(|e| e.to_string())?;
        let set = if doc.root.name == "ControlSet" {
            &doc.root
        } else {
            doc.root.child("ControlSet").ok_or_else(|| {
                format!("{label}: no <ControlSet> (an OpenSim controls .xml file is expected)")
            })?
        };
        let objects = set
            .child("objects")
            .ok_or_else(|| format!("{label}:{}: <ControlSet> has no <objects>", set.pos))?;
        let mut columns = Vec::new();
        let mut unknown = Vec::new();
        for c in &objects.children {
            if c.name != "ControlLinear" {
                return Err(format!(
                    "{label}:{}: <{}> is not supported in a ControlSet (supported: ControlLinear)",
                    c.pos, c.name
                ));
            }
            let name = c.name_attr();
            let actuator = name.strip_suffix(".excitation").unwrap_or(name);
            let Some(slot) = forces.control_index(actuator) else {
                unknown.push(format!("{name:?} (line {})", c.pos.line));
                continue;
            };
            let located = |m: String| format!("{label}:{m}");
            let use_steps = bool_child(c, "use_steps", false).map_err(located)?;
            let extrapolate = bool_child(c, "extrapolate", true).map_err(located)?;
            let nodes = c
                .child("x_nodes")
                .ok_or_else(|| format!("{label}:{}: control {name:?} has no <x_nodes>", c.pos))?;
            let (mut times, mut values) = (vec![], vec![]);
            for n in nodes.children_named("ControlLinearNode") {
                times.push(number_child(n, "t").map_err(located)?);
                values.push(number_child(n, "value").map_err(located)?);
            }
            if times.is_empty() {
                return Err(format!(
                    "{label}:{}: control {name:?} has no nodes",
                    nodes.pos
                ));
            }
            if times.windows(2).any(|w| w[1] <= w[0]) {
                return Err(format!(
                    "{label}:{}: control {name:?}: node times must increase strictly",
                    nodes.pos
                ));
            }
            columns.push((
                slot,
                ControlLinearCurve {
                    times,
                    values,
                    use_steps,
                    extrapolate,
                },
            ));
        }
        if !unknown.is_empty() {
            return Err(format!(
                "{label}: controls naming no actuator of the model: {}",
                unknown.join(", ")
            ));
        }
        Ok(ControlSetControls { columns })
    }

    /// The curves with their actuator slots.
    pub fn columns(&self) -> &[(usize, ControlLinearCurve)] {
        &self.columns
    }
}

impl ControlSource for ControlSetControls {
    fn controls(&self, t: f64, out: &mut [f64]) {
        for (slot, c) in &self.columns {
            if let Some(o) = out.get_mut(*slot) {
                *o += c.value(t);
            }
        }
    }
}
