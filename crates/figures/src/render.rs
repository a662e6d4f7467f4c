//! The entry points of the `handsim plot` command: every figure of a study folder, of a
//! set of posture studies, of tenodesis states and of hand-opening results, written as SVG.

use std::path::{Path, PathBuf};

use crate::activations::activations;
use crate::convergence::{convergence, Convergence};
use crate::digit_shares::{digit_shares, DigitShares};
use crate::error::Result;
use crate::grip_posture::{grip_by_posture, GripByPosture, PostureGrip};
use crate::hand_opening::hand_opening;
use crate::pinch_components::{pinch_components, PinchComponents};
use crate::reference::DIGITS;
use crate::sto_loaders::{load_hand_opening, load_tenodesis};
use crate::study_folder::StudyFolder;
use crate::tenodesis::tenodesis;

/// The metric names the study figures read from `summary.json`'s `top5` (dots nest).
#[derive(Clone, Debug, PartialEq)]
pub struct MetricNames {
    /// Grip force (N).
    pub grip_force: String,
    /// Digit share (%) prefix: `<prefix>.index`, `.middle`, `.ring`, `.little`.
    pub digit_share: String,
    /// Pinch force component prefix: `<prefix>.palmar`, `.medial_lateral`, `.proximal_distal`.
    pub pinch_force: String,
}

impl Default for MetricNames {
    /// `force_N`, `digit_share_percent`, `pinch_force_N`.
    fn default() -> Self {
        MetricNames {
            grip_force: "force_N".into(),
            digit_share: "digit_share_percent".into(),
            pinch_force: "pinch_force_N".into(),
        }
    }
}

/// How many runs the convergence figure draws per study.
pub const CONVERGENCE_RUNS: usize = 10;

/// Writes into `out_dir` every figure the study folder `dir` has data for and returns the
/// files written: `convergence.svg` and `activations.svg` always; `grip_force.svg` (the study
/// as the posture named by its task, with the published value of that posture key if any) when
/// it has the grip-force metric; `digit_shares.svg` with the four digit-share metrics;
/// `pinch_components.svg` with the three pinch components.
pub fn render_study(dir: &Path, out_dir: &Path, names: &MetricNames) -> Result<Vec<PathBuf>> {
    let study = StudyFolder::open(dir)?;
    let mut written = Vec::new();
    let mut out = |name: &str| {
        let p = out_dir.join(name);
        written.push(p.clone());
        p
    };
    convergence(
        &Convergence {
            runs: study.convergence(CONVERGENCE_RUNS)?,
        },
        &out("convergence.svg"),
    )?;
    activations(&study.top5_activations()?, &out("activations.svg"))?;
    if let Some(force) = study.top5(&names.grip_force)? {
        let posture = PostureGrip::with_published(&study.record.task.name, Some(force));
        grip_by_posture(&GripByPosture::new(vec![posture]), &out("grip_force.svg"))?;
    }
    let shares = DIGITS.map(|d| study.top5(&format!("{}.{d}", names.digit_share)));
    if shares.iter().all(|s| matches!(s, Ok(Some(_)))) {
        let shares = shares.map(|s| s.ok().flatten());
        digit_shares(&DigitShares::new(shares), &out("digit_shares.svg"))?;
    }
    let pinch = ["palmar", "medial_lateral", "proximal_distal"]
        .map(|c| study.top5(&format!("{}.{c}", names.pinch_force)));
    if let [Ok(Some(p)), Ok(Some(m)), Ok(Some(d))] = pinch {
        pinch_components(&PinchComponents::new(p, m, d), &out("pinch_components.svg"))?;
    }
    Ok(written)
}

/// Figure 1 over several posture studies: `(posture key, study folder)` in drawing order.
pub fn render_grip_postures(
    studies: &[(&str, &Path)],
    names: &MetricNames,
    out: &Path,
) -> Result<()> {
    let postures = studies
        .iter()
        .map(|(posture, dir)| {
            let s = StudyFolder::open(dir)?;
            Ok(PostureGrip::with_published(
                posture,
                s.top5(&names.grip_force)?,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    grip_by_posture(&GripByPosture::new(postures), out)
}

/// Figure 5 over several studies (e.g. one SA and one CMA-ES study of the same task).
pub fn render_convergence(studies: &[&Path], runs_per_study: usize, out: &Path) -> Result<()> {
    let mut runs = Vec::new();
    for dir in studies {
        runs.extend(StudyFolder::open(dir)?.convergence(runs_per_study)?);
    }
    convergence(&Convergence { runs }, out)
}

/// Figure 6 from a tenodesis states file.
pub fn render_tenodesis(states_sto: &Path, out: &Path) -> Result<()> {
    tenodesis(&load_tenodesis(states_sto)?, out)
}

/// Figure 7 from a StaticOptimization activation file and optionally its force file.
pub fn render_hand_opening(
    activations_sto: &Path,
    forces_sto: Option<&Path>,
    out: &Path,
) -> Result<()> {
    hand_opening(&load_hand_opening(activations_sto, forces_sto)?, out)
}
