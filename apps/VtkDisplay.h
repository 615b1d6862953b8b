// Whether VTK can open a render window here (VTK on Debian renders through X only).
#pragma once

#include <cstdlib>

namespace rf::cli {

inline bool haveDisplay() {
    const char* display = std::getenv("DISPLAY");
    return display && *display;
}

} // namespace rf::cli
