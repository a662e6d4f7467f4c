//! `handsim study` and `handsim plot` on the tiny finger task (`models/finger/finger-push.toml`,
//! 10 ms, no contact): a sharded study merged equals the unsharded one (wall times masked);
//! `runs.csv` and `summary.json` hold the task's fields; an existing folder is refused without
//! `--resume` and kept with it; `--postures all` runs every variant into its own folder; `plot`
//! writes the figures as SVG.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn handsim(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_handsim"))
        .args(args)
        .output()
        .expect("run handsim");
    out
}

fn ok(args: &[&str]) -> String {
    let out = handsim(args);
    assert!(
        out.status.success(),
        "handsim {args:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsim-study-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn task() -> String {
    handsim_testdata::repo_root()
        .join("models/finger/finger-push.toml")
        .display()
        .to_string()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{p:?}: {e}"))
}

/// runs.csv without its wall_time_s column, and summary.json without wall_time_s.
fn masked(dir: &Path) -> (String, serde_json::Value) {
    let csv = read(&dir.join("runs.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let wall = header.iter().position(|h| *h == "wall_time_s").unwrap();
    let rows: Vec<String> = csv
        .lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(wall);
            f.join(",")
        })
        .collect();
    let mut summary: serde_json::Value =
        serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    summary.as_object_mut().unwrap().remove("wall_time_s");
    (rows.join("\n"), summary)
}

const BUDGET: &str = "6";

#[test]
fn study_shards_merge_to_the_whole_study_and_plot_draws_it() {
    let task = task();
    let whole = scratch("whole");
    let stdout = ok(&[
        "study",
        &task,
        "--max-evaluations",
        BUDGET,
        "--threads",
        "2",
        "--out",
        s(&whole),
    ]);
    assert!(stdout.contains("2 runs"), "{stdout}");

    // Fields: the task's defaults (2 runs, sa, seed 7) and metrics.
    let csv = read(&whole.join("runs.csv"));
    let header = csv.lines().next().unwrap();
    for col in [
        "run",
        "seed",
        "objective",
        "force_N",
        "base_force_N.palmar",
        "base_force_N.proximal",
        "status_failed",
        "wrist_drift_deg.mcp_flexion",
        "FDP",
        "FDS",
        "EDC",
        "LUM",
        "evaluations",
        "wall_time_s",
        "status",
    ] {
        assert!(
            header.split(',').any(|h| h == col),
            "runs.csv lacks {col}: {header}"
        );
    }
    assert_eq!(csv.lines().count(), 3, "{csv}");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&whole.join("summary.json"))).unwrap();
    assert_eq!(summary["schema"], "handsim.study/1");
    assert_eq!(summary["task"]["name"], "finger-push");
    assert_eq!(summary["optimizer"], "sa");
    assert_eq!(summary["seed"], 7);
    assert_eq!(summary["runs"], 2);
    assert!(summary["top5"]["force_N"]["mean"]
        .as_f64()
        .is_some_and(f64::is_finite));
    assert_eq!(summary["top5"]["force_N"]["n"], 2);
    assert!(summary["top5"]["wrist_drift_deg"]["mcp_flexion"]["mean"].is_number());
    for m in ["FDP", "FDS", "EDC", "LUM"] {
        assert!(
            summary["activation_cov"].get(m).is_some(),
            "activation_cov.{m}"
        );
        assert!(summary["best"]["parameters"][m].is_number());
    }
    assert_eq!(summary["best"]["report"]["schema"], "handsim.task/1");
    let study: serde_json::Value = serde_json::from_str(&read(&whole.join("study.json"))).unwrap();
    assert_eq!(study["settings"]["max_evaluations"], 6);
    assert_eq!(study["settings"]["cov_key"], "activation_cov");

    // Two shards on one thread each, merged: the same study.
    let (s0, s1, merged) = (scratch("shard0"), scratch("shard1"), scratch("merged"));
    for (shard, dir) in [("0/2", &s0), ("1/2", &s1)] {
        ok(&[
            "study",
            &task,
            "--runs",
            "2",
            "--optimizer",
            "sa",
            "--seed",
            "7",
            "--max-evaluations",
            BUDGET,
            "--threads",
            "1",
            "--shard",
            shard,
            "--out",
            s(dir),
        ]);
    }
    ok(&["study", "merge", s(&s1), s(&s0), "--out", s(&merged)]);
    assert_eq!(masked(&whole), masked(&merged));

    // An existing study is refused without --resume, kept as it is with it.
    let again = handsim(&[
        "study",
        &task,
        "--max-evaluations",
        BUDGET,
        "--out",
        s(&whole),
    ]);
    assert_eq!(again.status.code(), Some(2));
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(err.contains("--resume"), "{err}");
    ok(&[
        "study",
        &task,
        "--max-evaluations",
        BUDGET,
        "--resume",
        "--out",
        s(&whole),
    ]);
    assert_eq!(masked(&whole), masked(&merged));

    // plot: one study's figures, then two studies' (each in its folder, plus the combined ones).
    let plots = scratch("plots");
    ok(&["plot", s(&whole), "--out", s(&plots)]);
    for f in ["convergence.svg", "activations.svg", "grip_force.svg"] {
        let text = read(&plots.join(f));
        assert!(text.contains("<svg"), "{f}: not SVG");
    }
    assert!(
        !plots.join("digit_shares.svg").exists(),
        "no contact output, no digit shares"
    );
    let both = scratch("plots-both");
    let stdout = ok(&["plot", s(&whole), s(&merged), "--out", s(&both)]);
    let whole_name = whole.file_name().unwrap().to_str().unwrap();
    for f in [
        "grip_by_posture.svg".to_string(),
        "convergence.svg".into(),
        format!("{whole_name}/activations.svg"),
    ] {
        assert!(read(&both.join(&f)).contains("<svg"), "{f}: {stdout}");
    }
}

#[test]
fn study_postures_all_runs_each_variant_into_its_folder() {
    let dir = scratch("variants");
    std::fs::create_dir_all(&dir).unwrap();
    let model = handsim_testdata::repo_root().join("models/finger/finger.osim");
    let base = read(Path::new(&task())).replace(
        "model = \"finger.osim\"",
        &format!("model = {:?}", model.display().to_string()),
    );
    std::fs::write(dir.join("push.toml"), base).unwrap();
    std::fs::write(
        dir.join("push-neutral.toml"),
        "schema = \"handsim-task-1\"\nextends = \"push.toml\"\nname = \"push-neutral\"\n\n[initial_posture]\nmcp_flexion = 0.0\n",
    )
    .unwrap();
    let out = scratch("postures");
    let task = dir.join("push.toml");
    ok(&[
        "study",
        s(&task),
        "--postures",
        "all",
        "--runs",
        "1",
        "--max-evaluations",
        "3",
        "--out",
        s(&out),
    ]);
    for (key, name) in [
        ("self_selected", "finger-push"),
        ("neutral", "push-neutral"),
    ] {
        let summary: serde_json::Value =
            serde_json::from_str(&read(&out.join(key).join("summary.json"))).unwrap();
        assert_eq!(summary["task"]["name"], name);
    }
    let unknown = handsim(&[
        "study",
        s(&task),
        "--postures",
        "sideways",
        "--out",
        s(&scratch("none")),
    ]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("known: all, self_selected, neutral"));

    // plot on the folder of posture studies: the posture figure over both.
    let plots = scratch("posture-plots");
    ok(&["plot", s(&out), "--out", s(&plots)]);
    let svg = read(&plots.join("grip_by_posture.svg"));
    assert!(
        svg.contains("self_selected") && svg.contains("neutral"),
        "{svg}"
    );
}
