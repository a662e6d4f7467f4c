#include "shim.h"

#include <string>

#include "SimTKcommon.h"

namespace handsim {

rust::String simbody_version() {
    int major = 0, minor = 0, build = 0;
    SimTK_version_SimTKcommon(&major, &minor, &build);
    return rust::String(std::to_string(major) + "." + std::to_string(minor) + "." +
                        std::to_string(build));
}

}  // namespace handsim
