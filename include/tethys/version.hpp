// The library's version (the project's CMake version).
#pragma once

namespace tethys {

/// "major.minor.patch" of this build.
const char* version();

}  // namespace tethys
