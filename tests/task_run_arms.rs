//! The ARMS grip task (`tasks/arms-grip.toml`) run end to end for a few milliseconds (skipped
//! loudly without the shared models): the report has every field, the grip is positive with
//! the flexors on, and the weld reaction is the contact load — the dynamometer is massless, so
//! at every row the weld's force on it equals minus the sum of the twelve pair forces'
//! records of the dynamometer (ground frame, 1e-6 relative to the largest: the records and
//! the reaction come from the same realization, summed in a different order).
//!
//! The two grip definitions differ by construction: the weld's squeeze component holds all
//! twelve segments' full loads (friction, distal phalanges, the off-axis parts of each normal),
//! the contact definition only the normal loads of the eight proximal and middle segments; the
//! test checks both are positive and prints them (numbers in the task runner's notes).

use handsim::task::{RunOptions, TaskOptions, TaskRunner};

const FINAL_TIME: f64 = 0.0002;

#[test]
fn arms_grip_short_run_with_flexors_on() {
    if handsim_testdata::shared_model("arms/Hand_Wrist_Model_for_development.osim").is_none() {
        return;
    }
    let task = handsim_testdata::repo_root().join("tasks/arms-grip.toml");
    let meshes = std::env::temp_dir().join(format!("handsim-arms-grip-{}", std::process::id()));
    let runner =
        TaskRunner::open(&task, &TaskOptions::new(meshes)).unwrap_or_else(|e| panic!("{e}"));
    let flexors = ["FCR", "FCU", "PL", "FPL", "FDS", "FDP"];
    let values: Vec<f64> = runner
        .free_controls()
        .iter()
        .map(|c| if flexors.contains(c) { 1.0 } else { 0.0 })
        .collect();
    let options = RunOptions {
        final_time: Some(FINAL_TIME),
        ..RunOptions::default()
    };
    let res = runner
        .run(&values, &options)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(res.status, "complete");
    let report = res.report_json();
    for key in [
        "grip_force_mean_N",
        "digit_share_percent",
        "wrist_drift_deg",
        "objective",
        "controls",
        "simulated_time_s",
        "wall_time_s",
        "steps",
        "status",
        "task",
        "task_file",
        "model",
    ] {
        assert!(!report[key].is_null(), "report.json lacks {key}");
    }
    for d in ["index", "middle", "ring", "little"] {
        assert!(report["digit_share_percent"][d].is_f64(), "share of {d}");
    }
    for c in ["flexion", "deviation"] {
        assert!(report["wrist_drift_deg"][c].is_f64(), "drift of {c}");
    }
    assert_eq!(report["controls"].as_object().unwrap().len(), 29);
    let (weld, contact) = res.grip_force_mean();
    let (weld, contact) = (weld.unwrap(), contact.unwrap());
    eprintln!(
        "ARMS grip over {FINAL_TIME} s: weld {weld:.2} N, contact {contact:.2} N, shares {:?}, {} steps, {:.1} s",
        res.digit_share_percent(),
        res.trajectory.stats().steps,
        res.wall_time_s
    );
    assert!(
        weld > 0.0 && contact > 0.0,
        "weld {weld} N, contact {contact} N"
    );
    // The massless dynamometer: weld force = −Σ contact records of the dynamometer, every row.
    let osim = runner.simulator().osim();
    let labels: Vec<String> = osim
        .forces
        .iter()
        .filter(|f| f.name.starts_with("grip_contact_"))
        .map(|f| format!("{}.dynamometer.force.", f.name))
        .collect();
    assert_eq!(labels.len(), 12);
    let axis = |a: &str| {
        let cols: Vec<Vec<f64>> = labels
            .iter()
            .map(|l| res.trajectory.force(&format!("{l}{a}")).unwrap())
            .collect();
        (0..res.times.len())
            .map(|i| cols.iter().map(|c| c[i]).sum::<f64>())
            .collect::<Vec<f64>>()
    };
    let (x, y, z) = (axis("X"), axis("Y"), axis("Z"));
    for (i, sum) in x
        .iter()
        .zip(&y)
        .zip(&z)
        .map(|((a, b), c)| [*a, *b, *c])
        .enumerate()
    {
        let r = res
            .trajectory
            .joint_reaction("dynamometer_weld", i)
            .unwrap();
        let scale = sum.iter().fold(1.0, |m: f64, v| m.max(v.abs()));
        for k in 0..3 {
            let d = (r[3 + k] + sum[k]).abs();
            assert!(
                d < 1e-6 * scale,
                "row {i} axis {k}: weld {} vs -contact {}",
                r[3 + k],
                -sum[k]
            );
        }
    }
}
