//! `handsim task run` / `task show`: the failure contract (bad controls JSON, unknown or missing
//! controls: a clear message listing the free controls, exit code 2) and one run of the tiny
//! pressed-block task (`handsim_testdata::pressed_block`) writing its four files, whose
//! report's weld and contact grip equal the cube's weight m·g (analytic, relative 1e-4).
//! The unknown/missing-control cases need a task with free controls: ARMS grip (skipped
//! loudly without the shared models).

use std::path::{Path, PathBuf};
use std::process::Command;

use handsim_testdata::{write_pressed_block_task, PressedBlock};

fn dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("handsim-task-cli-{}-{name}", std::process::id()))
}

fn handsim(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_handsim"))
        .args(args)
        .output()
        .expect("run handsim");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn task_run_writes_the_report_of_the_pressed_block() {
    let d = dir("run");
    let task = write_pressed_block_task(&d, 0.005, "", false);
    let out = d.join("out");
    let (ok, stdout, stderr) = handsim(&[
        "task",
        "run",
        s(&task),
        "--controls-at",
        "0",
        "--out",
        s(&out),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    for f in ["states.sto", "forces.sto", "grip.sto", "report.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["schema"], "handsim.task/1");
    assert_eq!(report["status"], "complete");
    let w = PressedBlock::weight();
    for def in ["weld", "contact"] {
        let g = report["grip_force_mean_N"][def].as_f64().unwrap();
        assert!((g - w).abs() < 1e-4 * w, "{def}: {g} vs {w}");
    }
    for key in [
        "digit_share_percent",
        "wrist_drift_deg",
        "objective",
        "controls",
        "simulated_time_s",
        "wall_time_s",
        "steps",
        "task",
        "task_file",
        "model",
    ] {
        assert!(!report[key].is_null(), "report.json lacks {key}");
    }
    let (ok, stdout, _) = handsim(&["task", "show", s(&task)]);
    assert!(ok);
    assert!(stdout.contains("pad_cube"), "{stdout}");
}

#[test]
fn bad_controls_json_is_a_clear_error() {
    let d = dir("json");
    let task = write_pressed_block_task(&d, 0.005, "", false);
    let bad = d.join("bad.json");
    std::fs::write(&bad, "{ \"FDP\": 1.0, ").unwrap();
    let out = d.join("out");
    let (ok, _, stderr) = handsim(&[
        "task",
        "run",
        s(&task),
        "--controls",
        s(&bad),
        "--out",
        s(&out),
    ]);
    assert!(!ok);
    assert!(stderr.contains("bad.json: not valid JSON"), "{stderr}");
    std::fs::write(&bad, "[1, 2]").unwrap();
    let (ok, _, stderr) = handsim(&[
        "task",
        "run",
        s(&task),
        "--controls",
        s(&bad),
        "--out",
        s(&out),
    ]);
    assert!(!ok);
    assert!(stderr.contains("must be a JSON object"), "{stderr}");
    std::fs::write(&bad, "{ \"FDP\": \"high\" }").unwrap();
    let (ok, _, stderr) = handsim(&[
        "task",
        "run",
        s(&task),
        "--controls",
        s(&bad),
        "--out",
        s(&out),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("\"FDP\"") && stderr.contains("is not a number"),
        "{stderr}"
    );
}

#[test]
fn unknown_and_missing_controls_list_the_free_controls() {
    if handsim_testdata::shared_model("arms/Hand_Wrist_Model_for_development.osim").is_none() {
        return;
    }
    let task = handsim_testdata::repo_root().join("tasks/arms-grip.toml");
    let d = dir("controls");
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("c.json");
    std::fs::write(&file, "{ \"FDP\": 1.0, \"FDQ\": 0.5 }").unwrap();
    let out = d.join("out");
    let (ok, _, stderr) = handsim(&[
        "task",
        "run",
        s(&task),
        "--controls",
        s(&file),
        "--out",
        s(&out),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("control \"FDQ\" is not a control of the task"),
        "{stderr}"
    );
    assert!(
        stderr.contains("the free controls are: ECRL, ECRB, ECU"),
        "{stderr}"
    );
    std::fs::write(&file, "{ \"FDP\": 1.0, \"LUMI\": 0.5 }").unwrap();
    let (ok, _, stderr) = handsim(&[
        "task",
        "run",
        s(&task),
        "--controls",
        s(&file),
        "--out",
        s(&out),
    ]);
    assert!(!ok);
    assert!(stderr.contains("\"LUMI\" is fixed by the task"), "{stderr}");
    std::fs::write(&file, "{ \"FDP\": 1.0 }").unwrap();
    let (ok, _, stderr) = handsim(&[
        "task",
        "run",
        s(&task),
        "--controls",
        s(&file),
        "--out",
        s(&out),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("no value for the free control(s) ECRL, ECRB"),
        "{stderr}"
    );
    assert!(
        !out.join("report.json").exists(),
        "no run on a control error"
    );
}
