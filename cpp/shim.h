// Thin adapter between handsim (Rust) and Simbody. No model semantics here: see design.md.
#pragma once
#include "rust/cxx.h"

namespace handsim {

// Simbody's version as "major.minor.patch", read from the linked library.
rust::String simbody_version();

}  // namespace handsim
