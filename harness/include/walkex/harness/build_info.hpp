// What this build of walkex is: generated at build time by cmake/WalkexVersion.cmake.
#pragma once

namespace walkex {

struct BuildInfo {
  const char* version;     ///< the project's version (CMakeLists.txt)
  const char* commit;      ///< `git describe --always --dirty`, "unknown" outside git
  const char* build_type;  ///< Release, RelWithDebInfo, …
  const char* compiler;
};
const BuildInfo& buildInfo();

}  // namespace walkex
