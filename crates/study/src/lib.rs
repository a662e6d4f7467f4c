//! Optimisation studies: many independent, seeded runs of an optimiser on one objective, in
//! parallel, checkpointed and resumable, split into shards for a cluster and merged back.
//!
//! The engine is generic over the objective ([`StudyObjective`]: named, bounded parameters; an
//! evaluation gives the objective, scalar metrics and a report); a task file plugs in as the
//! `handsim` crate's `task::TaskObjective`, and the `handsim study` command drives [`run_study`] and [`merge`].
//!
//! * **Seeds.** Run `r` of a study seeded `S` draws its seed, its uniform random start in the
//!   bounds and its optimiser's seed from `(S, r)` alone ([`seed`] documents the derivation), so a
//!   run's result does not depend on the shard or thread that ran it.
//! * **Parallelism.** Runs execute in parallel on a rayon pool of [`RunOptions::threads`]
//!   threads; the points of one batch (a CMA-ES population, a reannealing gradient) are also
//!   evaluated in parallel, which rayon schedules on idle threads when there are fewer runs
//!   than threads. Values reach the optimiser in the points' order, so the thread count never
//!   changes a result.
//! * **Checkpoints.** After an evaluation batch each run writes `checkpoint.json` atomically
//!   (temporary file + rename), at most every [`RunOptions::checkpoint_interval`], and always
//!   when the objective fails. A resumed run restarts from its last checkpoint and replays
//!   deterministically, so a study that was killed ends exactly as an uninterrupted one. The
//!   checkpoint holds the optimiser's whole history, so it grows with the run and writing one
//!   after every evaluation costs time quadratic in the run length. Measured with
//!   `examples/checkpoint_cost.rs` (15 parameters, trivial objective, test profile, a busy
//!   2-core machine): a checkpoint after every evaluation costs on average 2.3 ms per
//!   evaluation over a 300-evaluation run, 7 ms over 1000 and 17 ms over 3000; at most one per
//!   0.5 s (the default) costs 20–120 µs per evaluation, negligible next to a simulation.
//! * **Shards.** [`Shard`] `I/N` runs the runs `r` with `r % N == I`; [`merge`] combines the shard
//!   folders into one whose `runs.csv` and `summary.json` equal the unsharded study's except the
//!   wall times (the `wall_time_s` column and key). The scheduler (Slurm array, GNU parallel; see
//!   `tools/cluster/`) distributes the shards, not this crate.
//!
//! # A study folder
//!
//! ```text
//! DIR/
//!   study.json                 settings (handsim.study-settings/1): task {name, hash}, parameter
//!                              names and bounds, optimiser and its options, seed, runs, shard,
//!                              max_evaluations, cov_key. --resume refuses other settings.
//!   runs/run-0007/
//!     checkpoint.json          while unfinished (handsim.study-checkpoint/1): optimiser state,
//!                              best point with metrics and report, wall time so far
//!     result.json              once finished (handsim.study-run/1): seed, start, best point
//!                              (parameters, objective, metrics, report), evaluations, stop
//!                              reason, wall_time_s; the checkpoint is then deleted
//!     history.csv              evaluation,iteration,kind,objective,best_so_far,temperature|sigma
//!   runs.csv                   run,seed,objective,<metrics>,<parameters>,evaluations,
//!                              wall_time_s,status (status = the optimiser's stop reason)
//!   summary.json               handsim.study/1 (see [`summary`])
//! ```
//!
//! An objective that returns an error or panics ends its run with [`StudyError::Objective`]
//! after a checkpoint; the other runs go on, and the study resumes with `--resume`. Objective and
//! metric values must be finite (JSON holds no ∞ or NaN): return a finite penalty.
#![warn(missing_docs)]

mod checkpoint;
mod error;
mod files;
mod merge;
mod objective;
mod optimizer_state;
pub mod progress;
mod result;
mod run;
pub mod seed;
mod settings;
mod shard;
pub mod statistics;
mod study;
pub mod summary;
mod table;

pub use checkpoint::{RunState, CHECKPOINT_SCHEMA};
pub use error::StudyError;
pub use files::{
    run_folder, CHECKPOINT_FILE, HISTORY_FILE, RESULT_FILE, RUNS_FILE, STUDY_FILE, SUMMARY_FILE,
};
pub use merge::merge;
pub use objective::{Evaluation, StudyObjective, TaskId};
pub use optimizer_state::OptimizerState;
pub use progress::{LineLogger, Progress, Status};
pub use result::{stop_name, BestPoint, RunResult, RESULT_SCHEMA};
pub use seed::run_seed;
pub use settings::{OptimizerChoice, StudyRecord, StudySettings, STUDY_SCHEMA};
pub use shard::Shard;
pub use study::{run_study, RunOptions, StudyOutcome};
pub use summary::SUMMARY_SCHEMA;
