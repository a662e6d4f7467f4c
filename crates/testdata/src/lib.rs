//! Test support shared by every crate's tests and benchmarks: where the third-party models live
//! and how a test that needs them skips loudly when they are absent.
//!
//! The models (ARMS, MoBL-ARMS, OpenSim's examples) are never copied into the repository; tests
//! read them in place from `$HANDSIM_SHARED_MODELS`, by default `<repo>/../shared/models`.
//!
//! Also the helpers the test files share (one concept per module): [`mod@reference`] files of
//! OpenSim's output, numbers out of their [`json`], [`worst`] errors, allocation counting
//! ([`alloc`]), seeded generators ([`rng`]) and a tiny task written on the fly
//! ([`mod@pressed_block`]). This crate depends on none of the crates it
//! tests, so domain parsing of reference records stays with each crate's tests.
#![warn(missing_docs)]

pub mod alloc;
pub mod json;
pub mod pressed_block;
pub mod reference;
pub mod rng;
pub mod worst;

pub use alloc::{allocations_during, total_allocations, CountingAllocator};
pub use json::{arr3, num, num_at, nums};
pub use pressed_block::{write_pressed_block_task, PressedBlock};
pub use reference::{reference_dir, reference_json};
pub use rng::{Lcg64, XorShift64, XorShift64Star};
pub use worst::{nan_aware_diff, Worst};

use std::path::PathBuf;

/// The repository root.
pub fn repo_root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The folder of third-party models: `$HANDSIM_SHARED_MODELS`, or `<repo>/../shared/models`.
/// It may not exist; see [`shared_models`].
pub fn shared_models_dir() -> PathBuf {
    std::env::var_os("HANDSIM_SHARED_MODELS")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join("../shared/models"))
}

/// [`shared_models_dir`] if it exists; otherwise prints a loud `SKIPPED` line and returns `None`,
/// so a test can `let Some(dir) = shared_models() else { return };`.
pub fn shared_models() -> Option<PathBuf> {
    let dir = shared_models_dir();
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "SKIPPED: shared models not found at {} (set HANDSIM_SHARED_MODELS)",
            dir.display()
        );
        None
    }
}

/// One shared model file, e.g. `shared_model("arms/Hand_Wrist_Model_for_development.osim")`, if
/// it exists; otherwise prints a loud `SKIPPED` line and returns `None`.
pub fn shared_model(relative: &str) -> Option<PathBuf> {
    let path = shared_models_dir().join(relative);
    if path.is_file() {
        export_shared_models_dir();
        Some(path)
    } else {
        eprintln!(
            "SKIPPED: shared model {} not found (set HANDSIM_SHARED_MODELS)",
            path.display()
        );
        None
    }
}

/// Sets `$HANDSIM_SHARED_MODELS` to [`shared_models_dir`] when it is unset (once per test
/// process), so code under test that finds models through the environment — task files name
/// their base model relative to it — sees the folder the tests use. [`shared_model`] calls it
/// whenever the model exists.
pub fn export_shared_models_dir() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if std::env::var_os("HANDSIM_SHARED_MODELS").is_none() {
            std::env::set_var("HANDSIM_SHARED_MODELS", shared_models_dir());
        }
    });
}
