//! The task runner on a task whose answers are known without OpenSim
//! (`handsim_testdata::pressed_block`): a 1 kg cube resting on a massless plate welded to
//! ground, elastic-foundation contact (one pairwise force, `pairs_with`).
//!
//! * At t = 0 the cube is pressed exactly the equilibrium depth: the contact force is
//!   k·s²·depth = m·g, so the weld reaction's `up` component and the contact normal both equal
//!   m·g (relative 1e-9: the contact sum is exact for a flat face, the reaction is the weld's
//!   share of the same force), and the off-axis `side` component is 0 (1e-9 N).
//! * At every row the plate is massless, so the weld passes on the whole contact force: weld
//!   `up` = contact normal (1e-9 relative), and both stay at m·g within 1e-4 relative (the cube
//!   starts at rest at equilibrium; the integrator's accuracy 1e-7 bounds the drift).
//! * The objective is the sum of its terms: −mean(grip.up) + 1·mean|Δheight| (deg units).
//! * Objective terms on known trajectories (mean, mean_abs_change, off_axis_penalty,
//!   excursion_penalty) equal their closed forms.
//! * A run stopped early is a `failed: …` result with the failed-run objective, not an error; a
//!   surface sharing its body with another geometry of the same force is refused at apply.

use handsim::task::{
    term_values, time_mean, OutputSeries, RunOptions, TaskOptions, TaskRunner, FAILED_RUN_OBJECTIVE,
};
use handsim_tasks::{OutputRef, Term};
use handsim_testdata::{write_pressed_block_task, PressedBlock};

fn dir(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("handsim-task-run-{}-{name}", std::process::id()))
}

fn runner(name: &str, final_time: f64) -> TaskRunner {
    let d = dir(name);
    let task = write_pressed_block_task(&d, final_time, "", false);
    TaskRunner::open(&task, &TaskOptions::new(d.join("meshes"))).unwrap_or_else(|e| panic!("{e}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn pressed_block_weld_and_contact_equal_the_weight() {
    let r = runner("weight", 0.02);
    assert!(r.free_controls().is_empty());
    assert!(r
        .simulator()
        .osim()
        .forces
        .iter()
        .any(|f| f.name == "pad_cube"));
    let res = r
        .run(&[], &RunOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(res.status, "complete");
    let w = PressedBlock::weight();
    let up = res.output("grip").unwrap().column("up").unwrap();
    let side = res.output("grip").unwrap().column("side").unwrap();
    let contact = res.output("grip_contact").unwrap();
    let normal = contact.column("normal").unwrap();
    assert_eq!(contact.column("all").unwrap(), normal);
    assert_eq!(contact.column("cube").unwrap(), normal);
    assert!(res.times.len() > 2, "{} rows", res.times.len());
    assert!(rel(up[0], w) < 1e-9, "weld at t=0 {} vs m g {w}", up[0]);
    assert!(
        rel(normal[0], w) < 1e-9,
        "contact at t=0 {} vs m g {w}",
        normal[0]
    );
    for i in 0..res.times.len() {
        assert!(
            rel(up[i], normal[i]) < 1e-9,
            "row {i}: weld {} contact {}",
            up[i],
            normal[i]
        );
        assert!(rel(up[i], w) < 1e-4, "row {i}: weld {} vs m g {w}", up[i]);
        assert!(side[i].abs() < 1e-9, "row {i}: side {}", side[i]);
    }
    let (weld_mean, contact_mean) = res.grip_force_mean();
    assert!(rel(weld_mean.unwrap(), w) < 1e-4);
    assert!(rel(contact_mean.unwrap(), w) < 1e-4);
    assert_eq!(res.digit_share_percent(), vec![("all".to_string(), 100.0)]);
    // Objective = −mean(up) + mean|Δheight| in "degrees" of a metre coordinate.
    let height = res.trajectory.coordinate("height").unwrap();
    let q0 = -PressedBlock::EQUILIBRIUM_DEPTH;
    let change: Vec<f64> = height.iter().map(|q| (q - q0).abs().to_degrees()).collect();
    let expected = -time_mean(&res.times, up) + time_mean(&res.times, &change);
    assert!(
        (res.objective - expected).abs() < 1e-12 * w,
        "{} vs {expected}",
        res.objective
    );
    assert_eq!(res.terms.len(), 2);
    assert_eq!(res.wrist_drift_deg.len(), 1);
    assert_eq!(res.wrist_drift_deg[0].0, "height");
    let report = res.report_json();
    assert_eq!(report["schema"], "handsim.task/1");
    assert_eq!(report["status"], "complete");
    assert!(report["grip_force_mean_N"]["weld"].is_f64());
    assert!(report["grip_force_mean_N"]["contact"].is_f64());
    assert_eq!(report["digit_share_percent"]["all"], 100.0);
    let out = dir("weight").join("out");
    res.write_outputs(&out).unwrap();
    for f in ["states.sto", "forces.sto", "grip.sto", "report.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let grip = handsim_storage::read_file(out.join("grip.sto")).unwrap();
    assert!(grip.labels().iter().any(|l| l == "grip.up"));
    assert!(grip.labels().iter().any(|l| l == "grip_contact.all"));
    let forces = handsim_storage::read_file(out.join("forces.sto")).unwrap();
    assert!(forces
        .labels()
        .iter()
        .any(|l| l == "pad_cube.block.force.X"));
}

#[test]
fn runs_share_one_runner_across_threads() {
    let r = runner("threads", 0.002);
    let results: Vec<f64> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..2)
            .map(|_| s.spawn(|| r.run(&[], &RunOptions::default()).unwrap().objective))
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(results[0].to_bits(), results[1].to_bits());
}

#[test]
fn a_failed_run_is_a_result_with_the_penalty() {
    let r = runner("failed", 0.02);
    let res = r
        .run(
            &[],
            &RunOptions {
                final_time: Some(1.0),
                max_wall_time: Some(std::time::Duration::from_nanos(1)),
                ..RunOptions::default()
            },
        )
        .unwrap_or_else(|e| panic!("a failed integration must not be an error: {e}"));
    assert!(res.status.starts_with("failed: "), "{}", res.status);
    assert!(res.status.contains("t = "), "{}", res.status);
    assert_eq!(res.objective, FAILED_RUN_OBJECTIVE);
    assert!(!res.is_complete());
    // Wrong number of controls is the caller's error.
    assert!(r.run(&[0.5], &RunOptions::default()).is_err());
}

#[test]
fn a_surface_sharing_its_body_in_one_force_is_refused() {
    let d = dir("shared-body");
    let extra = "[[edits]]\n[edits.add_elastic_foundation]\nname = \"both\"\n\
                 [[edits.add_elastic_foundation.contacts]]\n\
                 geometry = [\"floor\", \"cube\", \"cube2\"]\nstiffness = 1e8\n";
    let task = write_pressed_block_task(&d, 0.01, extra, true);
    let text = std::fs::read_to_string(&task).unwrap();
    let text = text.replace("force = \"pad\"", "force = \"both\"");
    std::fs::write(&task, text).unwrap();
    let e = TaskRunner::open(&task, &TaskOptions::new(d.join("meshes"))).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("shares its body with \"cube2\""), "{msg}");
    assert!(
        msg.starts_with(&task.display().to_string()),
        "located: {msg}"
    );
}

fn series(name: &str, columns: &[(&str, Vec<f64>)]) -> OutputSeries {
    OutputSeries {
        name: name.into(),
        kind: "weld_reaction",
        columns: columns
            .iter()
            .map(|(n, v)| (n.to_string(), v.clone()))
            .collect(),
        groups: vec![],
    }
}

#[test]
fn objective_terms_on_known_trajectories() {
    // t = 0, 1, 3 (uneven): x = 2t → time mean 3; |q − q0| = 0, 1°, 3° (q0 = 0.1 rad).
    let times = [0.0, 1.0, 3.0];
    let out = [series(
        "pinch",
        &[
            ("axial", vec![0.0, 2.0, 6.0]),
            ("small", vec![0.1, 0.1, 0.1]),
            ("big", vec![-5.0, -5.0, -5.0]),
        ],
    )];
    let q0 = 0.1;
    let q: Vec<f64> = [0.0, 1.0, 3.0]
        .iter()
        .map(|d: &f64| q0 + d.to_radians())
        .collect();
    let coordinate = |c: usize| (c == 7).then(|| q.clone());
    let r = |component| OutputRef {
        output: 0,
        component,
    };
    let terms = [
        Term::Mean {
            output: r(0),
            weight: -2.0,
        },
        Term::MeanAbsChange {
            coordinate: 7,
            reference: q0,
            weight: 20.0,
        },
        Term::OffAxisPenalty {
            axial: r(0),
            off_axis: vec![r(1), r(2)],
            ratio: 0.17,
            penalty: 10.0,
        },
        Term::ExcursionPenalty {
            coordinate: 7,
            reference: q0,
            threshold: 5f64.to_radians(),
            weight: 20.0,
        },
        Term::ExcursionPenalty {
            coordinate: 7,
            reference: q0,
            threshold: 2f64.to_radians(),
            weight: 20.0,
        },
    ];
    let v = term_values(&terms, &times, &out, &coordinate);
    // mean|Δq| = (0.5·1·1 + 0.5·(1+3)·2)/3 = 1.5°.
    let expected = [-6.0, 30.0, 10.0, 0.0, 30.0];
    for (k, (a, b)) in v.iter().zip(expected).enumerate() {
        assert!((a - b).abs() < 1e-12, "term {k}: {a} vs {b}");
    }
}
