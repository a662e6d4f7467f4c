//! The task's controls as an OpenSim `PrescribedController`: one `Constant` function per
//! controlled muscle, actuators in ForceSet order (OpenSim 4.6 pairs `ControlFunctions[i]` with
//! the i-th connectee of `socket_actuators`, so the two lists are written in one order).

use handsim_functions::Function;
use handsim_osim::{Controller, ControllerKind, Model};

use crate::error::{ErrorKind, TaskError};

/// Name of the controller the export adds.
pub const CONTROLLER_NAME: &str = "task_controls";

/// The controller holding `muscle_controls` (`(force index, value)`), checked against the
/// controllers the model already has.
///
/// # Errors
/// [`ErrorKind::DuplicateName`] when the model already has a controller named
/// [`CONTROLLER_NAME`]; [`ErrorKind::Unexportable`] when an enabled controller of the model
/// already drives one of the muscles (OpenSim adds the controls of all controllers, so the
/// exported experiment would not be the task's).
pub(crate) fn prescribed_controller(
    model: &Model,
    muscle_controls: &[(usize, f64)],
) -> Result<Controller, TaskError> {
    if let Some(c) = model.controllers.iter().find(|c| c.name == CONTROLLER_NAME) {
        return Err(TaskError::bare(
            ErrorKind::DuplicateName,
            format!(
                "export: the model already has a controller named {:?}",
                c.name
            ),
        ));
    }
    for c in model.controllers.iter().filter(|c| c.enabled) {
        if let Some(&(f, _)) = muscle_controls
            .iter()
            .find(|(f, _)| c.actuators.contains(f))
        {
            return Err(TaskError::bare(
                ErrorKind::Unexportable,
                format!(
                    "export: controller {:?} of the model already drives muscle {:?}; OpenSim \
                     adds every controller's control, so the exported run would not be the \
                     task's (disable or remove that controller in the base model)",
                    c.name, model.forces[f].name
                ),
            ));
        }
    }
    let mut controls = muscle_controls.to_vec();
    controls.sort_by_key(|&(f, _)| f);
    Ok(Controller {
        name: CONTROLLER_NAME.into(),
        enabled: true,
        actuators: controls.iter().map(|&(f, _)| f).collect(),
        kind: ControllerKind::Prescribed {
            functions: controls
                .iter()
                .map(|&(_, v)| Function::Constant(v))
                .collect(),
            controls_file: None,
            interpolation_method: None,
        },
    })
}
