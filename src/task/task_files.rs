//! The files of one task run (`handsim task run`): `states.sto`, `forces.sto` (with the contact
//! force records), `grip.sto` and `report.json`, each written atomically.

use std::path::Path;

use handsim_storage::{write_atomic, write_sto};

use super::grip_table::grip_table;
use super::report::TaskResult;
use crate::facade::{Error, Result};

impl TaskResult {
    /// Writes `states.sto`, `forces.sto` (with the contact force records), `grip.sto` and
    /// `report.json` into `dir` (created if missing), each atomically.
    pub fn write_outputs(&self, dir: impl AsRef<Path>) -> Result<()> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|e| write_err(dir, e))?;
        self.trajectory.write_states(dir.join("states.sto"))?;
        self.trajectory.write_forces(dir.join("forces.sto"))?;
        let grip = dir.join("grip.sto");
        write_sto(&grip_table(self)?, &grip).map_err(|e| write_err(&grip, e))?;
        let report = dir.join("report.json");
        let text = serde_json::to_string_pretty(&self.report_json())
            .map_err(|e| write_err(&report, e))?
            + "\n";
        write_atomic(&report, text.as_bytes()).map_err(|e| write_err(&report, e))
    }
}

fn write_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}
