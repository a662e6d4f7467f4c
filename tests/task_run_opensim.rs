//! `handsim task run` against OpenSim 4.6's ForwardTool run of the same task exported by
//! `handsim task export` (issue 11, item 6): the frozen reduced ARMS grip task of
//! `tests/reference/task_export/` (see `tests/task_export_opensim.rs`, which runs the exported
//! file through our reader; this test runs the task through the task runner instead, so the
//! experiment the runner performs is the one OpenSim performs).
//!
//! Tolerances: states within issue 4's bounds (`check_states`); the runner's weld grip output
//! within 1 % of the range of OpenSim's weld reaction (JointReaction on the dynamometer in
//! thirdmc) projected on the task's squeeze direction, and the contact force records within 1 %
//! of their scale, as the issue asks.

mod support {
    pub mod task_trajectory_check;
}

use handsim::task::{RunOptions, TaskOptions, TaskRunner};
use handsim_tasks::ControlValues;
use handsim_testdata::repo_root;
use serde_json::Value;
use support::task_trajectory_check::{check_columns, check_series, check_states, Table};

const ARMS: &str = "arms/Hand_Wrist_Model_for_development.osim";

#[test]
fn task_run_equals_opensims_run_of_the_export() {
    if handsim_testdata::shared_model(ARMS).is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let refdir = repo_root().join("tests/reference/task_export");
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(refdir.join("arms_grip.summary.json"))
            .expect("run tools/oracle/task_export.py (expensive) and commit its output"),
    )
    .unwrap();
    let meshes = std::env::temp_dir().join(format!("handsim_task_run_os_{}", std::process::id()));
    let runner = TaskRunner::open(refdir.join("arms_grip.toml"), &TaskOptions::new(&meshes))
        .unwrap_or_else(|e| panic!("{e}"));
    let json = std::fs::read_to_string(refdir.join("arms_grip_controls.json")).unwrap();
    let by_name = ControlValues::from_json(&json, "arms_grip_controls.json").unwrap();
    let values = by_name
        .free_values(runner.applied())
        .unwrap_or_else(|e| panic!("{e}"));
    let final_time = summary["run"]["final_time"].as_f64().unwrap();
    let result = runner
        .run(
            &values,
            &RunOptions {
                final_time: Some(final_time),
                ..RunOptions::default()
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(result.is_complete(), "{}", result.status);
    eprintln!(
        "task run: {} steps, {:.1} s wall; OpenSim {} steps",
        result.trajectory.stats().steps,
        result.wall_time_s,
        summary["run"]["steps_taken"]
    );

    let states = Table::from_storage(&result.trajectory.states_table().unwrap());
    let os_states = Table::read(&refdir.join("arms_grip.states.sto"));
    check_states("arms_grip task run", &states, &os_states);

    let forces = Table::from_storage(&result.trajectory.forces_table().unwrap());
    let os_forces = Table::read(&refdir.join("arms_grip.forces.sto"));
    let (rel, label, scale) = check_columns(
        "contact records",
        &forces,
        &os_forces,
        |l| l.starts_with("grip_contact") && l.contains(".force."),
        0.01,
    );
    eprintln!("contact records: worst {rel:.3e} of scale {scale:.3e} N ({label})");

    let grip = runner
        .applied()
        .outputs
        .iter()
        .find(|o| o.name == "grip")
        .expect("the frozen task has a weld output named grip");
    let squeeze = grip.components[0].1;
    let ours = result
        .output("grip")
        .and_then(|o| o.column(&grip.components[0].0))
        .expect("the runner's grip column");
    let os = Table::read(&refdir.join("arms_grip.reactions.sto"));
    let cols: Vec<usize> = ["fx", "fy", "fz"]
        .iter()
        .map(|a| {
            let l = format!("dynamometer_weld_on_dynamometer_in_thirdmc_{a}");
            os.labels
                .iter()
                .position(|x| *x == l)
                .unwrap_or_else(|| panic!("no {l}"))
        })
        .collect();
    let os_grip: Vec<f64> = os
        .rows
        .iter()
        .map(|r| (0..3).map(|i| r[cols[i]] * squeeze[i]).sum())
        .collect();
    let (rel, mean_ours, mean_os) = check_series(
        "grip (weld), task run vs OpenSim",
        (&result.times, ours),
        (&os.times, &os_grip),
        0.01,
    );
    eprintln!(
        "grip (weld): max |Δ| {rel:.3e} of scale; mean {mean_ours:.4} N vs OpenSim {mean_os:.4} N"
    );
    let _ = std::fs::remove_dir_all(&meshes);
}
