// The walkex command-line tool. Each subcommand is a thin layer over a library call
// (cli/commands.hpp); errors in files or options are printed on one line and give a non-zero
// exit code.
#include <exception>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "walkex/harness/provenance.hpp"

namespace {

int run(int argc, char** argv) {
  namespace cli = walkex::harness::cli;
  CLI::App app{
      "walkex: planning and control for legged-wheeled walking excavators, and their digital "
      "twin.\nRun './walkex test' for the test suite and './walkex bench' for benchmarks.",
      "walkex"};
  app.require_subcommand(1);
  const std::vector<cli::Subcommand> commands = {cli::addModelInfo(app),
                                                 cli::addDemo(app),
                                                 cli::addTerrain(app),
                                                 cli::addTwin(app),
                                                 cli::addPlan(app),
                                                 cli::addRun(app),
                                                 cli::addCanLoad(app),
                                                 cli::addCanTable(app),
                                                 cli::addCanDbc(app),
                                                 cli::addCanReplay(app),
                                                 cli::addEcuSim(app),
                                                 cli::addField(app),
                                                 cli::addRehearsalReport(app),
                                                 cli::addConfigKeys(app),
                                                 cli::addSweep(app),
                                                 cli::addRender(app),
                                                 cli::addPlot(app),
                                                 cli::addReport(app)};
  cli::checkEveryValue(app);
  app.set_version_flag("--version", walkex::harness::versionLine(),
                       "walkex's version and the git commit it was built from");
  walkex::harness::setCommandLine(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are CLI11's "errors" with code 0; every other is a usage error: 2
    // (docs/harness.md's table of exit codes), not CLI11's own 105–109.
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (const cli::Subcommand& c : commands)
    if (c.app->parsed()) return c.run();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Also what the options' defaults need: the assets (a binary moved away from them).
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "walkex: error: " << e.what() << "\n";
    return 1;
  }
}
