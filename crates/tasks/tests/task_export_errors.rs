//! `export_task` refuses what it cannot export, with errors that say why: unknown, fixed and
//! missing controls and out-of-bounds values list the free controls; controls JSON that is not
//! an object of numbers is a syntax error; a base-model controller already driving a task muscle
//! (OpenSim would add both controls) is `Unexportable`, naming the controller and the muscle.

use std::path::{Path, PathBuf};

use handsim_osim::ControllerKind;
use handsim_tasks::{
    apply_task, export_task, load_task, AppliedTask, ApplyOptions, ControlValues, ErrorKind,
};

const ARMS: &str = "arms/Hand_Wrist_Model_for_development.osim";

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsim_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn applied(task: &Path, mesh_folder: &Path) -> AppliedTask {
    let t = load_task(task).unwrap_or_else(|e| panic!("{e}"));
    apply_task(
        &t,
        &ApplyOptions {
            mesh_folder: mesh_folder.to_path_buf(),
            kinematics: None,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn export_refuses_bad_controls_and_unexportable_models() {
    if handsim_testdata::shared_model(ARMS).is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let dir = scratch("task_export_errors");
    let task = applied(
        &handsim_testdata::repo_root().join("tasks/arms-grip.toml"),
        &dir,
    );
    let err = |json: &str| {
        let values = ControlValues::from_json(json, "c.json").unwrap();
        export_task(&task, &values, &dir.join("x")).unwrap_err()
    };
    let e = err(r#"{"ECRX": 0.5}"#);
    assert_eq!(e.kind, ErrorKind::UnknownName);
    assert!(
        e.message.contains("\"ECRX\"") && e.message.contains("ECRL"),
        "{e}"
    );
    assert!(
        e.message.contains("the free controls are: ECRL, ECRB"),
        "{e}"
    );
    let e = err(r#"{"LUMI": 0.5}"#);
    assert!(e.message.contains("fixed"), "{e}");
    let e = err(r#"{"ECRL": 0.5}"#);
    assert_eq!(e.kind, ErrorKind::InvalidValue);
    assert!(
        e.message.contains("no value for free control(s) ECRB"),
        "{e}"
    );
    let e = export_task(&task, &ControlValues::All(1.5), &dir.join("x")).unwrap_err();
    assert!(
        e.message.contains("outside the task's bounds [0, 1]"),
        "{e}"
    );
    let e = ControlValues::from_json("[1, 2]", "c.json").unwrap_err();
    assert_eq!(e.kind, ErrorKind::Syntax);
    let e = ControlValues::from_json(r#"{"FDS": "high"}"#, "c.json").unwrap_err();
    assert!(e.message.contains("\"FDS\""), "{e}");

    // A controller of the base model already driving a task muscle: OpenSim would add both.
    let mut with_controller = task.clone();
    let fds = with_controller.model.force_index("FDSI").unwrap();
    with_controller
        .model
        .controllers
        .push(handsim_osim::Controller {
            name: "old_controls".into(),
            enabled: true,
            actuators: vec![fds],
            kind: ControllerKind::Prescribed {
                functions: vec![handsim_osim::Function::Constant(0.1)],
                controls_file: None,
                interpolation_method: None,
            },
        });
    let e = export_task(&with_controller, &ControlValues::All(0.5), &dir.join("y")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unexportable);
    assert!(
        e.message.contains("\"old_controls\"") && e.message.contains("\"FDSI\""),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
