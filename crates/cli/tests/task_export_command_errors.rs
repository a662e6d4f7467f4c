//! `handsim task export`: a grip export writes its files and exits 0; bad controls (unknown
//! name, bad JSON, neither --controls nor --controls-at) and a task that needs the simulator's
//! kinematics (`arms-pinch.toml`) exit 2 with a message saying what is wrong — the free
//! controls listed, or that the CLI cannot supply `TaskKinematics` yet.

use std::path::PathBuf;
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("handsim-task-export-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn export(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handsim"))
        .args(["task", "export"])
        .args(args)
        .output()
        .unwrap()
}

fn have_arms() -> bool {
    handsim_testdata::shared_model("arms/Hand_Wrist_Model_for_development.osim").is_some()
}

#[test]
fn grip_export_writes_the_folder() {
    if !have_arms() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let out = scratch("ok");
    let task = handsim_testdata::repo_root().join("tasks/arms-grip.toml");
    let o = export(&[
        task.to_str().unwrap(),
        "--controls-at",
        "0.3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "arms-grip.osim",
        "arms-grip_forward_setup.xml",
        "controls.json",
        "README.txt",
        "dynamometer_surface.obj",
        "skin_2proxph.obj",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("opensim-cmd run-tool"), "{stdout}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_controls_and_kinematics_tasks_are_refused() {
    if !have_arms() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let out = scratch("bad");
    let root = handsim_testdata::repo_root();
    let grip = root.join("tasks/arms-grip.toml");
    let grip = grip.to_str().unwrap();
    let o_dir = out.join("x");
    let o_dir = o_dir.to_str().unwrap();
    let stderr = |o: &Output| String::from_utf8_lossy(&o.stderr).into_owned();

    let unknown = out.join("unknown.json");
    std::fs::write(&unknown, r#"{"FDSX": 0.5}"#).unwrap();
    let o = export(&[
        grip,
        "--controls",
        unknown.to_str().unwrap(),
        "--out",
        o_dir,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("\"FDSX\"") && e.contains("the free controls are: ECRL"),
        "{e}"
    );

    let bad = out.join("bad.json");
    std::fs::write(&bad, "{ not json").unwrap();
    let o = export(&[grip, "--controls", bad.to_str().unwrap(), "--out", o_dir]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not JSON"), "{}", stderr(&o));

    let o = export(&[grip, "--out", o_dir]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--controls"), "{}", stderr(&o));

    let pinch = root.join("tasks/arms-pinch.toml");
    let o = export(&[
        pinch.to_str().unwrap(),
        "--controls-at",
        "0.5",
        "--out",
        o_dir,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("cannot supply the simulator's kinematics"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
