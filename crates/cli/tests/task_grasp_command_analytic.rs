//! `handsim task grasp`: on the demo task (`tasks/hand-grip.toml`, our hand) every segment of
//! the JSON report touches within the task's bounds (0.5 mm target, 1 mm max); a task without a
//! grasp and a missing file are errors (exit 2, message on stderr).

use std::process::Command;

fn handsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_handsim"))
        .args(args)
        .output()
        .expect("run handsim")
}

#[test]
fn the_demo_grasp_touches_with_every_segment() {
    let task = handsim_testdata::repo_root().join("tasks/hand-grip.toml");
    let out = handsim(&["task", "grasp", task.to_str().unwrap(), "--json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON report");
    assert_eq!(report["against"], "dynamometer_surface");
    let max = report["max_penetration"].as_f64().unwrap();
    let mut segments = 0;
    for finger in report["fingers"].as_array().unwrap() {
        for j in finger["joints"].as_array().unwrap() {
            segments += 1;
            assert_eq!(j["contact"], "touching", "{j}");
            let p = j["penetration"].as_f64().unwrap();
            assert!((0.0..=max).contains(&p), "{j}");
        }
    }
    assert_eq!(segments, 12);
}

#[test]
fn a_task_without_a_grasp_and_a_missing_file_are_errors() {
    let dir = std::env::temp_dir().join(format!("handsim-task-grasp-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = handsim_testdata::repo_root().join("models/hand/hand.osim");
    let file = dir.join("no_grasp.toml");
    std::fs::write(
        &file,
        format!(
            "schema = \"handsim-task-1\"\nmodel = {:?}\n[[edits]]\nfix_controls = {{ value = 0.0, controls = [\"FDSI\", \"FDSM\", \"FDSR\", \"FDSL\", \"FDPI\", \"FDPM\", \"FDPR\", \"FDPL\", \"EDCI\", \"EDCM\", \"EDCR\", \"EDCL\", \"EIP\", \"EDM\", \"FCR\", \"FCU\", \"ECRL\", \"ECRB\", \"ECU\", \"LUMI\", \"LUMM\", \"LUMR\", \"LUML\", \"DI1\", \"DI2\", \"DI3\", \"DI4\", \"PI1\", \"PI2\", \"PI3\", \"ADM\"] }}\n",
            model.display().to_string()
        ),
    )
    .unwrap();
    let out = handsim(&["task", "grasp", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("has no [initial_posture] grasp"),
        "{stderr}"
    );
    let out = handsim(&["task", "grasp", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: "));
}
