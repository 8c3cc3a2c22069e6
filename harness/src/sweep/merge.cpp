// `walkex sweep merge`: shards of one sweep as the result one unsharded sweep gives.
#include <algorithm>
#include <filesystem>
#include <map>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/harness/provenance.hpp"
#include "walkex/harness/sweep/results.hpp"
#include "walkex/harness/sweep/sweep_command.hpp"

namespace walkex::harness::sweep {
namespace fs = std::filesystem;

int mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                std::ostream& os) {
  if (dirs.empty()) throw std::invalid_argument("sweep merge: expected one or more sweep folders");
  nlohmann::json sweep, file;  // the spec without what differs per shard; the first's path
  std::map<std::int64_t, nlohmann::json> records;
  nlohmann::json shards = nlohmann::json::array();
  Timing timing;
  timing.workers = 0;
  for (const std::string& d : dirs) {
    const std::string path = (fs::path(d) / "sweep.json").string();
    if (!fs::exists(path))
      throw std::invalid_argument("sweep merge: " + path +
                                  ": not found (a `walkex sweep --out` folder?)");
    const nlohmann::json s = nlohmann::json::parse(config::readFileText(path));
    nlohmann::json spec = s["sweep"];
    spec.erase("shard");
    spec.erase("shard_samples");
    spec.erase("file");  // the same file may sit at another path on each node
    if (sweep.is_null()) {
      sweep = spec;
      file = s["sweep"]["file"];
    } else if (spec != sweep) {
      throw std::invalid_argument("sweep merge: " + path + " is another sweep than " +
                                  (fs::path(dirs[0]) / "sweep.json").string() +
                                  " (its file, seed or parameters differ)");
    }
    for (const nlohmann::json& r : s["samples"]) {
      const auto i = r["index"].get<std::int64_t>();
      if (records.count(i))
        throw std::invalid_argument("sweep merge: sample " + std::to_string(i) + " is in " + path +
                                    " and in another folder: the same shard twice?");
      records[i] = r;
    }
    shards.push_back({{"dir", d}, {"shard", s["sweep"]["shard"]}, {"provenance", s["provenance"]}});
    timing.wall_s = std::max(timing.wall_s, s["timing"]["wall_s"].get<double>());
    timing.workers += s["timing"]["workers"].get<int>();
  }
  sweep["file"] = file;
  sweep["shard"] = {{"index", 0}, {"count", 1}};
  sweep["shard_samples"] = sweep["total"];
  nlohmann::json prov = provenance();
  prov["merged_from"] = shards;
  std::vector<nlohmann::json> list;
  for (auto& [i, r] : records) list.push_back(std::move(r));
  nlohmann::json summary = summarize(sweep, std::move(list), prov, timing);
  const auto missing =
      sweep["total"].get<std::int64_t>() - static_cast<std::int64_t>(records.size());
  fs::create_directories(out_dir);
  writeResults(out_dir, summary);
  os << report(summary) << "  → " << (fs::path(out_dir) / "sweep.json").string()
     << ", rows.csv, junit.xml\n";
  if (missing > 0) {
    os << "  " << missing << " samples missing: a shard not merged, or not finished\n";
    return 3;
  }
  return 0;
}

}  // namespace walkex::harness::sweep
