//! Runs the built `handsim` binary: `inverse-dynamics` and `static-opt` on arm26 write
//! OpenSim's files (same headers and labels as OpenSim 4.6's InverseDynamicsTool and
//! StaticOptimization; values as the library tests `tests/inverse_dynamics_opensim.rs` and
//! `tests/static_optimization_opensim.rs` check them), and report an unreadable reserves file
//! with its name.

use std::path::PathBuf;
use std::process::{Command, Output};

fn arm26() -> Option<PathBuf> {
    handsim_testdata::shared_model("opensim-models/arm26.osim")
}

fn reference(sub: &str) -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference"
    ))
    .join(sub)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("handsim-inverse-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn handsim(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handsim"))
        .args(args)
        .output()
        .expect("run handsim")
}

/// The header through the column labels.
fn header(text: &str) -> &str {
    let end = text.find("endheader\n").unwrap() + "endheader\n".len();
    &text[..end + text[end..].find('\n').unwrap() + 1]
}

/// Largest |difference| between two files' numbers after their headers.
fn max_difference(a: &str, b: &str) -> f64 {
    let numbers = |t: &str| -> Vec<f64> {
        t[header(t).len()..]
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let (x, y) = (numbers(a), numbers(b));
    assert_eq!(x.len(), y.len());
    x.iter()
        .zip(&y)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

#[test]
fn inverse_dynamics_writes_opensim_file() {
    let Some(model) = arm26() else {
        return;
    };
    let out = scratch("id");
    let o = handsim(&[
        "inverse-dynamics".as_ref(),
        "--model".as_ref(),
        model.as_os_str(),
        "--coordinates".as_ref(),
        reference("inverse_dynamics/arm26_motion.mot").as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--output-file".as_ref(),
        "arm26_id.sto".as_ref(),
        "--precision".as_ref(),
        "17".as_ref(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ours = std::fs::read_to_string(out.join("arm26_id.sto")).unwrap();
    let theirs = std::fs::read_to_string(reference("inverse_dynamics/arm26_id.sto")).unwrap();
    assert_eq!(header(&ours), header(&theirs));
    let d = max_difference(&ours, &theirs);
    assert!(d <= 1e-12, "largest difference {d} N·m");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn static_opt_writes_opensim_files_with_reserves() {
    let Some(model) = arm26() else {
        return;
    };
    let out = scratch("so");
    let o = handsim(&[
        "static-opt".as_ref(),
        "--model".as_ref(),
        model.as_os_str(),
        "--coordinates".as_ref(),
        reference("inverse_dynamics/arm26_motion.mot").as_os_str(),
        "--reserves".as_ref(),
        reference("static_optimization/arm26_reserves.xml").as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--name".as_ref(),
        "arm26_so_reserves".as_ref(),
        "--precision".as_ref(),
        "17".as_ref(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "arm26_so_reserves_StaticOptimization_activation.sto",
        "arm26_so_reserves_StaticOptimization_force.sto",
    ] {
        let ours = std::fs::read_to_string(out.join(f)).expect(f);
        let theirs = std::fs::read_to_string(reference("static_optimization").join(f)).unwrap();
        assert_eq!(header(&ours), header(&theirs), "{f}");
    }
    // the reserves' activations (IPOPT run at criterion 1e-10): see the library test
    let f = "arm26_so_reserves_StaticOptimization_activation.sto";
    let ours = std::fs::read_to_string(out.join(f)).unwrap();
    let theirs = std::fs::read_to_string(reference("static_optimization").join(f)).unwrap();
    let d = max_difference(&ours, &theirs);
    assert!(d <= 1e-3, "largest activation difference {d}");

    let bad = handsim(&[
        "static-opt".as_ref(),
        "--model".as_ref(),
        model.as_os_str(),
        "--coordinates".as_ref(),
        reference("inverse_dynamics/arm26_motion.mot").as_os_str(),
        "--reserves".as_ref(),
        "no_such_reserves.xml".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("no_such_reserves.xml"), "{stderr}");
    let _ = std::fs::remove_dir_all(&out);
}
