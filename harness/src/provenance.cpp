#include "walkex/harness/provenance.hpp"

#include <unistd.h>

#include <ctime>

#include <nlohmann/json.hpp>

#include "walkex/harness/build_info.hpp"

namespace walkex::harness {
namespace {
std::vector<std::string>& args() {
  static std::vector<std::string> a;
  return a;
}
}  // namespace

void setCommandLine(int argc, const char* const* argv) { args().assign(argv, argv + argc); }
const std::vector<std::string>& commandLine() { return args(); }

std::string versionLine() {
  const BuildInfo& b = buildInfo();
  return std::string("walkex ") + b.version + " (commit " + b.commit + ", " + b.build_type + ", " +
         b.compiler + ")";
}

nlohmann::json provenance() {
  const BuildInfo& b = buildInfo();
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return {{"walkex_version", b.version},  {"git_commit", b.commit}, {"build_type", b.build_type},
          {"compiler", b.compiler},       {"host", host},           {"date", date},
          {"command_line", commandLine()}};
}

}  // namespace walkex::harness
