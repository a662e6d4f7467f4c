//! Fuzz target: the `.osim` reader must return `Ok` or a located `Err` for any input, never
//! panic, hang or overflow its stack.
#![no_main]

use handsim_osim::{read_str, ReadOptions};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let opts = ReadOptions {
        check_files: false,
        ..ReadOptions::default()
    };
    if let Err(e) = read_str(&text, "fuzz.osim", &opts) {
        // Every error must render (this is what users see).
        let _ = e.to_string();
    }
    let opts = ReadOptions {
        allow_unsupported: true,
        check_files: false,
        ..ReadOptions::default()
    };
    let _ = read_str(&text, "fuzz.osim", &opts);
});
