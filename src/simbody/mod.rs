//! Safe Rust face of the Simbody shim.

mod bridge;

/// The version of the Simbody library handsim is linked against, e.g. `"3.7.0"`.
pub fn simbody_version() -> String {
    bridge::ffi::simbody_version()
}
