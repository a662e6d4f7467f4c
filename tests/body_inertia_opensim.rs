//! OpenSim 4.6's handling of inertias no rigid body can have, and of massless bodies with an
//! inertia (behaviour 64), on handsim's own `tests/reference/invalid_inertia/invalid_inertia.osim`
//! (reference: `tools/oracle/invalid_inertia.py` → `invalid_inertia.json`, setup
//! `invalid_inertia.setup.json`).
//!
//! A new user's model of fingers grasping a cylinder stopped at Simbody's check "Diagonals of an
//! Inertia matrix must satisfy the triangle inequality" (inertias such as 8.5, 50, 8.5) while
//! OpenSim 4.6 loads and simulates it: its release Simbody does not check, so the inertia is
//! used as written. handsim's Simbody checks inside `realizeTopology`, so handsim now takes
//! OpenSim's own fallback for a refused inertia (`Body::getInertia`'s catch branch: a sphere
//! with `|(Ixx, Iyy, Izz)|/√3` on the diagonal) and warns with the body's name and line; a
//! massless body's inertia is reset to zero, as OpenSim does (with its warning).
//!
//! Checked: the reader's warnings (body, line, what is wrong); OpenSim's release inertias (the
//! unphysical ones as written — the departure, behaviour 64) and its fallback spheres, which are
//! what handsim simulates; and a 0.5 s swinging run of OpenSim with those spheres —
//! every OpenSim state's derivatives to 1e-9 relative, handsim's own RK-Merson trajectory within
//! 1e-4 of each state's range (`support::muscle_forward_check`, no muscles).

mod support {
    pub mod muscle_forward_check;
}

use handsim::dynamics::ForwardSetup;
use handsim_testdata::nums;
use serde_json::Value;
use support::muscle_forward_check::check_variant;

fn dir() -> std::path::PathBuf {
    handsim_testdata::repo_root().join("tests/reference/invalid_inertia")
}

fn reference() -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir().join("invalid_inertia.json")).unwrap())
        .unwrap()
}

/// The 1-based line of the first line of `path` containing `needle`.
fn line_of(path: &std::path::Path, needle: &str) -> u32 {
    let text = std::fs::read_to_string(path).unwrap();
    let i = text.lines().position(|l| l.contains(needle)).unwrap();
    u32::try_from(i + 1).unwrap()
}

#[test]
fn reader_warns_with_the_body_and_its_line() {
    let path = dir().join("invalid_inertia.osim");
    let report = handsim::osim::read(&path, &Default::default()).unwrap();
    let find = |body: &str| {
        report
            .warnings
            .iter()
            .find(|w| w.message.contains(&format!("Body {body:?}")))
            .unwrap_or_else(|| panic!("no warning for {body}: {:?}", report.warnings))
    };
    let b = find("b");
    assert!(b.message.contains("triangle inequality"), "{}", b.message);
    assert_eq!(
        b.pos.unwrap().line,
        line_of(&path, "<inertia>8.5 50 8.5"),
        "{b:?}"
    );
    let c = find("c");
    assert!(c.message.contains("massless"), "{}", c.message);
    assert_eq!(c.pos.unwrap().line, line_of(&path, "<Body name=\"c\">"));
    let d = find("d");
    assert!(d.message.contains("product of inertia"), "{}", d.message);
}

#[test]
fn simulated_inertias_are_opensims_fallbacks() {
    let r = reference();
    let report =
        handsim::osim::read(dir().join("invalid_inertia.osim"), &Default::default()).unwrap();
    for body in &report.model.bodies {
        let ours = handsim::osim::body_inertia::opensim_inertia(body.mass, &body.inertia);
        assert_eq!(
            ours.to_vec(),
            nums(&r["fallback_inertias"][&body.name]),
            "{}",
            body.name
        );
        // the release OpenSim keeps the file's unphysical inertias; the massless one is zeroed
        let release = nums(&r["inertias"][&body.name]);
        if body.name == "c" {
            assert_eq!(release, vec![0.0; 6]);
        } else {
            assert_eq!(release, body.inertia.to_vec(), "{}", body.name);
        }
    }
}

#[test]
fn refused_inertias_simulate_as_opensims_fallback() {
    let r = reference();
    let setup = ForwardSetup::from_file(dir().join("invalid_inertia.setup.json")).unwrap();
    // reads the model next to the setup and applies its initial values and speeds
    let run = setup.prepare(&dir()).unwrap();
    check_variant("invalid_inertia", &r["variants"]["spheres"], &run);
}
