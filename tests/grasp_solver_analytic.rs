//! The initial grasp solver (`handsim::grasp`) on the demo grip task (`tasks/hand-grip.toml`, our
//! hand model): every finger segment touches the dynamometer within the task's bounds, the
//! search is deterministic, the solved posture is written into the task, and a forward run
//! from it starts with every proximal and middle phalanx pressing on the handle. A handle that
//! buries a segment whatever the joint does gives a located error. Truth: the bounds the task
//! sets (target 0.5 mm, max 1 mm) — no OpenSim.

use std::path::PathBuf;

use handsim::grasp::{solve_grasp, JointStop, SegmentContact};
use handsim::{InitialActivation, Simulator};
use handsim_tasks::{apply_task, load_task, AppliedTask, ApplyOptions, ErrorKind};

fn apply(file: &std::path::Path, tag: &str) -> AppliedTask {
    let task = load_task(file).unwrap_or_else(|e| panic!("{e}"));
    let meshes = std::env::temp_dir().join(format!("handsim-grasp-{tag}-{}", std::process::id()));
    apply_task(
        &task,
        &ApplyOptions {
            mesh_folder: meshes,
            kinematics: None,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn hand_grip() -> PathBuf {
    handsim_testdata::repo_root().join("tasks/hand-grip.toml")
}

#[test]
fn every_segment_of_the_demo_touches_within_bounds_and_the_run_starts_pressing() {
    let mut task = apply(&hand_grip(), "demo");
    let before = task.initial_posture.len();
    let report = solve_grasp(&mut task)
        .unwrap_or_else(|e| panic!("{e}"))
        .expect("the demo has a grasp");
    print!("{}", report.table());
    report.check().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.fingers.len(), 4);
    for j in report.joints() {
        assert_eq!(j.stop, JointStop::Touched, "{}", j.coordinate_name);
        assert_eq!(j.contact, SegmentContact::Touching, "{}", j.coordinate_name);
        // Each segment within [0, max]: touching, not buried (target 0.5 mm, tolerance 0.05).
        assert!(
            (0.0..=report.max_penetration).contains(&j.penetration),
            "{}: {} m",
            j.coordinate_name,
            j.penetration
        );
        let [lo, hi] = task.model.coordinates[j.coordinate].range;
        assert!((lo..=hi).contains(&j.value), "{}", j.coordinate_name);
        // Written into the task.
        assert_eq!(task.model.coordinates[j.coordinate].default_value, j.value);
    }
    assert_eq!(task.initial_posture.len(), before + 12);
    // Deterministic: the same search gives the same numbers.
    let mut again = apply(&hand_grip(), "demo-again");
    let second = solve_grasp(&mut again).unwrap().unwrap();
    assert_eq!(second, report);

    // A forward step from the solved posture: every proximal and middle phalanx presses.
    let sim = Simulator::from_osim(task.model.clone(), "hand-grip", &Default::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let controls = task.controls.muscle_controls(
        &task.parameters.controls,
        &vec![0.5; task.parameters.controls.len()],
    );
    let mut run = sim
        .forward()
        .final_time(2e-5)
        .initial_activation(InitialActivation::Excitation)
        .record_forces(true);
    for &(f, v) in &controls {
        run = run.excitation(&task.model.forces[f].name, v);
    }
    let result = run.run().unwrap_or_else(|e| panic!("{e}"));
    for d in 2..=5 {
        for seg in ["proximal", "middle"] {
            let body = format!("{seg}_phalanx{d}");
            let f: Vec<f64> = ["X", "Y", "Z"]
                .iter()
                .map(|a| {
                    result
                        .force(&format!("grip_contact_skin_{body}.{body}.force.{a}"))
                        .unwrap_or_else(|e| panic!("{e}"))[0]
                })
                .collect();
            let magnitude = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            assert!(magnitude > 1.0, "{body}: {magnitude} N at t = 0");
        }
    }
}

#[test]
fn a_handle_that_buries_a_segment_is_a_located_error() {
    // A 5 cm ball centred on the index MCP engulfs the proximal phalanx at every MCP angle.
    let model = handsim_testdata::repo_root().join("models/hand/hand.osim");
    let muscles = [
        "FDSI", "FDSM", "FDSR", "FDSL", "FDPI", "FDPM", "FDPR", "FDPL", "EDCI", "EDCM", "EDCR",
        "EDCL", "EIP", "EDM", "FCR", "FCU", "ECRL", "ECRB", "ECU", "LUMI", "LUMM", "LUMR", "LUML",
        "DI1", "DI2", "DI3", "DI4", "PI1", "PI2", "PI3", "ADM",
    ]
    .map(|m| format!("{m:?}"))
    .join(", ");
    let text = format!(
        "schema = \"handsim-task-1\"\nmodel = {:?}\n[[edits]]\nfix_controls = {{ value = 0.0, controls = [{muscles}] }}\n[[edits]]\nadd_contact_geometry = {{ name = \"ball\", body = \"proximal_phalanx2\", location = [0, -0.02, 0], shape.sphere = {{ radius = \"5 cm\" }} }}\n[[edits]]\nadd_skin = {{ segments = [{{ body = \"middle_phalanx2\", radius = \"8 mm\" }}] }}\n[initial_posture]\ngrasp = {{ against = \"ball\", fingers = [{{ name = \"index\",\n  coordinates = [\"pip2_flexion\"] }}] }}\n",
        model.display().to_string()
    );
    let dir = std::env::temp_dir().join(format!("handsim-grasp-buried-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("buried.toml");
    std::fs::write(&file, text).unwrap();
    let mut task = apply(&file, "buried");
    let report = solve_grasp(&mut task).unwrap().unwrap();
    let j = report.joints().next().unwrap();
    assert_eq!(j.stop, JointStop::TooDeepAtRangeStart);
    assert_eq!(j.contact, SegmentContact::TooDeep);
    assert!(j.penetration > 0.01, "{}", j.penetration);
    let e = report.check().expect_err("buried");
    assert_eq!(e.kind, ErrorKind::Geometry);
    let message = e.to_string();
    assert!(
        message.starts_with(&format!("{}:11:", file.display())),
        "{message}"
    );
    assert!(
        message.contains("middle_phalanx2 (pip2_flexion)"),
        "{message}"
    );
    assert!(
        message.contains("initial_posture.grasp.fingers[0].coordinates[0]"),
        "{message}"
    );
}
