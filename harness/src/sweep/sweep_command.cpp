#include "walkex/harness/sweep/sweep_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "../output.hpp"
#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/common/sha256.hpp"
#include "walkex/harness/provenance.hpp"
#include "walkex/harness/report_command.hpp"
#include "walkex/harness/run_command.hpp"
#include "walkex/harness/sweep/process_pool.hpp"
#include "walkex/harness/sweep/results.hpp"
#include "walkex/harness/sweep/sample.hpp"
#include "walkex/harness/sweep/sweep_spec.hpp"

namespace walkex::harness::sweep {
namespace fs = std::filesystem;
namespace {

/// A record's pass limits: metric → its largest passing value, or {min[, max]} where it has a
/// lower bound.
nlohmann::json limitsJson(const std::map<std::string, PassLimit>& limits) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [metric, l] : limits) {
    if (!l.min) {
      j[metric] = *l.max;
      continue;
    }
    j[metric] = {{"min", *l.min}};
    if (l.max) j[metric]["max"] = *l.max;
  }
  return j;
}

using Clock = std::chrono::steady_clock;

/// A drawn value as JSON: a number where the YAML text is one, the text otherwise.
nlohmann::json valueJson(const std::string& text) {
  try {
    const YAML::Node n = YAML::Load(text);
    if (n.IsScalar() && n.Tag() != "!") {
      const std::string& s = n.Scalar();
      if (s.find_first_not_of("0123456789-") == std::string::npos && !s.empty() && s != "-")
        return std::stoll(s);
      const double v = n.as<double>();
      if (std::isfinite(v)) return v;
    }
  } catch (const std::exception&) {
  }
  return text;
}

std::string fileSha(const std::string& path) { return sha256Hex(config::readFileText(path)); }

nlohmann::json specJson(const SweepSpec& spec, const Shard& shard, std::int64_t shard_samples) {
  nlohmann::json params = nlohmann::json::array();
  for (const Parameter& p : spec.parameters) {
    nlohmann::json j = {{"key", p.key}, {"kind", p.kindName()}};
    if (p.kind == Parameter::Kind::kUniform) j["min"] = p.min, j["max"] = p.max;
    if (p.kind == Parameter::Kind::kGaussian) {
      j["mean"] = p.mean;
      j["stddev"] = p.stddev;
      if (p.truncated) j["min"] = p.min, j["max"] = p.max;
    }
    if (p.discrete()) {
      j["values"] = nlohmann::json::array();
      for (const std::string& v : p.values)
        j["values"].push_back(p.key == "scenario" ? nlohmann::json(fs::path(v).stem().string())
                                                  : valueJson(v));
    }
    params.push_back(j);
  }
  return {{"name", spec.name},
          {"file", spec.source},
          {"sha256", fileSha(spec.source)},
          {"scenario", spec.scenario},
          {"seed", spec.seed},
          {"per_sample_seeds", spec.per_sample_seeds},
          {"samples_per_point", spec.samples},
          {"grid_points", spec.gridPoints()},
          {"total", spec.total()},
          {"timeout_s", spec.timeout_s},
          {"constants",
           [&] {
             nlohmann::json c = nlohmann::json::object();
             for (const auto& k : spec.constants) c[k.key] = valueJson(k.value);
             return c;
           }()},
          {"parameters", params},
          {"shard", {{"index", shard.index}, {"count", shard.count}}},
          {"shard_samples", shard_samples}};
}

nlohmann::json drawnJson(const Sample& s, const fs::path& run_dir) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [key, value] : s.values)
    params[key] = key == "scenario" ? nlohmann::json(s.family) : valueJson(value);
  return {{"index", s.index},
          {"family", s.family},
          {"scenario", s.scenario},
          {"seed", s.seed},
          {"parameters", params},
          {"label", s.label()},
          {"limits", limitsJson(s.limits)},
          {"run_dir", run_dir.string()},
          {"replay", "walkex run " + (run_dir / "scenario.yaml").string() + " --out " +
                         (run_dir / "replay").string()}};
}

std::string signalName(int sig) {
  const char* n = sigabbrev_np(sig);
  return n ? std::string("SIG") + n : "signal " + std::to_string(sig);
}

/// The last line of a stderr tail that says something.
std::string lastLines(const std::string& tail, int lines) {
  std::string t = tail;
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  std::size_t at = t.size();
  for (int k = 0; k < lines && at != std::string::npos && at > 0; ++k) at = t.rfind('\n', at - 1);
  return at == std::string::npos ? t : t.substr(at + 1);
}

/// What the pool's end of one run means: its status, and run.json's content where it wrote one.
nlohmann::json recordOf(const nlohmann::json& drawn, const JobOutcome& o, const fs::path& dir,
                        double timeout_s) {
  const fs::path run_json = dir / "run.json";
  const std::string tail = fileTail((dir / "stderr.log").string());
  if (o.end == JobOutcome::End::kTimedOut)
    return sampleRecord(drawn, "timeout", nullptr, o.wall_s,
                        "timeout: no result after " + config::formatNumber(timeout_s) +
                            " s (the sweep's timeout_s); killed");
  if (o.end == JobOutcome::End::kSignalled)
    return sampleRecord(
        drawn, "crash", nullptr, o.wall_s,
        "crash: killed by " + signalName(o.code) + "; stderr: " + lastLines(tail, 5));
  if ((o.code == 0 || o.code == 3) && fs::exists(run_json)) {
    nlohmann::json run;
    try {
      run = nlohmann::json::parse(config::readFileText(run_json.string()));
    } catch (const std::exception& e) {
      return sampleRecord(drawn, "error", nullptr, o.wall_s,
                          "error: run.json unreadable: " + std::string(e.what()));
    }
    return sampleRecord(drawn, run.value("passed", false) ? "passed" : "failed", run, o.wall_s, "");
  }
  return sampleRecord(drawn, "error", nullptr, o.wall_s,
                      "error: exit code " + std::to_string(o.code) + ": " + lastLines(tail, 3));
}

/// A progress bar with ETA and live counts on a terminal; one line per finished run otherwise.
class Progress {
 public:
  Progress(std::string mode, std::string name, std::int64_t to_run)
      : name_(std::move(name)), to_run_(to_run), start_(Clock::now()) {
    bar_ = mode == "bar" || (mode == "auto" && isatty(STDERR_FILENO));
    quiet_ = mode == "none";
  }
  void finished(const nlohmann::json& r) {
    ++done_;
    const std::string status = r["status"];
    (status == "passed" ? passed_ : status == "failed" ? failed_ : other_)++;
    if (quiet_) return;
    if (bar_) {
      draw(true);
      return;
    }
    std::fprintf(stderr,
                 "walkex sweep %s: %lld/%lld sample %lld %s in %.1f s (passed %lld, failed %lld, "
                 "other %lld)\n",
                 name_.c_str(), static_cast<long long>(done_), static_cast<long long>(to_run_),
                 static_cast<long long>(r["index"].get<std::int64_t>()), status.c_str(),
                 r["wall_s"].get<double>(), static_cast<long long>(passed_),
                 static_cast<long long>(failed_), static_cast<long long>(other_));
  }
  void tick() {
    if (bar_ && !quiet_) draw(false);
  }
  void end() {
    if (bar_ && !quiet_) std::fprintf(stderr, "\n");
  }

 private:
  void draw(bool force) {
    const auto now = Clock::now();
    if (!force && now - drawn_ < std::chrono::milliseconds(500)) return;
    drawn_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double frac =
        to_run_ > 0 ? static_cast<double>(done_) / static_cast<double>(to_run_) : 1.0;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::string eta = "ETA --";
    if (done_ > 0) {
      const double left =
          elapsed / static_cast<double>(done_) * static_cast<double>(to_run_ - done_);
      char b[32];
      std::snprintf(b, sizeof b, "ETA %dm%02ds", static_cast<int>(left) / 60,
                    static_cast<int>(left) % 60);
      eta = b;
    }
    std::fprintf(stderr, "\r%s [%s] %lld/%lld  passed %lld  failed %lld  other %lld  %s ",
                 name_.c_str(), bar.c_str(), static_cast<long long>(done_),
                 static_cast<long long>(to_run_), static_cast<long long>(passed_),
                 static_cast<long long>(failed_), static_cast<long long>(other_), eta.c_str());
    std::fflush(stderr);
  }

  std::string name_;
  std::int64_t to_run_, done_ = 0, passed_ = 0, failed_ = 0, other_ = 0;
  Clock::time_point start_, drawn_{};
  bool bar_ = false, quiet_ = false;
};

/// The output folder: created and written to once before anything runs; a folder holding
/// another sweep's results is not overwritten without --resume.
void prepareOut(const fs::path& out, bool resume) {
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec)
    throw std::invalid_argument("--out: " + out.string() + ": cannot create: " + ec.message());
  const fs::path probe = out / ".walkex-write-probe";
  {
    std::ofstream f(probe);
    if (!(f << "probe\n") || !f.flush())
      throw std::invalid_argument("--out: " + out.string() + ": cannot write there");
  }
  fs::remove(probe, ec);
  if (!resume && (fs::exists(out / "sweep.json") || !fs::is_empty(out / "runs")))
    throw std::invalid_argument("--out: " + out.string() +
                                " holds a sweep already: --resume to finish it, or another --out");
}

nlohmann::json inputHashes(const SweepSpec& spec, const std::vector<Sample>& samples) {
  std::set<std::string> files{spec.source};
  for (const Sample& s : samples) files.insert(s.sources.begin(), s.sources.end());
  nlohmann::json j = nlohmann::json::object();
  for (const std::string& f : files) j[f] = fileSha(f);
  j[selfExecutable()] = fileSha(selfExecutable());
  return j;
}

/// A sample a stopped sweep finished: its record, once its files are seen to be this sweep's.
nlohmann::json finishedRecord(const Sample& s, const fs::path& dir, const fs::path& out) {
  for (const auto& [name, text] : s.files)
    if (!fs::exists(dir / name) || config::readFileText((dir / name).string()) != text)
      throw std::invalid_argument("--resume: " + (dir / name).string() +
                                  " is not this sweep's sample " + std::to_string(s.index) +
                                  " (another sweep file or seed in " + out.string() + "?)");
  return nlohmann::json::parse(config::readFileText((dir / "sample.json").string()));
}

/// The sample's files written, what an earlier attempt left removed, and its run as a job:
/// what `walkex run DIR/scenario.yaml --out DIR [--no-log]` does, forked (process_pool.hpp).
Job prepareJob(const Sample& s, const fs::path& dir, const SweepSpec& spec) {
  fs::create_directories(dir);
  for (const char* stale : {"run.json", "sample.json", "log.csv"}) fs::remove(dir / stale);
  for (const auto& [name, text] : s.files) writeAtomically((dir / name).string(), text);
  RunCommand run;  // as the CLI makes it of those arguments
  run.scenario_path = (dir / "scenario.yaml").string();
  run.out_dir = dir.string();
  run.write_log = spec.keep_logs;
  run.progress = true;
  Job job;
  job.id = s.index;
  job.body = [run] { return runAndReport(run, std::cout); };
  job.stdout_path = (dir / "stdout.txt").string();
  job.stderr_path = (dir / "stderr.log").string();
  job.timeout_s = spec.timeout_s;
  return job;
}

}  // namespace

int runSweep(const SweepCommand& cmd, std::ostream& os) {
  const auto t0 = Clock::now();
  const SweepSpec spec = loadSweepSpec(cmd.file);
  const Shard shard = parseShard(cmd.shard);
  if (cmd.jobs < 0) throw std::invalid_argument("-j: expected a number of workers ≥ 1");
  const int workers =
      cmd.jobs > 0 ? cmd.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Every sample is drawn, flattened and read before anything is written.
  const std::vector<Sample> samples = sweepSamples(spec, shard);
  const fs::path out(cmd.out_dir);
  prepareOut(out, cmd.resume);
  const nlohmann::json sweep = specJson(spec, shard, static_cast<std::int64_t>(samples.size()));
  nlohmann::json prov = provenance();
  prov["inputs_sha256"] = inputHashes(spec, samples);

  std::vector<nlohmann::json> records;
  std::vector<Job> jobs;
  std::map<std::int64_t, const Sample*> by_index;
  for (const Sample& s : samples) {
    const fs::path dir = out / "runs" / std::to_string(s.index);
    by_index[s.index] = &s;
    if (cmd.resume && fs::exists(dir / "sample.json"))
      records.push_back(finishedRecord(s, dir, out));
    else
      jobs.push_back(prepareJob(s, dir, spec));
  }
  if (cmd.resume && !records.empty())
    std::fprintf(stderr, "walkex sweep %s: %zu of %zu samples finished before; running %zu\n",
                 spec.name.c_str(), records.size(), samples.size(), jobs.size());
  Progress progress(cmd.progress, spec.name, static_cast<std::int64_t>(jobs.size()));
  const int stopped = runPool(
      jobs, workers,
      [&](const Job& job, const JobOutcome& o) {
        const Sample& s = *by_index.at(job.id);
        const fs::path dir = out / "runs" / std::to_string(s.index);
        nlohmann::json r = recordOf(drawnJson(s, dir), o, dir, spec.timeout_s);
        writeAtomically((dir / "sample.json").string(), r.dump(2) + "\n");
        progress.finished(r);
        records.push_back(std::move(r));
      },
      [&] { progress.tick(); });
  progress.end();
  Timing timing;
  timing.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  timing.workers = workers;
  nlohmann::json summary = summarize(sweep, std::move(records), prov, timing);
  if (stopped) summary["interrupted_by"] = signalName(stopped);
  writeResults(out.string(), summary);
  os << report(summary) << "  → " << (out / "sweep.json").string() << ", rows.csv, junit.xml";
  if (cmd.html_report) {
    const auto r0 = Clock::now();
    ReportCommand rc;
    rc.dir = out.string();
    rc.progress = false;
    os << ", " << fs::path(runReportCommand(rc)).filename().string() << " ("
       << std::chrono::duration<double>(Clock::now() - r0).count() << " s)";
  }
  os << "\n";
  if (stopped) {
    std::fprintf(stderr, "walkex sweep %s: stopped by %s; the %zu finished samples are in %s\n",
                 spec.name.c_str(), signalName(stopped).c_str(), summary["samples"].size(),
                 (out / "sweep.json").c_str());
    return 128 + stopped;
  }
  return 0;
}

}  // namespace walkex::harness::sweep
