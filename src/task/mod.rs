//! Running a task file end to end: [`TaskRunner`] loads and applies a `handsim-task-1` file
//! (`handsim-tasks`, with the simulator answering its kinematic questions), builds the edited
//! model once, and runs it at any free-control vector — from many threads — giving a
//! [`TaskResult`]: the outputs at every row, the objective, the wrist drift, `report.json` and
//! the `.sto` files.
//!
//! | concept | module |
//! |---|---|
//! | open a task, run it at control values | `task_runner` |
//! | the simulator as the tasks crate's kinematics | `task_kinematics` |
//! | outputs per row (weld reaction, constraint force) | `outputs` |
//! | contact normal force per surface and group | `contact_normal` |
//! | objective terms, time means, wrist drift | `objective` |
//! | the result and `report.json` | `report` |
//! | the files of a run (`.sto`, `report.json`) | `task_files` |
//! | `grip.sto` | `grip_table` |
//! | a task as a study's objective (parameters, metrics, hash) | `task_objective` |
//! | SHA-256 of the task's files | `sha256` |

mod contact_normal;
mod grip_table;
mod objective;
mod outputs;
mod report;
mod sha256;
mod task_files;
mod task_kinematics;
mod task_objective;
mod task_runner;
mod vector;

pub use grip_table::grip_table;
pub use objective::{
    drift_coordinates, max_drift_deg, term_values, time_mean, CoordinateSeries,
    FAILED_RUN_OBJECTIVE,
};
pub use outputs::OutputSeries;
pub use report::{TaskResult, REPORT_SCHEMA};
pub use sha256::Sha256;
pub use task_kinematics::SimulatorKinematics;
pub use task_objective::TaskObjective;
pub use task_runner::{RunOptions, TaskOptions, TaskRunner};
