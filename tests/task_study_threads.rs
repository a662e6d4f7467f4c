//! A study of a task (`TaskObjective` over `models/finger/finger-push.toml`) gives one result
//! however it is run: on 1 or 2 threads, or crashed part-way and resumed. The study files are
//! compared byte for byte with the wall times masked. Also checks what an evaluation reports
//! (metric names, the main force, no wall times in the report).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use handsim::task::{TaskObjective, TaskOptions, TaskRunner};
use handsim_optim::AnnealingSettings;
use handsim_study::{
    run_folder, run_study, Evaluation, OptimizerChoice, RunOptions, StudyError, StudyObjective,
    StudySettings, TaskId,
};

const RUNS: u64 = 2;

fn task_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models/finger/finger-push.toml")
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("handsim-task-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn objective() -> TaskObjective {
    let runner = TaskRunner::open(task_file(), &TaskOptions::new(scratch("meshes")))
        .unwrap_or_else(|e| panic!("{e}"));
    TaskObjective::new(runner).unwrap_or_else(|e| panic!("{e}"))
}

fn settings() -> StudySettings {
    // A short budget with a reannealing inside it, so gradient batches are part of the runs.
    let sa = AnnealingSettings {
        reanneal_interval: 4,
        ..AnnealingSettings::mcfarland2023()
    };
    let mut s = StudySettings::new(OptimizerChoice::Sa(sa), 11, RUNS);
    s.max_evaluations = Some(10);
    s.cov_key = "activation_cov".into();
    s
}

fn options(threads: usize, resume: bool) -> RunOptions {
    RunOptions {
        threads: Some(threads),
        resume,
        checkpoint_interval: Duration::ZERO,
    }
}

/// The task objective failing every evaluation from the `after`-th on.
struct Crashing<'a> {
    inner: &'a TaskObjective,
    after: u64,
    count: AtomicU64,
}

impl StudyObjective for Crashing<'_> {
    type Error = handsim::Error;
    fn task(&self) -> TaskId {
        self.inner.task()
    }
    fn parameter_names(&self) -> &[String] {
        self.inner.parameter_names()
    }
    fn bounds(&self) -> (&[f64], &[f64]) {
        self.inner.bounds()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, handsim::Error> {
        if self.count.fetch_add(1, Ordering::SeqCst) >= self.after {
            return Err(handsim::Error::Input("simulated crash".into()));
        }
        self.inner.evaluate(x)
    }
}

/// The study's files with wall times masked: runs.csv (without its `wall_time_s` column),
/// summary.json and every result.json (without `wall_time_s`), history.csv.
fn study_files(dir: &Path) -> Vec<(String, String)> {
    let read = |p: PathBuf| std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    let json_without_wall = |p: PathBuf| {
        let mut v: serde_json::Value = serde_json::from_str(&read(p)).unwrap();
        v.as_object_mut().unwrap().remove("wall_time_s");
        serde_json::to_string_pretty(&v).unwrap()
    };
    let csv = read(dir.join("runs.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let wall = header.iter().position(|h| *h == "wall_time_s").unwrap();
    let masked: Vec<String> = csv
        .lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(wall);
            f.join(",")
        })
        .collect();
    let mut files = vec![
        ("runs.csv".to_string(), masked.join("\n")),
        (
            "summary.json".into(),
            json_without_wall(dir.join("summary.json")),
        ),
    ];
    for r in 0..RUNS {
        let run = dir.join(run_folder(r));
        files.push((
            format!("run {r} result"),
            json_without_wall(run.join("result.json")),
        ));
        files.push((format!("run {r} history"), read(run.join("history.csv"))));
    }
    files
}

fn assert_same(a: &Path, b: &Path) {
    for ((name, x), (_, y)) in study_files(a).iter().zip(study_files(b)) {
        assert_eq!(*x, y, "{name} differs between {a:?} and {b:?}");
    }
}

#[test]
fn task_study_is_the_same_on_one_or_two_threads_and_after_a_crash() {
    handsim_testdata::export_shared_models_dir();
    let f = objective();
    let s = settings();

    let one = scratch("one-thread");
    let a = run_study(&one, &s, &f, &options(1, false), &()).unwrap_or_else(|e| panic!("{e}"));
    let two = scratch("two-threads");
    run_study(&two, &s, &f, &options(2, false), &()).unwrap_or_else(|e| panic!("{e}"));
    assert_same(&one, &two);

    // Crash part-way (both runs are under way on two threads), then resume with the task.
    let total: u64 = a.results.iter().map(|r| r.evaluations).sum();
    let crashed = scratch("crashed");
    let crash = Crashing {
        inner: &f,
        after: total / 2 + 1,
        count: AtomicU64::new(0),
    };
    let e = run_study(&crashed, &s, &crash, &options(2, false), &()).unwrap_err();
    assert!(matches!(e, StudyError::Objective { .. }), "{e}");
    let checkpoints = (0..RUNS)
        .filter(|&r| crashed.join(run_folder(r)).join("checkpoint.json").exists())
        .count();
    assert!(checkpoints > 0, "the crash left no checkpoint");
    run_study(&crashed, &s, &f, &options(2, true), &()).unwrap_or_else(|e| panic!("{e}"));
    assert_same(&one, &crashed);

    // What an evaluation reports: the best run's metrics and report.
    let best = &a.summary["best"];
    let metrics = best["metrics"].as_object().unwrap();
    for m in [
        "force_N",
        "base_force_N.palmar",
        "base_force_N.proximal",
        "wrist_drift_deg.mcp_flexion",
        "status_failed",
    ] {
        assert!(
            metrics[m].as_f64().is_some_and(f64::is_finite),
            "metric {m}: {metrics:?}"
        );
    }
    assert_eq!(metrics["status_failed"], 0.0);
    // Weight −1 on the palmar mean: the main force is that mean, unsigned.
    assert_eq!(metrics["force_N"], metrics["base_force_N.palmar"]);
    assert!(metrics["force_N"].as_f64().unwrap() > 0.0, "{metrics:?}");
    let report = best["report"].as_object().unwrap();
    assert_eq!(report["schema"], "handsim.task/1");
    assert_eq!(report["status"], "complete");
    assert!(!report.contains_key("wall_time_s") && !report.contains_key("integration_wall_time_s"));
    assert_eq!(a.summary["task"]["name"], "finger-push");
    let hash = a.summary["task"]["hash"].as_str().unwrap();
    assert!(
        hash.len() == 64 && hash.bytes().all(|b| b.is_ascii_hexdigit()),
        "{hash}"
    );
    assert_eq!(
        f.parameter_names(),
        ["FDP", "FDS", "EDC", "LUM"].map(String::from)
    );
    assert_eq!(f.bounds(), (&[0.0; 4][..], &[1.0; 4][..]));
}
