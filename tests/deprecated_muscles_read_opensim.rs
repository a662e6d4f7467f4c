//! The typed reader and writer on the deprecated SIMM muscles, against what OpenSim 4.6 read from
//! the same text (the synthetic models `tools/oracle/schutte_muscle.py` and
//! `tools/oracle/delp_muscle.py` wrote, kept in their references under `osim`).
//!
//! * Every property and curve equals OpenSim's after reading; a curve is `Some` exactly when
//!   OpenSim says the file stated it (Schutte: behaviour 63 hangs on it; Delp: the 4.x named form
//!   is not read, behaviour 66).
//! * Writing the typed model and reading it back gives the same typed model (absent curves stay
//!   absent, so the exponential passive curve survives a round trip).

use handsim::forces::{delp_parameters, schutte_parameters};
use handsim::osim::{ForceKind, Function};
use handsim_testdata::{num_at as num, nums};
use serde_json::Value;

fn reference(rel: &str, script: &str) -> Value {
    handsim_testdata::reference_json(rel, script)
}

fn curve_matches(ours: &Option<Function>, theirs: &Value, what: &str) {
    let stated = theirs["stated"].as_bool().unwrap();
    assert_eq!(ours.is_some(), stated, "{what}: stated");
    if let Some(f) = ours {
        let want = Function::simm_spline(nums(&theirs["x"]), nums(&theirs["y"])).unwrap();
        assert_eq!(f, &want, "{what}");
    }
}

fn read(text: &str) -> handsim::osim::Model {
    handsim::osim::read_str(text, "synthetic.osim", &Default::default())
        .unwrap()
        .model
}

fn round_trip(m: &handsim::osim::Model) {
    let text = handsim::osim::to_xml_string(m);
    let again = read(&text);
    assert_eq!(&again.forces, &m.forces, "write → read changes the forces");
}

#[test]
fn schutte_properties_and_curves_read_as_opensim() {
    let r = reference("muscle_schutte/schutte1993.json", "schutte_muscle.py");
    let synthetic = &r["models"][0];
    assert_eq!(synthetic["model"], "synthetic");
    let m = read(synthetic["osim"].as_str().unwrap());
    let mut n = 0;
    for f in &m.forces {
        let ForceKind::Schutte1993(s) = &f.kind else {
            panic!("{} is a {}", f.name, f.type_name())
        };
        let p = &synthetic["params"][&f.name];
        let ours = schutte_parameters(s);
        for (key, v) in [
            ("max_isometric_force", ours.max_isometric_force),
            ("optimal_fiber_length", ours.optimal_fiber_length),
            ("tendon_slack_length", ours.tendon_slack_length),
            (
                "pennation_angle_at_optimal",
                ours.pennation_angle_at_optimal,
            ),
            ("max_contraction_velocity", ours.max_contraction_velocity),
            ("time_scale", ours.time_scale),
            ("activation1", ours.activation1),
            ("activation2", ours.activation2),
            ("damping", ours.damping),
        ] {
            assert_eq!(v, num(p, key), "{} {key}", f.name);
        }
        assert_eq!(s.muscle.min_control, num(p, "min_control"), "{}", f.name);
        curve_matches(
            &s.tendon_force_length_curve,
            &p["tendon_force_length_curve"],
            &f.name,
        );
        curve_matches(
            &s.active_force_length_curve,
            &p["active_force_length_curve"],
            &f.name,
        );
        curve_matches(
            &s.passive_force_length_curve,
            &p["passive_force_length_curve"],
            &f.name,
        );
        n += 1;
    }
    assert_eq!(n, 3);
    round_trip(&m);
}

#[test]
fn delp_properties_and_curves_read_as_opensim() {
    let r = reference("muscle_delp/delp1990.json", "delp_muscle.py");
    let synthetic = &r["models"][0];
    let m = read(synthetic["osim"].as_str().unwrap());
    let mut n = 0;
    for f in &m.forces {
        let ForceKind::Delp1990(d) = &f.kind else {
            panic!("{} is a {}", f.name, f.type_name())
        };
        let p = &synthetic["params"][&f.name];
        let ours = delp_parameters(d);
        for (key, v) in [
            ("max_isometric_force", ours.max_isometric_force),
            ("optimal_fiber_length", ours.optimal_fiber_length),
            ("tendon_slack_length", ours.tendon_slack_length),
            (
                "pennation_angle_at_optimal",
                ours.pennation_angle_at_optimal,
            ),
            ("max_contraction_velocity", ours.max_contraction_velocity),
            ("time_scale", ours.time_scale),
            ("activation1", ours.activation1),
            ("activation2", ours.activation2),
            ("mass", ours.mass),
        ] {
            assert_eq!(v, num(p, key), "{} {key}", f.name);
        }
        curve_matches(
            &d.tendon_force_length_curve,
            &p["tendon_force_length_curve"],
            &f.name,
        );
        curve_matches(
            &d.active_force_length_curve,
            &p["active_force_length_curve"],
            &f.name,
        );
        curve_matches(
            &d.passive_force_length_curve,
            &p["passive_force_length_curve"],
            &f.name,
        );
        curve_matches(&d.force_velocity_curve, &p["force_velocity_curve"], &f.name);
        n += 1;
    }
    assert_eq!(n, 4);
    round_trip(&m);
}

/// OpenSim's own wrist model (25 Schutte muscles), when `HANDSIM_OPENSIM_MODELS` points at a
/// checkout of opensim-org/opensim-models: every muscle reads as OpenSim read it.
#[test]
fn wrist_model_muscles_read_as_opensim() {
    let Some(root) = std::env::var_os("HANDSIM_OPENSIM_MODELS") else {
        eprintln!("SKIP: HANDSIM_OPENSIM_MODELS not set (a checkout of opensim-org/opensim-models); test not run");
        return;
    };
    let path = std::path::Path::new(&root).join("Models/WristModel/wrist.osim");
    if !path.exists() {
        eprintln!("SKIP: {} not found; test not run", path.display());
        return;
    }
    let r = reference("muscle_schutte/schutte1993.json", "schutte_muscle.py");
    let wrist = r["models"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["model"] == "opensim-models/Models/WristModel/wrist.osim")
        .expect("the reference has the wrist entry");
    let m = handsim::osim::read(&path, &Default::default())
        .unwrap()
        .model;
    let mut n = 0;
    for f in &m.forces {
        let ForceKind::Schutte1993(s) = &f.kind else {
            continue;
        };
        let p = &wrist["params"][&f.name];
        assert_eq!(s.damping, num(p, "damping"), "{}", f.name);
        assert_eq!(s.muscle.tendon_slack_length, num(p, "tendon_slack_length"));
        curve_matches(
            &s.tendon_force_length_curve,
            &p["tendon_force_length_curve"],
            &f.name,
        );
        curve_matches(
            &s.active_force_length_curve,
            &p["active_force_length_curve"],
            &f.name,
        );
        curve_matches(
            &s.passive_force_length_curve,
            &p["passive_force_length_curve"],
            &f.name,
        );
        n += 1;
    }
    assert_eq!(n, 25);
}
