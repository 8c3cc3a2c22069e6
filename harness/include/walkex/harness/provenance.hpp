// Where a result came from: walkex's version and git commit (baked in at build), the build type
// and compiler, the host, the date and the command line. run.json, plan.json, field's run.json
// and sweep.json carry it as `provenance`.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace walkex::harness {

/// main() records its arguments here, for provenance's command line.
void setCommandLine(int argc, const char* const* argv);
const std::vector<std::string>& commandLine();
/// "walkex 0.1.0 (commit 1a2b3c4, Release, g++ 12.2.0)"
std::string versionLine();
nlohmann::json provenance();

}  // namespace walkex::harness
