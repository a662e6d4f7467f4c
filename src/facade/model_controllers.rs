//! The model's own controllers in a forward run: each enabled `PrescribedController` of the
//! `.osim` file adds `ControlFunctions[i](t)` to the control of its i-th actuator, as OpenSim's
//! controllers add to the model's controls (so an exported task — its controls written as a
//! `PrescribedController` — runs with the same controls in handsim as in OpenSim's ForwardTool).

use handsim_functions::Function;
use handsim_osim::{ControllerKind, Model as OsimModel};

use super::error::{Error, Result};
use crate::forces::ForceSet;

/// The control functions of the model's enabled controllers, by actuator slot.
pub(super) struct ModelControls {
    /// `(slot, function of time)`.
    pub(super) functions: Vec<(usize, Function)>,
}

impl ModelControls {
    /// The enabled `PrescribedController`s of `osim`, resolved to the slots of `forces`.
    ///
    /// # Errors
    /// [`Error::Input`] naming the controller for one reading its controls from a
    /// `controls_file` (not supported here; give the file to the run instead), for an actuator
    /// the force set has no control slot for, or for a function count unequal to the
    /// actuator count.
    pub(super) fn new(osim: &OsimModel, forces: &ForceSet) -> Result<ModelControls> {
        let mut functions = Vec::new();
        for c in osim.controllers.iter().filter(|c| c.enabled) {
            let ControllerKind::Prescribed {
                functions: fs,
                controls_file,
                ..
            } = &c.kind;
            if let Some(file) = controls_file {
                return Err(Error::Input(format!(
                    "PrescribedController {:?}: its controls_file {file:?} is not supported in \
                     forward runs (pass the file to the run's controls_file instead)",
                    c.name
                )));
            }
            if fs.len() != c.actuators.len() {
                return Err(Error::Input(format!(
                    "PrescribedController {:?}: {} control functions for {} actuators",
                    c.name,
                    fs.len(),
                    c.actuators.len()
                )));
            }
            for (&force, f) in c.actuators.iter().zip(fs) {
                let slot = forces
                    .actuators()
                    .iter()
                    .position(|a| a.force == force)
                    .ok_or_else(|| {
                        Error::Input(format!(
                            "PrescribedController {:?}: force {:?} is not an actuator of the \
                             force set",
                            c.name,
                            osim.forces.get(force).map_or("?", |f| f.name.as_str())
                        ))
                    })?;
                functions.push((slot, f.clone()));
            }
        }
        Ok(ModelControls { functions })
    }

    /// Adds the controls at time `t` to `out` (slot order).
    pub(super) fn add(&self, t: f64, out: &mut [f64]) {
        for (k, f) in &self.functions {
            if let Some(o) = out.get_mut(*k) {
                *o += f.value1(t);
            }
        }
    }
}
