//! Every shipped task file loads and applies to ARMS (skipped loudly without the shared models).

use std::path::PathBuf;

use handsim_tasks::{apply_task, load_task, ApplyOptions, ControlValue};

fn tasks_dir() -> PathBuf {
    handsim_testdata::repo_root().join("tasks")
}

fn apply(file: &str) -> Option<handsim_tasks::AppliedTask> {
    if handsim_testdata::shared_model("arms/Hand_Wrist_Model_for_development.osim").is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); {file} not applied");
        return None;
    }
    let task = load_task(&tasks_dir().join(file)).unwrap_or_else(|e| panic!("{e}"));
    let out =
        std::env::temp_dir().join(format!("handsim-tasks-test-{}-{file}", std::process::id()));
    let applied = apply_task(
        &task,
        &ApplyOptions {
            mesh_folder: out,
            kinematics: None,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    Some(applied)
}

#[test]
fn arms_grip_applies_with_the_papers_counts() {
    let Some(a) = apply("arms-grip.toml") else {
        return;
    };
    let m = &a.model;
    assert_eq!(m.muscles().count(), 38);
    assert_eq!(a.parameters.controls.len(), 15);
    assert_eq!(a.controls.free_count(), 15);
    assert_eq!(a.controls.fixed_muscle_count(), 14);
    let fixed_ok = a.controls.controls.iter().all(|c| match c.value {
        ControlValue::Fixed(v) => v == 1.0,
        _ => true,
    });
    assert!(fixed_ok);
    assert!(m.body_index("dynamometer").is_some());
    let weld = m.joint_index("dynamometer_weld").expect("weld");
    assert_eq!(
        m.base_frame(m.joints[weld].child),
        handsim_osim::FrameRef::Body(m.body_index("dynamometer").unwrap())
    );
    let skins = m
        .contact_geometry
        .iter()
        .filter(|g| g.name.starts_with("skin_"))
        .count();
    assert_eq!(skins, 12);
    for c in ["cmc_flexion", "cmc_abduction", "mp_flexion", "ip_flexion"] {
        assert!(
            m.coordinates[m.coordinate_index(c).unwrap()].locked,
            "{c} locked"
        );
    }
    let flex = m.coordinates[m.coordinate_index("flexion").unwrap()].default_value;
    assert!((flex - (-35f64).to_radians()).abs() < 1e-15);
    assert_eq!(a.simulation.final_time, 0.15);
    assert_eq!(a.outputs.len(), 2);
    assert_eq!(a.objective.len(), 3);
    // Fixed intrinsic muscles start at activation 1.
    let lumi = m.force_index("LUMI").unwrap();
    if let handsim_osim::ForceKind::Millard2012(mu) = &m.forces[lumi].kind {
        assert_eq!(mu.default_activation, 1.0);
    }
    for p in &a.generated_meshes {
        assert!(p.is_file(), "{}", p.display());
    }
}

#[test]
fn wrist_variants_extend_the_base_and_override_the_posture() {
    for (file, flex, dev) in [
        ("arms-grip-flexion.toml", -20.0, 7.0),
        ("arms-grip-extension.toml", -50.0, 7.0),
        ("arms-grip-radial.toml", -35.0, -8.0),
        ("arms-grip-ulnar.toml", -35.0, 22.0),
        ("arms-grip-neutral.toml", 0.0, 0.0),
        ("arms-grip-flexed.toml", 35.0, 7.0),
    ] {
        let Some(a) = apply(file) else { return };
        let m = &a.model;
        let f = m.coordinates[m.coordinate_index("flexion").unwrap()].default_value;
        let d = m.coordinates[m.coordinate_index("deviation").unwrap()].default_value;
        assert!((f - f64::to_radians(flex)).abs() < 1e-15, "{file}");
        assert!((d - f64::to_radians(dev)).abs() < 1e-15, "{file}");
        assert_eq!(m.muscles().count(), 38, "{file}");
        assert_eq!(a.parameters.controls.len(), 15, "{file}");
    }
}

/// A stand-in for the simulator: the pinch body's pose is a fixed made-up value.
struct FakeKinematics;

impl handsim_tasks::TaskKinematics for FakeKinematics {
    fn muscle_tendon_lengths(
        &self,
        _: &handsim_osim::Model,
        _: &handsim_tasks::Posture,
        m: &[usize],
    ) -> Result<Vec<f64>, String> {
        Ok(vec![0.2; m.len()])
    }
    fn frame_pose_in_ground(
        &self,
        _: &handsim_osim::Model,
        _: &handsim_tasks::Posture,
        _: handsim_osim::FrameRef,
    ) -> Result<([f64; 3], [f64; 3]), String> {
        Ok(([0.3, -0.2, 0.1], [0.1, 0.2, 0.3]))
    }
}

#[test]
fn arms_pinch_needs_the_simulator_and_applies_with_it() {
    if handsim_testdata::shared_model("arms/Hand_Wrist_Model_for_development.osim").is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS)");
        return;
    }
    let task = load_task(&tasks_dir().join("arms-pinch.toml")).unwrap();
    let out = std::env::temp_dir().join(format!("handsim-pinch-{}", std::process::id()));
    let e = apply_task(
        &task,
        &ApplyOptions {
            mesh_folder: out.clone(),
            kinematics: None,
        },
    )
    .unwrap_err();
    assert_eq!(e.kind, handsim_tasks::ErrorKind::NeedsSimulator, "{e}");
    let a = apply_task(
        &task,
        &ApplyOptions {
            mesh_folder: out,
            kinematics: Some(&FakeKinematics),
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a.model.muscles().count(), 43 - 28);
    assert_eq!(a.parameters.controls.len(), 15);
    assert!(a.model.constraints.iter().any(|c| c.name == "pinch_hold"));
    assert_eq!(a.objective.len(), 4);
}

#[test]
fn arms_grip_contact_is_one_force_per_skin_pair() {
    let Some(a) = apply("arms-grip.toml") else {
        return;
    };
    let m = &a.model;
    let dyn_surface = m
        .contact_geometry
        .iter()
        .position(|g| g.name == "dynamometer_surface")
        .unwrap();
    let pairs: Vec<&handsim_osim::Force> = m
        .forces
        .iter()
        .filter(|f| f.name.starts_with("grip_contact_skin_"))
        .collect();
    assert_eq!(pairs.len(), 12);
    assert!(m.force_index("grip_contact").is_none());
    for f in &pairs {
        let handsim_osim::ForceKind::ElasticFoundation(c) = &f.kind else {
            panic!("{} is not an ElasticFoundationForce", f.name)
        };
        let geometry: Vec<usize> = c
            .parameters
            .iter()
            .flat_map(|p| p.geometry.clone())
            .collect();
        assert_eq!(geometry.len(), 2, "{}", f.name);
        assert!(geometry.contains(&dyn_surface), "{}", f.name);
        let skin = &m.contact_geometry[geometry[1]].name;
        assert_eq!(f.name, format!("grip_contact_{skin}"));
    }
    let contact = a.outputs.iter().find(|o| o.name == "grip_contact").unwrap();
    let handsim_tasks::OutputKind::ContactNormal {
        against,
        geometry,
        groups,
    } = &contact.kind
    else {
        panic!("grip_contact is not a contact_normal output")
    };
    assert_eq!(*against, dyn_surface);
    assert_eq!(geometry.len(), 8);
    for s in geometry {
        assert_eq!(s.forces.len(), 1);
        let name = &m.forces[s.forces[0]].name;
        assert_eq!(
            *name,
            format!("grip_contact_{}", m.contact_geometry[s.geometry].name)
        );
    }
    let names: Vec<&str> = groups.iter().map(|g| g.0.as_str()).collect();
    assert_eq!(names, ["index", "little", "middle", "ring"]);
}
