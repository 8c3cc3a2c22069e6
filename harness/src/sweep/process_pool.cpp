#include "walkex/harness/sweep/process_pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace walkex::harness::sweep {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onStopSignal(int sig) { g_stop = sig; }

using Clock = std::chrono::steady_clock;

struct Running {
  const Job* job;
  Clock::time_point start;
};

/// SIGINT/SIGTERM handlers for the pool's lifetime; the previous ones are restored after.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

pid_t spawn(const Job& job) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, job.stdout_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, job.stderr_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own process group: a terminal's Ctrl-C reaches the pool only, which then stops the
  // children itself; a timeout kills the child's whole group. Default signal dispositions.
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  for (const std::string& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + job.argv[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

int runPool(const std::vector<Job>& jobs, int workers,
            const std::function<void(const Job&, const JobOutcome&)>& on_end,
            const std::function<void()>& on_tick) {
  const StopSignals signals;
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  while ((next < jobs.size() || !running.empty()) && g_stop == 0) {
    while (running.size() < static_cast<std::size_t>(std::max(workers, 1)) && next < jobs.size())
      running.emplace(spawn(jobs[next]), Running{&jobs[next], Clock::now()}), ++next;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      JobOutcome o;
      o.id = it->second.job->id;
      o.wall_s = seconds(Clock::now() - it->second.start);
      if (WIFEXITED(status)) {
        o.end = JobOutcome::End::kExited;
        o.code = WEXITSTATUS(status);
      } else {
        o.end = JobOutcome::End::kSignalled;
        o.code = WTERMSIG(status);
      }
      const Job& job = *it->second.job;
      running.erase(it);
      on_end(job, o);
      continue;
    }
    // The wall-time limits: a child past its limit is killed with its group and ends timed out.
    const auto now = Clock::now();
    for (auto it = running.begin(); it != running.end();) {
      if (seconds(now - it->second.start) <= it->second.job->timeout_s) {
        ++it;
        continue;
      }
      kill(-it->first, SIGKILL);
      int st = 0;
      waitpid(it->first, &st, 0);
      JobOutcome o;
      o.id = it->second.job->id;
      o.end = JobOutcome::End::kTimedOut;
      o.wall_s = seconds(now - it->second.start);
      const Job& job = *it->second.job;
      it = running.erase(it);
      on_end(job, o);
    }
    if (on_tick) on_tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (g_stop == 0) return 0;
  // Stopped: terminate the children, give them a moment, then kill what is left.
  for (const auto& [pid, r] : running) kill(-pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (!running.empty() && Clock::now() < deadline) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0)
      running.erase(pid);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (const auto& [pid, r] : running) {
    kill(-pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
  }
  return g_stop;
}

std::string fileTail(const std::string& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  const std::size_t from = size > bytes ? size - bytes : 0;
  in.seekg(static_cast<std::streamoff>(from));
  std::string s(size - from, '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}

std::string selfExecutable() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

}  // namespace walkex::harness::sweep
