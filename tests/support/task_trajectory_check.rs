//! Comparing a task's trajectory with OpenSim's run of the exported task
//! (`tests/reference/task_export/`): tables as (labels, times, rows), the issue-4 bounds on
//! coordinates and muscle states, 1 % on contact records and on grip series. A second source
//! of handsim trajectories (e.g. `handsim task run`'s `states.sto` / `forces.sto`) is compared
//! by loading it into a [`Table`] and calling the same functions.

use std::collections::BTreeMap;
use std::path::Path;

/// A table: column labels (time excluded), times, rows.
pub struct Table {
    /// Column labels.
    pub labels: Vec<String>,
    /// s.
    pub times: Vec<f64>,
    /// One row per time.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// An `.sto` / `.mot` file.
    pub fn read(path: &Path) -> Table {
        let t = handsim_storage::read_file(path).unwrap_or_else(|e| panic!("{e}"));
        Table::from_storage(&t)
    }
    /// A `handsim_storage` table.
    pub fn from_storage(t: &handsim_storage::Table) -> Table {
        Table {
            labels: t.labels().to_vec(),
            times: t.times().to_vec(),
            rows: (0..t.num_rows())
                .map(|i| t.row(i).unwrap().to_vec())
                .collect(),
        }
    }
    /// Column `label`, if present.
    pub fn column(&self, label: &str) -> Option<Vec<f64>> {
        let j = self.labels.iter().position(|l| l == label)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// Linear interpolation of (ts, ys) at t, constant outside.
pub fn interp(ts: &[f64], ys: &[f64], t: f64) -> f64 {
    let k = ts.partition_point(|&x| x < t);
    if k == 0 {
        return ys[0];
    }
    if k >= ts.len() {
        return ys[ys.len() - 1];
    }
    let (t0, t1) = (ts[k - 1], ts[k]);
    let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
    ys[k - 1] + w * (ys[k] - ys[k - 1])
}

/// Per column: (rms, max, scale).
pub type ColumnDifferences = BTreeMap<String, (f64, f64, f64)>;

/// Per OpenSim column present in `ours`: (rms, max, scale) of ours interpolated at OpenSim's
/// times minus OpenSim's values; scale = max |OpenSim value|. Columns OpenSim has and we do not
/// are listed in the second value.
pub fn differences(ours: &Table, opensim: &Table) -> (ColumnDifferences, Vec<String>) {
    let mut out = BTreeMap::new();
    let mut missing = Vec::new();
    for (j, l) in opensim.labels.iter().enumerate() {
        let Some(ys) = ours.column(l) else {
            missing.push(l.clone());
            continue;
        };
        let (mut sum, mut max, mut scale) = (0.0, 0.0f64, 0.0f64);
        for (k, &t) in opensim.times.iter().enumerate() {
            let o = opensim.rows[k][j];
            let d = interp(&ours.times, &ys, t) - o;
            sum += d * d;
            max = max.max(d.abs());
            scale = scale.max(o.abs());
        }
        out.insert(
            l.clone(),
            ((sum / opensim.times.len() as f64).sqrt(), max, scale),
        );
    }
    (out, missing)
}

/// Issue 4's bounds on a states table: every coordinate (`…/value`) within 0.1° RMS and 0.5°
/// max, activations within 1e-3, fibre lengths within 1e-5 m. Returns the worst coordinate
/// (rms °, max °, label).
pub fn check_states(name: &str, ours: &Table, opensim: &Table) -> (f64, f64, String) {
    let deg = 180.0 / std::f64::consts::PI;
    let (d, missing) = differences(ours, opensim);
    assert!(
        missing.is_empty(),
        "{name}: states handsim lacks: {missing:?}"
    );
    let mut coord = (0.0f64, 0.0f64, String::new());
    // Labels stay "every one equal" when no difference is above zero.
    let (mut act, mut fib) = (
        (0.0f64, "every one equal".to_string()),
        (0.0f64, String::new()),
    );
    let mut failures = Vec::new();
    for (l, &(rms, max, _)) in &d {
        if l.ends_with("/value") {
            if rms * deg > 0.1 || max * deg > 0.5 {
                failures.push(format!(
                    "{l}: {:.3e}° RMS, {:.3e}° max (bounds 0.1°, 0.5°)",
                    rms * deg,
                    max * deg
                ));
            }
            if max > coord.1 {
                coord = (rms, max, l.clone());
            }
        } else if l.ends_with("/activation") {
            if max > 1e-3 {
                failures.push(format!("{l}: {max:e} (bound 1e-3)"));
            }
            if max > act.0 {
                act = (max, l.clone());
            }
        } else if l.ends_with("/fiber_length") {
            if max > 1e-5 {
                failures.push(format!("{l}: {max:e} m (bound 1e-5 m)"));
            }
            if max > fib.0 {
                fib = (max, l.clone());
            }
        }
    }
    assert!(failures.is_empty(), "{name}: {}", failures.join("\n"));
    eprintln!(
        "{name}: worst coordinate {:.3e}° RMS / {:.3e}° max ({}); activation {:.3e} ({}); \
         fibre length {:.3e} m ({})",
        coord.0 * deg,
        coord.1 * deg,
        coord.2,
        act.0,
        act.1,
        fib.0,
        fib.1
    );
    (coord.0 * deg, coord.1 * deg, coord.2)
}

/// The columns of `opensim` that `select` picks, within `relative` of the largest |value|
/// among them (a contact record near zero is judged against the contact's scale, not its
/// own; pick columns of one unit). Returns (worst |Δ| / scale, label, scale).
pub fn check_columns(
    name: &str,
    ours: &Table,
    opensim: &Table,
    select: impl Fn(&str) -> bool,
    relative: f64,
) -> (f64, String, f64) {
    let (d, missing) = differences(ours, opensim);
    let chosen: Vec<(&String, &(f64, f64, f64))> =
        d.iter().filter(|(l, _)| select(l.as_str())).collect();
    let lacking: Vec<&String> = missing.iter().filter(|l| select(l.as_str())).collect();
    assert!(lacking.is_empty(), "{name}: handsim lacks {lacking:?}");
    assert!(!chosen.is_empty(), "{name}: no column selected");
    let scale = chosen.iter().fold(0.0f64, |m, (_, v)| m.max(v.2));
    let mut worst = (0.0f64, String::new(), scale);
    for (l, &(_, max, _)) in chosen {
        let rel = max / scale.max(1e-12);
        assert!(
            max <= relative * scale + 1e-9,
            "{name}: {l}: max |Δ| {max:e} > {relative} × {scale:e}"
        );
        if rel > worst.0 {
            worst = (rel, l.clone(), scale);
        }
    }
    worst
}

/// A series (times, values) against OpenSim's within `relative` of OpenSim's largest |value|,
/// and its mean within `relative` of OpenSim's |mean|. Returns (max |Δ| / scale, mean ours,
/// mean OpenSim).
pub fn check_series(
    name: &str,
    ours: (&[f64], &[f64]),
    opensim: (&[f64], &[f64]),
    relative: f64,
) -> (f64, f64, f64) {
    let scale = opensim.1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0, "{name}: OpenSim's series is zero");
    let mut max = 0.0f64;
    for (&t, &o) in opensim.0.iter().zip(opensim.1) {
        max = max.max((interp(ours.0, ours.1, t) - o).abs());
    }
    // Means over OpenSim's rows (ours interpolated there), as the objective averages.
    let n = opensim.0.len() as f64;
    let mean_os = opensim.1.iter().sum::<f64>() / n;
    let mean_ours = opensim
        .0
        .iter()
        .map(|&t| interp(ours.0, ours.1, t))
        .sum::<f64>()
        / n;
    assert!(
        max <= relative * scale,
        "{name}: max |Δ| {max:e} > {relative} × {scale:e}"
    );
    assert!(
        (mean_ours - mean_os).abs() <= relative * mean_os.abs(),
        "{name}: mean {mean_ours} vs OpenSim {mean_os}"
    );
    (max / scale, mean_ours, mean_os)
}
