// `walkex sweep FILE …` and its subcommands merge, submit (Slurm) and compare.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "walkex/harness/sweep/compare.hpp"
#include "walkex/harness/sweep/slurm.hpp"
#include "walkex/harness/sweep/sweep_command.hpp"

namespace walkex::harness::cli {

namespace {

Subcommand addMerge(CLI::App& parent) {
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>("sweep_merged");
  auto* merge = parent.add_subcommand(
      "merge",
      "Join the folders of a sweep's shards (`walkex sweep --shard K/N`) into the results one "
      "unsharded sweep gives: sweep.json, rows.csv, junit.xml in --out. Exit code 3 when samples "
      "are missing.");
  merge->add_option("dirs", *merge_dirs, "the shards' --out folders")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge->add_option("--out", *merge_out, "output folder (created)")->capture_default_str();

  return {merge, [merge_dirs, merge_out] {
            return sweep::mergeSweeps(*merge_dirs, *merge_out, std::cout);
          }};
}

Subcommand addSubmit(CLI::App& parent) {
  auto submit_cmd = std::make_shared<sweep::SubmitCommand>();
  auto slurm = std::make_shared<bool>(false);
  auto* submit = parent.add_subcommand(
      "submit",
      "Submit a sweep to Slurm: a job array with one task per shard (SLURM_ARRAY_TASK_ID → "
      "--shard K/N, OUT/shard-K, --resume), and a merge job after it (--dependency=afterok) that "
      "writes OUT/sweep.json, rows.csv, junit.xml; prints the job ids. The sweep file is checked "
      "first. OUT, the walkex binary and its assets must be on a filesystem every node sees "
      "(docs/sweep.md).");
  submit->add_option("file", submit_cmd->file, "sweep file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  submit->add_flag("--slurm", *slurm, "submit to Slurm (the one scheduler there is, for now)")
      ->required();
  submit->add_option("--out", submit_cmd->out_dir, "output folder, on the shared filesystem")
      ->capture_default_str();
  submit
      ->add_option("--shards", submit_cmd->shards,
                   "array tasks (default: one per 10 samples, at most 100)")
      ->check(CLI::PositiveNumber);
  submit
      ->add_option("--max-parallel", submit_cmd->max_parallel,
                   "at most this many tasks at once (the array's %M)")
      ->check(CLI::PositiveNumber);
  submit->add_option("--cpus-per-task", submit_cmd->cpus_per_task, "cores per task (its -j)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  submit->add_option("--partition", submit_cmd->partition,
                     "Slurm partition (default: the cluster's)");
  submit->add_option("--time", submit_cmd->time_limit,
                     "each task's time limit, sbatch --time format");
  submit->add_flag("--dry-run", submit_cmd->dry_run,
                   "print the two sbatch scripts, submit nothing");
  submit->add_option("--sbatch", submit_cmd->sbatch, "the sbatch program")->capture_default_str();

  return {submit, [submit_cmd] { return sweep::submitSweep(*submit_cmd, std::cout); }};
}

Subcommand addCompare(CLI::App& parent) {
  auto cmp_base = std::make_shared<std::string>(), cmp_new = std::make_shared<std::string>();
  auto cmp_out = std::make_shared<std::string>("sweep-compare.json");
  auto alpha = std::make_shared<double>(0.01);
  auto* compare = parent.add_subcommand(
      "compare",
      "Compare two sweeps' results (last night's and tonight's): per scenario family the pass "
      "rate with Fisher's exact test, per metric the distribution with the Mann–Whitney U test. "
      "A table on stdout and sweep-compare.json; exit code 3 on a regression (worse with p < "
      "--alpha: a lower pass rate, or a larger value of a metric the scenario limits).");
  compare->add_option("base", *cmp_base, "the earlier sweep's folder or sweep.json")
      ->required()
      ->check(CLI::ExistingPath);
  compare->add_option("new", *cmp_new, "the later sweep's folder or sweep.json")
      ->required()
      ->check(CLI::ExistingPath);
  compare->add_option("--out", *cmp_out, "the comparison as JSON")->capture_default_str();
  compare->add_option("--alpha", *alpha, "significance level")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 0.5));

  return {compare, [cmp_base, cmp_new, cmp_out, alpha] {
            return sweep::compareSweeps(*cmp_base, *cmp_new, *cmp_out, *alpha, std::cout);
          }};
}

}  // namespace

Subcommand addSweep(CLI::App& app) {
  auto cmd = std::make_shared<sweep::SweepCommand>();
  auto* sub = app.add_subcommand(
      "sweep",
      "Run every sample of a sweep file (assets/sweeps/*.yaml: a base scenario, samples, a master "
      "seed, and the keys that vary as !Uniform, !Gaussian, !UniformDiscrete distributions or "
      "grids; docs/sweep.md), each by `walkex run` in its own process, N at a time. Writes "
      "OUT/runs/<i>/ (the flattened scenario.yaml that `walkex run` reproduces bit for bit, "
      "run.json, log.csv, sample.json), and OUT/sweep.json (every sample, pass rates with Wilson "
      "95 % intervals, the worst samples, provenance), rows.csv and junit.xml; prints the pass "
      "rates and the worst samples with their replay commands. Exit code 0 when every sample "
      "finished (passed or not), 130/143 when SIGINT/SIGTERM stopped it (what finished is "
      "written), 1 for bad input (nothing written).");
  sub->add_option("file", cmd->file, "sweep file (YAML)")->check(CLI::ExistingFile);
  sub->add_option("-j,--jobs", cmd->jobs, "worker processes (default: one per core)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--shard", cmd->shard,
                  "K/N: run only samples i with i mod N = K (0 ≤ K < N; Slurm's array task id "
                  "as K); `walkex sweep merge` joins the shards")
      ->capture_default_str();
  sub->add_option("--out", cmd->out_dir, "output folder (created)")->capture_default_str();
  sub->add_flag("!--no-report", cmd->html_report, "skip report.html (walkex report) at the end");
  sub->add_flag("--resume", cmd->resume,
                "finish a stopped sweep in --out: samples with a sample.json are kept (their "
                "files must be this sweep's), the others run");
  sub->add_option(
         "--progress", cmd->progress,
         "auto (a bar with ETA on a terminal, one line per run otherwise), bar, lines, none")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));

  const std::vector<Subcommand> subcommands = {addMerge(*sub), addSubmit(*sub), addCompare(*sub)};
  return {
      sub, [cmd, subcommands] {
        for (const Subcommand& c : subcommands)
          if (c.app->parsed()) return c.run();
        if (cmd->file.empty())
          throw std::invalid_argument("sweep: expected a sweep file (or merge, submit, compare)");
        return sweep::runSweep(*cmd, std::cout);
      }};
}

}  // namespace walkex::harness::cli
