#include "walkex/harness/plot_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "walkex/model/load.hpp"

extern char** environ;

namespace walkex::harness {

int runPlotCommand(const PlotCommand& cmd) {
  const char* env = std::getenv("WALKEX_PYTHON");
  // Debian's interpreter, not whatever python3 is first on PATH: python3-matplotlib is its.
  const std::string python = env && *env ? env : "/usr/bin/python3";
  const std::filesystem::path dir(cmd.run_dir);
  const char* which =
      std::filesystem::exists(dir / "sweep.json") ? "plot/plot_sweep.py"
      : std::filesystem::exists(dir / "plan.csv") && !std::filesystem::exists(dir / "log.csv")
          ? "plot/plot_plan.py"
          : "plot/plot_run.py";
  const std::string script = model::assetPath(cmd.script.empty() ? which : cmd.script);
  std::vector<std::string> args = {python, script, cmd.run_dir};
  if (!cmd.out_dir.empty()) args.insert(args.end(), {"--out", cmd.out_dir});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  if (!cmd.stdout_path.empty())
    posix_spawn_file_actions_addopen(&files, 1, cmd.stdout_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawn(&pid, python.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0)
    throw std::runtime_error("walkex plot: cannot start " + python + ": " + std::strerror(rc) +
                             " (apt install python3-matplotlib, or set WALKEX_PYTHON)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("walkex plot: lost the plotting process");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  throw std::runtime_error("walkex plot: " + script + " ended by signal " +
                           std::to_string(WTERMSIG(status)));
}

}  // namespace walkex::harness
