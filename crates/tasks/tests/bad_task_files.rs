//! Bad task files give located errors (file:line:column: key path: message).

use std::path::PathBuf;

use handsim_tasks::{apply_task, load_task, ApplyOptions, ErrorKind};

fn write(name: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsim-bad-tasks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

const HEAD: &str =
    "schema = \"handsim-task-1\"\nmodel = \"arms/Hand_Wrist_Model_for_development.osim\"\n";

fn have_arms() -> bool {
    let ok = handsim_testdata::shared_model("arms/Hand_Wrist_Model_for_development.osim").is_some();
    if !ok {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS)");
    }
    ok
}

fn apply_err(name: &str, body: &str) -> (handsim_tasks::TaskError, PathBuf) {
    let p = write(name, body);
    let task = load_task(&p).unwrap_or_else(|e| panic!("{e}"));
    let out = p.with_extension("meshes");
    let e = apply_task(
        &task,
        &ApplyOptions {
            mesh_folder: out,
            kinematics: None,
        },
    )
    .expect_err("must fail");
    (e, p)
}

#[test]
fn unknown_key_is_located() {
    let p = write("unknown_key.toml", "schema = \"handsim-task-1\"\nmodel = \"x.osim\"\n[simulation]\nfinal_time = 0.15\nfinal_tme = 1\n");
    let e = load_task(&p).expect_err("unknown key");
    assert_eq!(e.kind, ErrorKind::Schema);
    let loc = e.location.clone().unwrap();
    assert_eq!(
        (loc.line, loc.column, loc.key.as_str()),
        (5, 1, "simulation.final_tme")
    );
    assert!(
        e.to_string().starts_with(&format!(
            "{}:5:1: simulation.final_tme: unknown field `final_tme`",
            p.display()
        )),
        "{e}"
    );
}

#[test]
fn unknown_muscle_names_edit_line_and_suggests() {
    if !have_arms() {
        return;
    }
    let (e, p) = apply_err(
        "unknown_muscle.toml",
        &format!("{HEAD}[[edits]]\nremove_muscles = [\"APB\", \"OPX\"]\n"),
    );
    assert_eq!(e.kind, ErrorKind::UnknownName);
    assert_eq!(
        e.to_string(),
        format!("{}:4:26: edits[0].remove_muscles[1]: remove_muscles: model \"Hand_Wrist_Model\" has no muscle \"OPX\"; did you mean \"OPP\"?", p.display())
    );
}

#[test]
fn unknown_coordinate_is_located() {
    if !have_arms() {
        return;
    }
    let (e, p) = apply_err(
        "unknown_coordinate.toml",
        &format!("{HEAD}[[edits]]\nlock = [\"cmc_flexon\"]\n"),
    );
    assert_eq!(
        e.to_string(),
        format!("{}:4:9: edits[0].lock[0]: lock: model \"Hand_Wrist_Model\" has no coordinate \"cmc_flexon\"; did you mean \"cmc_flexion\"?", p.display())
    );
}

#[test]
fn weld_to_missing_body_is_located() {
    if !have_arms() {
        return;
    }
    let body = format!("{HEAD}[[edits]]\nadd_body = {{ name = \"d\" }}\n[[edits]]\nadd_weld = {{ name = \"w\", parent = \"thirdmcc\", child = \"d\" }}\n");
    let (e, p) = apply_err("missing_body.toml", &body);
    assert_eq!(
        e.to_string(),
        format!("{}:6:35: edits[1].add_weld.parent: add_weld: model \"Hand_Wrist_Model\" has no body \"thirdmcc\"; did you mean \"thirdmc\"?", p.display())
    );
}

#[test]
fn bad_units_are_located() {
    if !have_arms() {
        return;
    }
    let (e, p) = apply_err(
        "bad_unit.toml",
        &format!("{HEAD}[initial_posture]\nflexion = \"35 mm\"\n"),
    );
    assert_eq!(e.kind, ErrorKind::Unit);
    assert_eq!(
        e.to_string(),
        format!("{}:4:11: initial_posture.flexion: unit \"mm\" in \"35 mm\" is not allowed here: expected an angle (bare numbers are degrees; units deg, rad)", p.display())
    );
}

#[test]
fn skin_inside_the_bone_is_refused() {
    if !have_arms() {
        return;
    }
    let body = format!("{HEAD}[[edits]]\nadd_contact_geometry = {{ name = \"pea\", body = \"3proxph\", location = [0.0008, -0.0221, 0.0031], shape.sphere = {{ radius = \"1 mm\" }} }}\n");
    let (e, _) = apply_err("inside_bone.toml", &body);
    assert_eq!(e.kind, ErrorKind::Geometry, "{e}");
    assert!(
        e.to_string()
            .contains("lies inside bone mesh \"3proxph.vtp\""),
        "{e}"
    );
}

#[test]
fn editing_the_posture_line_changes_the_model() {
    if !have_arms() {
        return;
    }
    let grip = handsim_testdata::repo_root().join("tasks/arms-grip.toml");
    let text = std::fs::read_to_string(&grip)
        .unwrap()
        .replace("flexion = -35.0", "flexion = -20.0");
    let dir = std::env::temp_dir().join(format!("handsim-edit-posture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("arms-grip.toml");
    std::fs::write(&p, text).unwrap();
    let task = load_task(&p).unwrap();
    let a = apply_task(
        &task,
        &ApplyOptions {
            mesh_folder: dir.join("meshes"),
            kinematics: None,
        },
    )
    .unwrap();
    let c = a.model.coordinate_index("flexion").unwrap();
    assert!((a.model.coordinates[c].default_value - (-20f64).to_radians()).abs() < 1e-15);
    match &a.objective[1] {
        handsim_tasks::Term::MeanAbsChange { reference, .. } => {
            assert!((reference - (-20f64).to_radians()).abs() < 1e-15)
        }
        t => panic!("{t:?}"),
    }
}

/// A task on our own hand model (no shared models needed) whose `grasp` is `grasp`.
fn hand_grasp_task(grasp: &str) -> String {
    const HAND_MUSCLES: &str = "\"FDSI\", \"FDSM\", \"FDSR\", \"FDSL\", \"FDPI\", \"FDPM\", \"FDPR\", \"FDPL\", \"EDCI\", \"EDCM\", \"EDCR\", \"EDCL\", \"EIP\", \"EDM\", \"FCR\", \"FCU\", \"ECRL\", \"ECRB\", \"ECU\", \"LUMI\", \"LUMM\", \"LUMR\", \"LUML\", \"DI1\", \"DI2\", \"DI3\", \"DI4\", \"PI1\", \"PI2\", \"PI3\", \"ADM\"";
    let model = handsim_testdata::repo_root().join("models/hand/hand.osim");
    format!(
        "schema = \"handsim-task-1\"\nmodel = {:?}\n[[edits]]\nadd_body = {{ name = \"d\" }}\n[[edits]]\nadd_weld = {{ name = \"w\", parent = \"metacarpal3\", child = \"d\" }}\n[[edits]]\nadd_contact_geometry = {{ name = \"handle\", body = \"d\", location = [0.04, -0.07, 0], shape.sphere = {{ radius = \"2 cm\" }} }}\n[[edits]]\nadd_skin = {{ segments = [{{ body = \"proximal_phalanx2\", radius = \"9 mm\" }}] }}\n[[edits]]\nfix_controls = {{ value = 0.0, controls = [{HAND_MUSCLES}] }}\n[initial_posture]\nwrist_flexion = 10\n{grasp}\n",
        model.display().to_string()
    )
}

#[test]
fn grasp_names_are_checked_and_located() {
    let cases = [
        (
            "grasp = { against = \"handel\", fingers = [{ name = \"index\", coordinates = [\"mcp2_flexion\"] }] }",
            ErrorKind::UnknownName,
            "initial_posture.grasp.against: grasp: model",
            "did you mean \"handle\"?",
        ),
        (
            "grasp = { against = \"handle\", fingers = [{ name = \"index\", coordinates = [\"mcp2_flexon\"] }] }",
            ErrorKind::UnknownName,
            "initial_posture.grasp.fingers[0].coordinates[0]: grasp: model",
            "did you mean \"mcp2_flexion\"?",
        ),
        (
            "grasp = { against = \"handle\", fingers = [{ name = \"index\", coordinates = [\"mcp2_flexion\", \"pip2_flexion\"] }] }",
            ErrorKind::InvalidValue,
            "initial_posture.grasp.fingers[0].coordinates[1]: grasp: coordinate \"pip2_flexion\" moves body \"middle_phalanx2\"",
            "which has no contact geometry",
        ),
        (
            "grasp = { against = \"handle\", target_penetration = \"0.5 deg\", fingers = [{ name = \"index\", coordinates = [\"mcp2_flexion\"] }] }",
            ErrorKind::Unit,
            "initial_posture.grasp.target_penetration",
            "expected a length",
        ),
    ];
    for (i, (grasp, kind, at, message)) in cases.into_iter().enumerate() {
        let (e, p) = apply_err(&format!("grasp_{i}.toml"), &hand_grasp_task(grasp));
        let text = e.to_string();
        assert_eq!(e.kind, kind, "{text}");
        assert!(text.starts_with(&format!("{}:", p.display())), "{text}");
        assert!(text.contains(at), "{text}");
        assert!(text.contains(message), "{text}");
    }
    // A misspelt key of `grasp` is a schema error when the file is read.
    let p = write(
        "grasp_key.toml",
        &hand_grasp_task("grasp = { against = \"handle\", finger = [] }"),
    );
    let e = load_task(&p).expect_err("unknown key");
    assert_eq!(e.kind, ErrorKind::Schema, "{e}");
    assert!(
        e.to_string()
            .contains("initial_posture.grasp.finger: unknown field `finger`"),
        "{e}"
    );
}

#[test]
fn a_good_grasp_is_typed_with_its_defaults() {
    let p = write(
        "grasp_ok.toml",
        &hand_grasp_task(
            "grasp = { against = \"handle\", fingers = [{ name = \"index\", coordinates = [\"mcp2_flexion\"] }] }",
        ),
    );
    let task = load_task(&p).unwrap_or_else(|e| panic!("{e}"));
    let a = apply_task(
        &task,
        &ApplyOptions {
            mesh_folder: p.with_extension("meshes"),
            kinematics: None,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let g = a.grasp.expect("plan");
    assert_eq!(
        g.target_penetration,
        handsim_tasks::DEFAULT_TARGET_PENETRATION
    );
    assert_eq!(g.tolerance, handsim_tasks::DEFAULT_GRASP_TOLERANCE);
    assert_eq!(g.max_penetration, 2.0 * g.target_penetration);
    assert_eq!(g.fingers[0].joints[0].body, "proximal_phalanx2");
    // The coordinates of [initial_posture] are still applied next to `grasp`.
    let wf = a.model.coordinate_index("wrist_flexion").unwrap();
    assert!((a.model.coordinates[wf].default_value - 10f64.to_radians()).abs() < 1e-15);
}
