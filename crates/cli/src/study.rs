//! `handsim study`: many seeded optimiser runs of a task file (the study engine
//! `handsim-study` over the facade's [`TaskObjective`]), and the merge of shard folders.
//!
//! ```text
//! handsim study TASK [--runs N] [--optimizer sa|cmaes] [--seed S] [--threads T]
//!               [--max-evaluations E] [--shard I/N] [--resume] [--postures all|KEY,...]
//!               [--mesh-folder DIR] --out DIR
//! handsim study merge DIR... --out DIR
//! ```
//!
//! `--runs`, `--optimizer` and `--seed` default to the task's `[optimizer]` (`runs`, `method`
//! with its settings, `seed`); an optimiser other than the task's runs with its own defaults.
//! The folder layout (`study.json`, `runs/run-NNNN/`, `runs.csv`, `summary.json`) is the
//! engine's (see `handsim_study`); generated meshes go to `DIR/meshes` unless `--mesh-folder`
//! says otherwise. Progress goes to stderr: a bar on a terminal (runs done, evaluations, best
//! objective, ETA), otherwise one line per finished run and at most one every 10 s.
//!
//! `--postures all` runs the study once per wrist-posture variant of a grip task: the task file
//! `DIR/NAME.toml` and every `NAME-SUFFIX.toml` beside it, each into `OUT/<posture>/`, where the
//! posture key is [`posture_key`] of the suffix (`self_selected` for the file itself). A comma
//! list of keys runs only those.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Duration;

use handsim::task::{TaskObjective, TaskOptions, TaskRunner};
use handsim_study::{
    merge, run_study, LineLogger, Progress, RunOptions, Shard, Status, StudyOutcome, StudySettings,
};

/// The `--postures` variants of a grip task: file suffix → posture key (the keys
/// `handsim-figures` knows published values for, and the drawing order of `handsim plot`).
pub const POSTURES: [(&str, &str); 7] = [
    ("", "self_selected"),
    ("extension", "extension_shift"),
    ("flexion", "flexion_shift"),
    ("radial", "radial_shift"),
    ("ulnar", "ulnar_shift"),
    ("neutral", "neutral"),
    ("flexed", "flexed"),
];

/// The posture key of a variant's file suffix (the suffix itself when it is not in
/// [`POSTURES`]).
pub fn posture_key(suffix: &str) -> String {
    POSTURES
        .iter()
        .find(|(s, _)| *s == suffix)
        .map_or_else(|| suffix.to_string(), |(_, k)| k.to_string())
}

/// `handsim study` arguments: a study of a task, or `merge`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct StudyArgs {
    /// `merge`: combine shard folders.
    #[command(subcommand)]
    pub command: Option<StudyCommand>,
    /// The study of a task.
    #[command(flatten)]
    pub run: RunArgs,
}

/// `handsim study` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum StudyCommand {
    /// Merge the finished shard folders of one study into a new folder equal to the unsharded
    /// study (apart from wall times).
    Merge {
        /// The shard folders (any order).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged folder (new or empty).
        #[arg(long)]
        out: PathBuf,
    },
}

/// The optimiser of `--optimizer`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptimizerArg {
    /// Simulated annealing, MATLAB `simulannealbnd`-style.
    Sa,
    /// CMA-ES.
    Cmaes,
}

/// Arguments of a study of a task.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The task file.
    #[arg(required = true)]
    pub task: Option<PathBuf>,
    /// Number of runs of the whole study (default: the task's `[optimizer] runs`).
    #[arg(long)]
    pub runs: Option<u64>,
    /// The optimiser (default: the task's `[optimizer] method`).
    #[arg(long, value_enum)]
    pub optimizer: Option<OptimizerArg>,
    /// Study seed (default: the task's `[optimizer] seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: one per core); never changes the results.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Evaluation budget per run (default: the optimiser's).
    #[arg(long)]
    pub max_evaluations: Option<u64>,
    /// Run only the runs r with r % N == I, into this folder.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Continue the study in the folder (or start it if the folder is new).
    #[arg(long)]
    pub resume: bool,
    /// `all`: every wrist-posture variant of the grip task into `OUT/<posture>/`; or a comma list
    /// of posture keys.
    #[arg(long, value_name = "all|KEY,...")]
    pub postures: Option<String>,
    /// Folder for generated meshes (default: OUT/meshes).
    #[arg(long)]
    pub mesh_folder: Option<PathBuf>,
    /// The study folder.
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
}

/// Runs `handsim study`.
pub fn run(args: &StudyArgs) -> Result<(), String> {
    match &args.command {
        Some(StudyCommand::Merge { dirs, out }) => {
            let outcome = merge(dirs, out).map_err(|e| e.to_string())?;
            print_outcome(&outcome, out);
            Ok(())
        }
        None => run_task_study(&args.run),
    }
}

fn run_task_study(a: &RunArgs) -> Result<(), String> {
    let task = a.task.as_deref().ok_or("give the task file")?;
    let out = a.out.as_deref().ok_or("give --out DIR")?;
    let shard = a
        .shard
        .as_deref()
        .map(str::parse::<Shard>)
        .transpose()
        .map_err(|e| e.to_string())?;
    let Some(postures) = &a.postures else {
        return study_one(a, task, out, shard, a.mesh_folder.clone());
    };
    let variants = posture_variants(task, postures)?;
    for (key, file) in &variants {
        eprintln!("posture {key}: {}", file.display());
        let meshes = a.mesh_folder.as_ref().map(|m| m.join(key));
        study_one(a, file, &out.join(key), shard, meshes)?;
    }
    Ok(())
}

/// The `(posture key, task file)` of each variant of `task` that `which` (`all` or a comma list
/// of keys) selects, in [`POSTURES`] order, unknown suffixes last by name.
pub fn posture_variants(task: &Path, which: &str) -> Result<Vec<(String, PathBuf)>, String> {
    let stem = task
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| format!("{}: not a task file name", task.display()))?;
    let ext = task.extension().and_then(|s| s.to_str()).unwrap_or("toml");
    let dir = task.parent().filter(|d| !d.as_os_str().is_empty());
    let dir = dir.unwrap_or(Path::new("."));
    let mut found = vec![(posture_key(""), task.to_path_buf())];
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let prefix = format!("{stem}-");
    let mut others = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        let name = path.file_name().and_then(|s| s.to_str()).unwrap_or("");
        if let Some(suffix) = name
            .strip_prefix(&prefix)
            .and_then(|r| r.strip_suffix(&format!(".{ext}")))
        {
            others.push((suffix.to_string(), path));
        }
    }
    let rank = |s: &str| {
        POSTURES
            .iter()
            .position(|(p, _)| *p == s)
            .unwrap_or(usize::MAX)
    };
    others.sort_by(|a, b| rank(&a.0).cmp(&rank(&b.0)).then(a.0.cmp(&b.0)));
    found.extend(others.into_iter().map(|(s, p)| (posture_key(&s), p)));
    if found.len() == 1 {
        return Err(format!(
            "{}: --postures needs posture variants {prefix}SUFFIX.{ext} beside the task file; none found in {}",
            task.display(),
            dir.display()
        ));
    }
    if which == "all" {
        return Ok(found);
    }
    let keys: Vec<&str> = which.split(',').map(str::trim).collect();
    for k in &keys {
        if !found.iter().any(|(f, _)| f == k) {
            let known: Vec<&str> = found.iter().map(|(f, _)| f.as_str()).collect();
            return Err(format!(
                "--postures: no posture {k:?} beside {}; known: all, {}",
                task.display(),
                known.join(", ")
            ));
        }
    }
    Ok(found
        .into_iter()
        .filter(|(f, _)| keys.contains(&f.as_str()))
        .collect())
}

fn study_one(
    a: &RunArgs,
    task: &Path,
    out: &Path,
    shard: Option<Shard>,
    mesh_folder: Option<PathBuf>,
) -> Result<(), String> {
    let meshes = mesh_folder.unwrap_or_else(|| out.join("meshes"));
    let runner = TaskRunner::open(task, &TaskOptions::new(meshes)).map_err(|e| e.to_string())?;
    let objective = TaskObjective::new(runner).map_err(|e| e.to_string())?;
    let requested = a.optimizer.map(|o| match o {
        OptimizerArg::Sa => "sa",
        OptimizerArg::Cmaes => "cmaes",
    });
    let optimizer = objective.optimizer(requested).map_err(|e| e.to_string())?;
    let runs = a.runs.unwrap_or_else(|| objective.default_runs());
    let seed = a.seed.unwrap_or_else(|| objective.default_seed());
    let mut settings = StudySettings::new(optimizer, seed, runs);
    settings.shard = shard.unwrap_or(Shard::WHOLE);
    settings.max_evaluations = a.max_evaluations;
    // The parameters of a task are muscle controls, i.e. activations.
    settings.cov_key = "activation_cov".into();
    let options = RunOptions {
        threads: a.threads,
        resume: a.resume,
        ..RunOptions::default()
    };
    eprintln!(
        "study of {} ({} free controls): {} runs (shard {}), {}, seed {seed}{} → {}",
        objective.task_id().name,
        objective.runner().free_controls().len(),
        runs,
        settings.shard,
        settings.optimizer.name(),
        a.max_evaluations.map_or(String::new(), |m| format!(
            ", at most {m} evaluations per run"
        )),
        out.display()
    );
    let outcome = if std::io::stderr().is_terminal() {
        let bar = BarProgress::new();
        let r = run_study(out, &settings, &objective, &options, &bar);
        bar.0.finish_and_clear();
        r
    } else {
        let log = LineLogger::new(std::io::stderr(), Duration::from_secs(10));
        run_study(out, &settings, &objective, &options, &log)
    }
    .map_err(|e| e.to_string())?;
    print_outcome(&outcome, out);
    Ok(())
}

/// The one-line result of a study (or merge) on stdout.
fn print_outcome(outcome: &StudyOutcome, out: &Path) {
    let s = &outcome.summary;
    let stat = |v: &serde_json::Value| match (v["mean"].as_f64(), v["sd"].as_f64()) {
        (Some(m), Some(sd)) => format!("{m:.4} ± {sd:.4}"),
        (Some(m), None) => format!("{m:.4}"),
        _ => "-".into(),
    };
    let mut line = format!(
        "{} runs, {} evaluations; top 5 objective {}",
        s["runs"],
        s["evaluations"],
        stat(&s["top5"]["objective"])
    );
    if s["top5"]["force_N"].is_object() {
        line += &format!(", force {} N", stat(&s["top5"]["force_N"]));
    }
    println!("{line}; wrote {}", out.display());
}

/// A terminal progress bar over the runs of a study.
struct BarProgress(indicatif::ProgressBar);

impl BarProgress {
    fn new() -> Self {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} runs, {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        BarProgress(bar)
    }
}

impl Progress for BarProgress {
    fn update(&self, s: &Status) {
        self.0.set_length(s.runs_total);
        self.0.set_position(s.runs_done);
        let best = s.best_objective.map_or("-".into(), |b| format!("{b:.4}"));
        let eta = s
            .eta
            .map_or("?".into(), |e| format!("{:.0} s", e.as_secs_f64()));
        self.0.set_message(format!(
            "{} evaluations, best {best}, elapsed {:.0} s, ETA {eta}",
            s.evaluations,
            s.elapsed.as_secs_f64()
        ));
    }
}
