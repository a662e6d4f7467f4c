//! The cxx bridge to the C++ shim in `cpp/`. Kept in its own file so ordinary Rust edits do not
//! rebuild C++.

#[cxx::bridge(namespace = "handsim")]
pub(crate) mod ffi {
    unsafe extern "C++" {
        include!("shim.h");

        /// Simbody's version as reported by the linked library.
        fn simbody_version() -> String;
    }
}
