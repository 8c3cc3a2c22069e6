// The subcommands about the CAN message set: can-load, can-table, can-dbc, can-replay.
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "walkex/harness/can_commands.hpp"

namespace walkex::harness::cli {

Subcommand addCanLoad(CLI::App& app) {
  struct Options {
    double rate = 100.0, bitrate = 1e6;
  };
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "can-load", "Worst-case load of each CAN bus for the machine's message set (docs/can.md).");
  sub->add_option("--rate", o->rate, "control rate, Hz")->capture_default_str();
  sub->add_option("--bitrate", o->bitrate, "bus bitrate, bit/s")->capture_default_str();
  return {sub, [o] {
            bool above = false;
            std::cout << canLoadText(o->rate, o->bitrate, &above);
            return above ? 3 : 0;
          }};
}

Subcommand addCanTable(CLI::App& app) {
  auto* sub = app.add_subcommand("can-table",
                                 "Print the CAN message set as the Markdown table of docs/can.md.");
  return {sub, [] {
            std::cout << canTableText();
            return 0;
          }};
}

Subcommand addCanDbc(CLI::App& app) {
  struct Options {
    int bus = 0;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "can-dbc",
      "Write one bus's CAN message set as a DBC file (ids, lengths, senders, cycle times, "
      "signals with scale, offset and unit; the alive counter and CRC of protected frames), for "
      "SavvyCAN, cantools or canmatrix to decode our buses. Bus 0: legs and wheels; 1: arm and "
      "cabin.");
  sub->add_option("--bus", o->bus, "the bus: 0 or 1")
      ->capture_default_str()
      ->check(CLI::Range(0, 1));
  sub->add_option("--out", o->out, "file to write (default: standard output)");
  return {sub, [o] {
            const std::string text = canDbcText(o->bus);
            if (o->out.empty()) {
              std::cout << text;
              return 0;
            }
            std::ofstream f(o->out);
            f << text;
            if (!f) throw std::runtime_error("--out: " + o->out + ": cannot be written");
            return 0;
          }};
}

Subcommand addCanReplay(CLI::App& app) {
  struct Options {
    std::string log;
    int limit = 0;
  };
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand("can-replay",
                                 "Decode a candump -l log (e.g. the can.log of `walkex run "
                                 "--bus inproc`) with the message set.");
  sub->add_option("log", o->log, "candump -l log file")->required();
  sub->add_option("--limit", o->limit, "show at most N frames (0: all)")->capture_default_str();
  return {sub, [o] {
            std::cout << canReplayText(o->log, o->limit);
            return 0;
          }};
}

}  // namespace walkex::harness::cli
