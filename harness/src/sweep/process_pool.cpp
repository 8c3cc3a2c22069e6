#include "walkex/harness/sweep/process_pool.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

namespace walkex::harness::sweep {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  const Job* job;
  Clock::time_point start;
};

/// SIGCHLD, SIGINT and SIGTERM blocked for the pool's lifetime and taken with sigtimedwait: the
/// pool sleeps until a child ends, a limit is reached or a stop is asked for (no polling delay
/// counted in a run's wall time). Pending ones are taken before the mask is restored, so a
/// stop asked for at the very end does not kill the sweep before it writes its results.
class BlockedSignals {
 public:
  BlockedSignals() {
    sigemptyset(&set_);
    for (const int s : {SIGCHLD, SIGINT, SIGTERM}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~BlockedSignals() {
    const timespec zero{0, 0};
    while (sigtimedwait(&set_, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  BlockedSignals(const BlockedSignals&) = delete;
  BlockedSignals& operator=(const BlockedSignals&) = delete;

  /// Waits up to `seconds`; the signal taken (SIGINT or SIGTERM: a stop), 0 otherwise.
  int wait(double seconds) const {
    const double s = std::max(0.0, seconds);
    const timespec ts{static_cast<time_t>(s), static_cast<long>((s - std::floor(s)) * 1e9)};
    const int sig = sigtimedwait(&set_, nullptr, &ts);
    return sig == SIGINT || sig == SIGTERM ? sig : 0;
  }
  /// The mask a child starts with: the one before the pool.
  const sigset_t& before() const { return old_; }

 private:
  sigset_t set_, old_;
};

/// fork() without exec: the child gets the job's files as stdin/stdout/stderr, its own process
/// group and the signal mask from before the pool, runs the body and leaves with
/// _exit (no atexit handlers, no destructors of the parent's objects).
pid_t forkBody(const Job& job, const sigset_t& mask) {
  std::fflush(nullptr);  // nothing of the parent's buffered output is written twice
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid > 0) {
    setpgid(pid, pid);  // also here: no race with a kill(-pid) that comes first
    return pid;
  }
  setpgid(0, 0);
  pthread_sigmask(SIG_SETMASK, &mask, nullptr);
  const auto redirect = [](const std::string& path, int fd, int flags) {
    const int f = open(path.c_str(), flags, 0644);
    if (f < 0) _exit(126);
    dup2(f, fd);
    close(f);
  };
  redirect("/dev/null", STDIN_FILENO, O_RDONLY);
  redirect(job.stdout_path, STDOUT_FILENO, O_WRONLY | O_CREAT | O_TRUNC);
  redirect(job.stderr_path, STDERR_FILENO, O_WRONLY | O_CREAT | O_TRUNC);
  int code = 1;
  try {
    code = job.body();
  } catch (const std::exception& e) {
    std::cerr << "walkex: error: " << e.what() << "\n";
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  _exit(code);
}

}  // namespace

int runPool(const std::vector<Job>& jobs, int workers,
            const std::function<void(const Job&, const JobOutcome&)>& on_end,
            const std::function<void()>& on_tick) {
  const BlockedSignals signals;
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  int stop = 0;
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const auto ended = [&](pid_t pid, JobOutcome o) {
    const auto it = running.find(pid);
    o.id = it->second.job->id;
    if (o.end != JobOutcome::End::kTimedOut) o.wall_s = seconds(Clock::now() - it->second.start);
    const Job& job = *it->second.job;
    running.erase(it);
    on_end(job, o);
  };
  while ((next < jobs.size() || !running.empty()) && stop == 0) {
    while (running.size() < static_cast<std::size_t>(std::max(workers, 1)) && next < jobs.size()) {
      running.emplace(forkBody(jobs[next], signals.before()), Running{&jobs[next], Clock::now()});
      ++next;
    }
    int status = 0;
    bool reaped = false;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
      if (!running.count(pid)) continue;
      reaped = true;
      JobOutcome o;
      o.end = WIFEXITED(status) ? JobOutcome::End::kExited : JobOutcome::End::kSignalled;
      o.code = WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status);
      ended(pid, o);
    }
    // The wall-time limits: a child past its limit is killed with its group and ends timed out.
    double wake = 0.25;  // the progress display's refresh, at the longest
    const auto now = Clock::now();
    std::vector<pid_t> late;
    for (const auto& [pid, r] : running) {
      const double left = r.job->timeout_s - seconds(now - r.start);
      if (left <= 0.0) late.push_back(pid);
      wake = std::min(wake, std::max(left, 0.0));
    }
    for (const pid_t pid : late) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      JobOutcome o;
      o.end = JobOutcome::End::kTimedOut;
      o.wall_s = seconds(now - running.at(pid).start);
      ended(pid, o);
    }
    if (on_tick) on_tick();
    // A slot came free: fill it before sleeping.
    if (reaped || !late.empty() || (running.empty() && next >= jobs.size())) continue;
    stop = signals.wait(wake);
  }
  if (stop == 0) return 0;
  // Stopped: terminate the children, give them a moment, then kill what is left.
  for (const auto& [pid, r] : running) kill(-pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (!running.empty() && Clock::now() < deadline) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0)
      running.erase(pid);
    else
      signals.wait(0.05);
  }
  for (const auto& [pid, r] : running) {
    kill(-pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
  }
  return stop;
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
