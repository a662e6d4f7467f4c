//! `handsim plot STUDY_DIR... --out DIR`: every figure `handsim-figures` can make from the study
//! folders given, as SVG files written atomically.
//!
//! Each argument is a study folder (it holds `study.json`) or a folder of study folders (as
//! `handsim study --postures all` writes). One study: its figures go into `DIR` —
//! `convergence.svg`, `activations.svg` (the top 5's parameters with their spread), and when
//! the study has the metrics `grip_force.svg` (`force_N`, normative band 355–538 N),
//! `digit_shares.svg` (`digit_share_percent.*`) and `pinch_components.svg`
//! (`pinch_force_N.*`). Several studies: each one's figures go into `DIR/<folder name>/`, and
//! `DIR` receives `grip_by_posture.svg` (every study with `force_N`, the folder name as the
//! posture key, in `handsim study --postures` order, with the published value of each known
//! key and the normative band) and `convergence.svg` (the best-so-far traces of all the studies
//! together, e.g. simulated annealing against CMA-ES).

use std::path::{Path, PathBuf};

use handsim_figures::{
    render_convergence, render_grip_postures, render_study, MetricNames, StudyFolder,
    CONVERGENCE_RUNS,
};
use handsim_study::STUDY_FILE;

use crate::study::POSTURES;

/// Arguments of `handsim plot`.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// Study folders, or folders of study folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder for the SVG files (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `handsim plot`; prints each file written.
pub fn run(args: &PlotArgs) -> Result<(), String> {
    let studies = study_folders(&args.dirs)?;
    let names = MetricNames::default();
    let mut written = Vec::new();
    let err = |e: handsim_figures::FigureError| e.to_string();
    if let [(_, dir)] = studies.as_slice() {
        written = render_study(dir, &args.out, &names).map_err(err)?;
    } else {
        for (name, dir) in &studies {
            written.extend(render_study(dir, &args.out.join(name), &names).map_err(err)?);
        }
        let mut postures = Vec::new();
        for (name, dir) in &studies {
            if StudyFolder::open(dir)
                .and_then(|s| s.top5(&names.grip_force))
                .map_err(err)?
                .is_some()
            {
                postures.push((name.as_str(), dir.as_path()));
            }
        }
        let rank = |k: &str| {
            POSTURES
                .iter()
                .position(|(_, p)| *p == k)
                .unwrap_or(usize::MAX)
        };
        // Stable: unknown keys keep the order they were given in.
        postures.sort_by_key(|(k, _)| rank(k));
        if !postures.is_empty() {
            let file = args.out.join("grip_by_posture.svg");
            render_grip_postures(&postures, &names, &file).map_err(err)?;
            written.push(file);
        }
        let dirs: Vec<&Path> = studies.iter().map(|(_, d)| d.as_path()).collect();
        let per_study = (CONVERGENCE_RUNS / dirs.len()).max(1);
        let file = args.out.join("convergence.svg");
        render_convergence(&dirs, per_study, &file).map_err(err)?;
        written.push(file);
    }
    for f in &written {
        println!("wrote {}", f.display());
    }
    Ok(())
}

/// `(name, folder)` of every study among `dirs`: a folder holding `study.json`, or each
/// subfolder (by name) holding one. Names are folder names, made unique with `-2`, `-3`, ….
fn study_folders(dirs: &[PathBuf]) -> Result<Vec<(String, PathBuf)>, String> {
    let mut out: Vec<(String, PathBuf)> = Vec::new();
    let add = |dir: PathBuf, out: &mut Vec<(String, PathBuf)>| {
        let base = dir
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .unwrap_or("study")
            .to_string();
        let mut name = base.clone();
        let mut k = 2;
        while out.iter().any(|(n, _)| *n == name) {
            name = format!("{base}-{k}");
            k += 1;
        }
        out.push((name, dir));
    };
    for dir in dirs {
        if dir.join(STUDY_FILE).is_file() {
            add(dir.clone(), &mut out);
            continue;
        }
        let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut subs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join(STUDY_FILE).is_file())
            .collect();
        if subs.is_empty() {
            return Err(format!(
                "{}: not a study folder (no {STUDY_FILE}) and no subfolder is one",
                dir.display()
            ));
        }
        subs.sort();
        for s in subs {
            add(s, &mut out);
        }
    }
    Ok(out)
}
