// libFuzzer target for the plan files `walkex run --plan` and `walkex field --plan` read back: a
// plan.csv (readPlanCsv), a plan_nodes.json (readPlanNodes) and a plan.json with its plan.csv
// (readSavedPlan: the two against each other). The first byte picks which; for the last the rest
// is plan.json, a line "=====", then plan.csv. Every input must either load or throw naming the
// file (std::runtime_error, std::invalid_argument): no crash, hang or sanitizer report. Seeded
// with a shipped maneuver's plan (tests/fuzz/run_fuzz.sh); in CI it runs 60 s.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "walkex/harness/plan_command.hpp"
#include "walkex/model/errors.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_file.hpp"

namespace {

const walkex::model::Model& heap() {
  static const walkex::model::Model m = walkex::model::loadModel(
      walkex::model::defaultUrdfPath(), walkex::model::defaultMachinePath());
  return m;
}

const std::filesystem::path& scratch() {
  static const std::filesystem::path d = [] {
    const auto p =
        std::filesystem::temp_directory_path() / ("walkex_plan_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkex;
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::filesystem::path& dir = scratch();
  try {
    switch (data[0] % 3) {
      case 0:
        write(dir / "plan.csv", text);
        plan::readPlanCsv((dir / "plan.csv").string(), heap());
        break;
      case 1: {
        write(dir / "plan_nodes.json", text);
        Eigen::MatrixXd x, xd;
        plan::nlp::Duals duals;
        plan::readPlanNodes((dir / "plan_nodes.json").string(), x, xd, &duals);
        break;
      }
      default: {
        const size_t cut = text.find("\n=====\n");
        write(dir / "plan.json", text.substr(0, cut));
        write(dir / "plan.csv", cut == std::string::npos ? "" : text.substr(cut + 7));
        harness::readSavedPlan(dir.string(), heap());
        break;
      }
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
