#include "walkex/harness/sweep/slurm.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "../output.hpp"
#include "walkex/harness/sweep/process_pool.hpp"
#include "walkex/harness/sweep/sample.hpp"
#include "walkex/harness/sweep/sweep_spec.hpp"

namespace walkex::harness::sweep {
namespace fs = std::filesystem;
namespace {

/// Single-quoted for bash: safe for any path.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs a command, returns its stdout; runtime_error with its output when it fails.
std::string run(const std::string& command) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + command);
  std::string out;
  std::array<char, 4096> buf{};
  while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(command + " failed: " + out);
  return out;
}

/// `sbatch --parsable` prints "id" or "id;cluster".
std::string jobId(const std::string& out) {
  std::string id = out.substr(0, out.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch printed no job id: " + out);
  return id;
}

}  // namespace

SbatchScripts sbatchScripts(const SubmitCommand& cmd) {
  const SweepSpec spec = loadSweepSpec(cmd.file);
  sweepSamples(spec, Shard{});  // every sample checked before anything is submitted
  SbatchScripts s;
  const std::int64_t total = spec.total();
  s.shard_count = cmd.shards > 0
                      ? cmd.shards
                      : static_cast<int>(std::clamp<std::int64_t>((total + 9) / 10, 1, 100));
  if (s.shard_count > total)
    throw std::invalid_argument("--shards: " + std::to_string(s.shard_count) + " shards for " +
                                std::to_string(total) + " samples: some would be empty");
  const fs::path out = fs::absolute(cmd.out_dir);
  const std::string self = selfExecutable(), file = fs::absolute(cmd.file).string();
  const std::string header = "#!/bin/bash\n# Written by `walkex sweep submit` for " + file + "\n";
  std::string common;
  if (!cmd.partition.empty()) common += "#SBATCH --partition=" + cmd.partition + "\n";
  const char* assets = std::getenv("WALKEX_ASSETS");
  const std::string env =
      assets ? "export WALKEX_ASSETS=" + quoted(fs::absolute(assets).string()) + "\n" : "";
  s.shards =
      header + "#SBATCH --job-name=walkex-" + spec.name + "\n#SBATCH --array=0-" +
      std::to_string(s.shard_count - 1) +
      (cmd.max_parallel > 0 ? "%" + std::to_string(cmd.max_parallel) : "") +
      "\n#SBATCH --cpus-per-task=" + std::to_string(cmd.cpus_per_task) +
      "\n#SBATCH --output=" + (out / "slurm" / "shard-%a.log").string() + "\n" +
      (cmd.time_limit.empty() ? "" : "#SBATCH --time=" + cmd.time_limit + "\n") + common +
      "set -euo pipefail\n" + env + "exec " + quoted(self) + " sweep " + quoted(file) +
      " --shard \"${SLURM_ARRAY_TASK_ID}/" + std::to_string(s.shard_count) + "\" --out " +
      quoted((out / "shard-").string()) +
      "\"${SLURM_ARRAY_TASK_ID}\" -j \"${SLURM_CPUS_PER_TASK:-1}\" --resume --progress lines\n";
  s.merge = header + "#SBATCH --job-name=walkex-" + spec.name +
            "-merge\n#SBATCH --output=" + (out / "slurm" / "merge.log").string() + "\n" + common +
            "set -euo pipefail\n" + env + "exec " + quoted(self) + " sweep merge";
  for (int k = 0; k < s.shard_count; ++k)
    s.merge += " " + quoted((out / ("shard-" + std::to_string(k))).string());
  s.merge += " --out " + quoted(out.string()) + "\n";
  return s;
}

int submitSweep(const SubmitCommand& cmd, std::ostream& os) {
  const SbatchScripts s = sbatchScripts(cmd);
  if (cmd.dry_run) {
    os << "# shards.sbatch\n"
       << s.shards << "\n# merge.sbatch (--dependency=afterok:<shards job>)\n"
       << s.merge;
    return 0;
  }
  const fs::path dir = fs::absolute(cmd.out_dir) / "slurm";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::invalid_argument("--out: " + dir.string() + ": cannot create: " + ec.message());
  writeAtomically((dir / "shards.sbatch").string(), s.shards);
  writeAtomically((dir / "merge.sbatch").string(), s.merge);
  const std::string shards =
      jobId(run(quoted(cmd.sbatch) + " --parsable " + quoted((dir / "shards.sbatch").string())));
  const std::string merge =
      jobId(run(quoted(cmd.sbatch) + " --parsable --dependency=afterok:" + shards + " " +
                quoted((dir / "merge.sbatch").string())));
  os << "submitted: the shards as job array " << shards << " (" << s.shard_count
     << " tasks), the merge as job " << merge << " (after every task ended well)\n"
     << "  → " << (fs::absolute(cmd.out_dir) / "sweep.json").string() << " when job " << merge
     << " ends; `squeue -j " << shards << "," << merge << "` to follow\n";
  return 0;
}

}  // namespace walkex::harness::sweep
