//! Task files (`handsim-task-1`, TOML): a base OpenSim model plus the edits that set up a
//! functional task (lock coordinates, remove or group muscles, fix controls, add massless
//! bodies, welds, contact surfaces and forces, prescribe coordinates), the initial posture,
//! simulation settings, outputs, free parameters, the objective and the optimiser settings.
//! The format is documented key by key in `docs/task-format.md`.
//!
//! ```no_run
//! use handsim_tasks::{apply_task, load_task, ApplyOptions};
//! let task = load_task("tasks/arms-grip.toml".as_ref())?;
//! let applied = apply_task(&task, &ApplyOptions { mesh_folder: "out/meshes".into(), kinematics: None })?;
//! println!("{} free controls", applied.parameters.controls.len());
//! # Ok::<(), handsim_tasks::TaskError>(())
//! ```
//!
//! Every error is located: `tasks/arms-grip.toml:14:32: edits[1].remove_muscles[2]: remove_muscles:
//! model "…" has no muscle "OPX"; did you mean "OPP"?`.
//!
//! This crate does not know the simulator: what needs kinematics (muscle-tendon lengths for
//! Eq. 1, a frame's pose for a weld constraint placed at the initial posture) is asked of a
//! caller-supplied [`TaskKinematics`].
#![warn(missing_docs)]

mod apply;
mod controls;
mod edits;
mod error;
mod kinematics;
mod load;
mod quantity;
pub mod schema;
mod sections;
mod source_file;
mod suggest;

pub use apply::{apply_task, AppliedTask, ApplyOptions};
pub use controls::{Control, ControlTable, ControlValue};
pub use edits::EditReport;
pub use error::{ErrorKind, Location, TaskError};
pub use kinematics::{Posture, TaskKinematics};
pub use load::{load_task, parse_task_file, resolve_model_path, Sourced, Task};
pub use quantity::{Dimension, Number, Quantity};
pub use sections::{
    ContactSource, FreeParameters, Optimizer, OptimizerPlan, Output, OutputKind, OutputRef,
    Simulation, Term, INTEGRATORS,
};
pub use source_file::SourceFile;
pub use suggest::suggest;
