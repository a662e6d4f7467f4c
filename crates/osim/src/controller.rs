//! Controllers (`ControllerSet`).

use handsim_functions::Function;
use serde::Serialize;

/// A controller.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Controller {
    /// Its name.
    pub name: String,
    /// `enabled` (default true; 3.x `isDisabled` inverted).
    pub enabled: bool,
    /// Indices into [`crate::Model::forces`] of the controlled actuators (`socket_actuators`, or
    /// the pre-4.6 `actuator_list` of names / `ALL`).
    pub actuators: Vec<usize>,
    /// The controller type and its data.
    pub kind: ControllerKind,
}

/// The controller types the reader knows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ControllerKind {
    /// `PrescribedController`: control of actuator i = `functions[i](t)`.
    Prescribed {
        /// `ControlFunctions`, one per entry of `actuators`, in the same order.
        functions: Vec<Function>,
        /// `controls_file`, if given (columns are actuator names or paths).
        controls_file: Option<String>,
        /// `interpolation_method` (used with `controls_file`), if given.
        interpolation_method: Option<i32>,
    },
}
