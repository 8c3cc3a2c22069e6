// The walkex CLI's subcommands. Each add…() declares one subcommand on the app (its options bound
// to state the returned runner owns) and returns the runner, called when that subcommand was
// chosen; it returns the exit code. Each is a thin layer over a library call.
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace walkex::harness::cli {

struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};

/// Every option of `app` and its subcommands refuses an empty value and a number that is not
/// finite; a --seed takes only a whole number ≥ 0. Call once all options are declared.
void checkEveryValue(CLI::App& app);

Subcommand addModelInfo(CLI::App& app);
Subcommand addDemo(CLI::App& app);
Subcommand addTerrain(CLI::App& app);
Subcommand addTwin(CLI::App& app);
Subcommand addRender(CLI::App& app);
Subcommand addPlot(CLI::App& app);
Subcommand addReport(CLI::App& app);
Subcommand addPlan(CLI::App& app);
Subcommand addRun(CLI::App& app);
Subcommand addCanLoad(CLI::App& app);
Subcommand addCanTable(CLI::App& app);
Subcommand addCanReplay(CLI::App& app);
Subcommand addCanDbc(CLI::App& app);
Subcommand addEcuSim(CLI::App& app);
Subcommand addField(CLI::App& app);
Subcommand addRehearsalReport(CLI::App& app);
Subcommand addConfigKeys(CLI::App& app);
Subcommand addSweep(CLI::App& app);

}  // namespace walkex::harness::cli
