//! Running an OpenSim script of `tools/bench/` (the OpenSim half of a benchmark) and reading
//! the one JSON line it prints.

use std::ffi::OsString;
use std::path::PathBuf;
use std::process::Command;

/// `explicit` if given, else `tools/bench/<name>` under the current folder or the repository.
pub fn script_path(explicit: Option<&PathBuf>, name: &str) -> PathBuf {
    if let Some(p) = explicit {
        return p.clone();
    }
    let here = PathBuf::from("tools/bench").join(name);
    if here.is_file() {
        here
    } else {
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tools/bench")).join(name)
    }
}

/// Runs `${HANDSIM_PYTHON:-python3} script args...` and parses the last line of its output that
/// starts with `{` as JSON. Errors name the script and carry its stderr.
pub fn run_json(script: &PathBuf, args: &[OsString]) -> Result<serde_json::Value, String> {
    let python = std::env::var("HANDSIM_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let out = Command::new(&python)
        .arg(script)
        .args(args)
        .output()
        .map_err(|e| format!("cannot run {python} {}: {e}", script.display()))?;
    if !out.status.success() {
        return Err(format!(
            "{python} {} failed ({}): {}",
            script.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .rev()
        .find(|l| l.trim_start().starts_with('{'))
        .ok_or_else(|| format!("{} printed no JSON line: {stdout}", script.display()))?;
    serde_json::from_str(line).map_err(|e| format!("{}: bad JSON {line:?}: {e}", script.display()))
}
