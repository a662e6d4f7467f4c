//! `export_task` (`handsim task export`) round-trips through our reader: the export of
//! `tasks/arms-grip.toml` reads back with the same bodies, joints, coordinates (defaults,
//! locks), forces, contact geometry and constraints as the applied task's model, plus the
//! PrescribedController `task_controls` holding every muscle's control (ForceSet order,
//! `Constant` functions) and `default_activation` = control; the setup names the model and the
//! task's settings; `controls.json` reads back to the same values; the folder still loads after
//! it is moved (contact meshes by bare relative name, resolved beside the model). OpenSim's run
//! of an export: `tests/task_export_opensim.rs`.

use std::path::{Path, PathBuf};

use handsim_osim::{ContactShape, ControllerKind, ForceKind};
use handsim_tasks::{
    apply_task, export_task, load_task, AppliedTask, ApplyOptions, ControlValues, CONTROLLER_NAME,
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

/// The number in `<tag>…</tag>` of an XML text.
fn xml_number(xml: &str, tag: &str) -> f64 {
    let open = format!("<{tag}>");
    let a = xml.find(&open).unwrap_or_else(|| panic!("no <{tag}>")) + open.len();
    let b = a + xml[a..].find('<').unwrap();
    xml[a..b].trim().parse().unwrap()
}

#[test]
fn arms_grip_export_round_trips_through_our_reader() {
    if handsim_testdata::shared_model(ARMS).is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let dir = scratch("task_export_round_trip");
    let out = dir.join("out");
    let task = applied(
        &handsim_testdata::repo_root().join("tasks/arms-grip.toml"),
        &out,
    );
    let export = export_task(&task, &ControlValues::All(0.5), &out).unwrap();
    let read = |p: &Path| {
        handsim_osim::read(p, &Default::default())
            .unwrap_or_else(|e| panic!("{e}"))
            .model
    };
    let back = read(&export.model_file);
    let m = &task.model;
    let names = |v: Vec<&str>| v.into_iter().map(String::from).collect::<Vec<_>>();
    assert_eq!(
        names(back.bodies.iter().map(|b| b.name.as_str()).collect()),
        names(m.bodies.iter().map(|b| b.name.as_str()).collect())
    );
    assert_eq!(
        names(back.joints.iter().map(|j| j.name.as_str()).collect()),
        names(m.joints.iter().map(|j| j.name.as_str()).collect())
    );
    assert_eq!(back.constraints.len(), m.constraints.len());
    assert_eq!(back.coordinates.len(), m.coordinates.len());
    for (a, b) in back.coordinates.iter().zip(&m.coordinates) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.default_value, b.default_value, "{}", a.name);
        assert_eq!(a.locked, b.locked, "{}", a.name);
    }
    assert_eq!(back.forces.len(), m.forces.len());
    for (a, b) in back.forces.iter().zip(&m.forces) {
        assert_eq!(
            (a.name.as_str(), a.kind.type_name()),
            (b.name.as_str(), b.kind.type_name())
        );
    }
    assert_eq!(back.contact_geometry.len(), m.contact_geometry.len());
    for (a, b) in back.contact_geometry.iter().zip(&m.contact_geometry) {
        assert_eq!(
            (&a.name, a.frame, a.location),
            (&b.name, b.frame, b.location)
        );
        if let ContactShape::Mesh { filename, resolved } = &a.shape {
            assert!(
                !filename.contains('/') && !filename.contains('\\'),
                "{}: mesh {filename:?} is not a bare relative name",
                a.name
            );
            assert_eq!(resolved.parent(), Some(out.as_path()), "{}", a.name);
        }
    }
    assert_eq!(export.meshes.len(), 13, "dynamometer + 12 skins");

    // The controller: every muscle, in ForceSet order, its control as a Constant.
    assert_eq!(back.controllers.len(), m.controllers.len() + 1);
    let c = back.controllers.last().unwrap();
    assert_eq!(c.name, CONTROLLER_NAME);
    assert!(c.enabled);
    let muscles: Vec<usize> = back.muscles().map(|(i, _)| i).collect();
    assert_eq!(c.actuators, muscles, "every muscle, in ForceSet order");
    assert_eq!(muscles.len(), 38);
    let ControllerKind::Prescribed { functions, .. } = &c.kind;
    for (&f, func) in c.actuators.iter().zip(functions) {
        let name = &back.forces[f].name;
        let control = task.controls.of_muscle(name).unwrap();
        let expected = match task.controls.controls[control].value {
            handsim_tasks::ControlValue::Fixed(v) => v,
            _ => 0.5,
        };
        assert_eq!(*func, handsim_osim::Function::Constant(expected), "{name}");
        if let ForceKind::Millard2012(mm) = &back.forces[f].kind {
            assert_eq!(mm.default_activation, expected, "{name} default_activation");
        }
    }

    // controls.json reads back; the setup names the model and the task's settings.
    let json = std::fs::read_to_string(&export.controls_file).unwrap();
    let values = ControlValues::from_json(&json, "controls.json").unwrap();
    assert_eq!(values.free_values(&task).unwrap(), vec![0.5; 15]);
    let setup = std::fs::read_to_string(&export.setup_file).unwrap();
    assert!(setup.contains("<model_file>arms-grip.osim</model_file>"));
    assert_eq!(xml_number(&setup, "final_time"), 0.15);
    assert_eq!(xml_number(&setup, "integrator_error_tolerance"), 1e-5);
    assert!(setup.contains("<joint_names>dynamometer_weld</joint_names>"));
    assert!(setup.contains("<express_in_frame>thirdmc</express_in_frame>"));
    assert!(export.notes.is_empty(), "{:?}", export.notes);

    // Moved elsewhere, the folder still loads and builds (meshes found beside the model).
    let moved = dir.join("elsewhere").join("copy");
    std::fs::create_dir_all(moved.parent().unwrap()).unwrap();
    std::fs::rename(&out, &moved).unwrap();
    let model_file = moved.join(export.model_file.file_name().unwrap());
    let again = read(&model_file);
    for g in &again.contact_geometry {
        if let ContactShape::Mesh { resolved, .. } = &g.shape {
            assert_eq!(resolved.parent(), Some(moved.as_path()));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// FNV-1a 64 of `bytes`, as `tools/oracle/task_export.py` records it.
fn fnv1a64(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The export of the frozen grip task (`tests/reference/task_export/arms_grip.toml` with
/// `arms_grip_controls.json`) is the file OpenSim ran for the reference (its hash is in
/// `arms_grip.summary.json`); with `HANDSIM_TASK_EXPORT_OUT` set, the export is written there
/// instead (what `tools/oracle/task_export.py` runs to make the export it gives OpenSim).
#[test]
fn frozen_grip_export_is_the_file_opensim_ran() {
    if handsim_testdata::shared_model(ARMS).is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let refdir = handsim_testdata::repo_root().join("tests/reference/task_export");
    let for_oracle = std::env::var_os("HANDSIM_TASK_EXPORT_OUT").map(PathBuf::from);
    let scratch_dir = scratch("task_export_frozen");
    let out = for_oracle
        .clone()
        .unwrap_or_else(|| scratch_dir.join("out"));
    let task = applied(&refdir.join("arms_grip.toml"), &out);
    let json = std::fs::read_to_string(refdir.join("arms_grip_controls.json")).unwrap();
    let values = ControlValues::from_json(&json, "arms_grip_controls.json").unwrap();
    let export = export_task(&task, &values, &out).unwrap();
    if for_oracle.is_some() {
        eprintln!("exported to {}", out.display());
        return;
    }
    let summary_path = refdir.join("arms_grip.summary.json");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary_path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; run tools/oracle/task_export.py (expensive)",
                summary_path.display()
            )
        }))
        .unwrap();
    assert_eq!(
        fnv1a64(&std::fs::read(&export.model_file).unwrap()),
        summary["generator"]["exported_model_fnv1a64"]
            .as_str()
            .unwrap(),
        "the export of the frozen task changed: rerun tools/oracle/task_export.py (expensive)"
    );
    let _ = std::fs::remove_dir_all(&scratch_dir);
}

/// What ForwardTool cannot express (another integrator, a report interval) is exported with
/// RK-Merson and said in the setup, the README and the returned notes.
#[test]
fn inexpressible_integrator_settings_are_noted() {
    if handsim_testdata::shared_model(ARMS).is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let dir = scratch("task_export_notes");
    let out = dir.join("out");
    let mut task = applied(
        &handsim_testdata::repo_root().join("tasks/arms-grip.toml"),
        &out,
    );
    task.simulation.integrator = "RungeKutta2".into();
    task.simulation.report_interval = Some(0.001);
    let export = export_task(&task, &ControlValues::All(0.2), &out).unwrap();
    assert_eq!(export.notes.len(), 2, "{:?}", export.notes);
    assert!(
        export.notes[0].contains("RungeKutta2") && export.notes[0].contains("RungeKuttaMerson")
    );
    assert!(export.notes[1].contains("report_interval"));
    let setup = std::fs::read_to_string(&export.setup_file).unwrap();
    let readme = std::fs::read_to_string(&export.readme_file).unwrap();
    for n in &export.notes {
        assert!(setup.contains(&format!("<!-- NOTE: {n} -->")), "{setup}");
        assert!(readme.contains(n.as_str()));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
