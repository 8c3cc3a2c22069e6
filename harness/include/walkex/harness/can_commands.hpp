// `walkex can-load [--rate HZ] [--bitrate BPS]` and `walkex can-table`: the message set's
// worst-case bus load per bus, and its table (docs/can.md).
#pragma once

#include <string>

namespace walkex::harness {

/// `above_limit`, when given, is set when a bus is loaded above 50 % (the CLI's exit code 3).
std::string canLoadText(double control_rate_hz, double bitrate, bool* above_limit = nullptr);
std::string canTableText();
/// `walkex can-dbc`: the message set of one bus as a DBC file (walkex/can/dbc_export.hpp).
std::string canDbcText(int bus);

}  // namespace walkex::harness

namespace walkex::harness {

/// `walkex can-replay LOG [--limit N]`: decodes a candump log with the message set, one line per
/// frame (time, bus, message, signals with units); CRC and counter problems are marked.
/// Throws naming the file and line of a malformed line.
std::string canReplayText(const std::string& log_path, int limit);

}  // namespace walkex::harness
