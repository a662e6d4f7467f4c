//! `grip.sto`: the task's outputs over time as an OpenSim table — a `time` column, then per
//! output each of its columns labelled `<output>.<column>` (components; for `contact_normal`
//! the total `normal`, each group, each surface), newtons.

use handsim_storage::Table;

use super::report::TaskResult;
use crate::facade::{Error, Result};

/// The outputs of `result` as a table (marked `partial=true` if the run failed).
pub fn grip_table(result: &TaskResult) -> Result<Table> {
    let labels: Vec<String> = result
        .outputs
        .iter()
        .flat_map(|o| o.columns.iter().map(move |c| format!("{}.{}", o.name, c.0)))
        .collect();
    let mut t = Table::new(format!("{} outputs", result.task), labels);
    if !result.is_complete() {
        t.set_metadata("partial", "true");
    }
    t.push_description(format!("Outputs of task {} (N).", result.task));
    let rows = result
        .outputs
        .iter()
        .flat_map(|o| o.columns.iter())
        .map(|c| c.1.len())
        .min()
        .unwrap_or(0);
    let n = if result.outputs.is_empty() { 0 } else { rows };
    let mut row = Vec::new();
    for i in 0..n.min(result.times.len()) {
        row.clear();
        row.extend(
            result
                .outputs
                .iter()
                .flat_map(|o| o.columns.iter().map(move |c| c.1[i])),
        );
        t.push_row(result.times[i], &row)
            .map_err(|e| Error::Input(format!("grip table: {e}")))?;
    }
    Ok(t)
}
